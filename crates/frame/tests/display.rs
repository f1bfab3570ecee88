//! The GPU tone map (display.wgsl) against its CPU twin (tonemap.rs), on
//! every curve; and the blit that puts a display image on a swapchain.
//! Runs on lavapipe in CI.

use aresky_frame::gpu::display::{display_texture, DisplayOp, DisplayPass};
use aresky_frame::gpu::transfer::{read_texture_rgba8, upload_rgb};
use aresky_frame::tonemap::{to_srgb8_quantised, Quantise, ToneMapper};
use aresky_frame::{test_context, LinearImage};

/// A ramp over six decades, with a NaN and an infinity (drawn black).
fn ramp(w: usize, h: usize) -> LinearImage {
    let mut image = LinearImage::new(w, h);
    for (i, p) in image.data.iter_mut().enumerate() {
        let t = i as f32 / (w * h - 1) as f32;
        *p = [10f32.powf(-4.0 + 6.0 * t), 0.5 * t, 1.0 - t];
    }
    image.data[3] = [f32::NAN, 0.2, 0.3];
    image.data[5] = [f32::INFINITY, 0.2, 0.3];
    image
}

#[test]
fn gpu_tone_map_matches_the_cpu_within_one_step() {
    let Some(ctx) = test_context() else { return };
    let (w, h) = (37, 23);
    let image = ramp(w, h);
    let input = upload_rgb(&ctx.device, &ctx.queue, w, h, &image.data).unwrap();
    let pass = DisplayPass::new(&ctx.device, wgpu_format());
    let quantisations = [Quantise::Nearest, Quantise::Triangular];
    for (name, quantise) in ToneMapper::NAMES
        .iter()
        .flat_map(|n| quantisations.map(|q| (n, q)))
    {
        let mapper = ToneMapper::parse(name).unwrap();
        let out = display_texture(&ctx.device, w as u32, h as u32);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let op = DisplayOp::ToneMap {
            exposure: 1.7,
            mapper,
            quantise,
        };
        pass.encode(
            &ctx.device,
            &mut encoder,
            op,
            &input,
            &out.create_view(&Default::default()),
            (w as u32, h as u32),
        );
        ctx.queue.submit([encoder.finish()]);
        let gpu = read_texture_rgba8(&ctx.device, &ctx.queue, &out).unwrap();
        let cpu = to_srgb8_quantised(&image, 1.7, mapper, quantise);
        let worst = (0..w * h)
            .flat_map(|i| (0..3).map(move |c| (i, c)))
            .map(|(i, c)| (gpu[4 * i + c] as i32 - cpu[3 * i + c] as i32).abs())
            .max()
            .unwrap();
        assert!(
            worst <= 1,
            "{name}, {quantise:?}: GPU and CPU differ by {worst}/255"
        );
        assert_eq!(gpu[4 * 3], 0, "{name}: a NaN is drawn black");
        assert_eq!(gpu[4 * 5], 0, "{name}: an infinity is drawn black");
    }
}

fn wgpu_format() -> aresky_frame::wgpu::TextureFormat {
    aresky_frame::wgpu::TextureFormat::Rgba8Unorm
}

#[test]
fn blit_copies_and_resamples() {
    let Some(ctx) = test_context() else { return };
    let (w, h) = (16, 8);
    let mut image = LinearImage::new(w, h);
    for (i, p) in image.data.iter_mut().enumerate() {
        *p = [(i % w) as f32 / (w - 1) as f32, 0.25, 0.75];
    }
    let input = upload_rgb(&ctx.device, &ctx.queue, w, h, &image.data).unwrap();
    let pass = DisplayPass::new(&ctx.device, wgpu_format());
    let read = |ow: u32, oh: u32| {
        let out = display_texture(&ctx.device, ow, oh);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        pass.encode(
            &ctx.device,
            &mut encoder,
            DisplayOp::Blit,
            &input,
            &out.create_view(&Default::default()),
            (ow, oh),
        );
        ctx.queue.submit([encoder.finish()]);
        read_texture_rgba8(&ctx.device, &ctx.queue, &out).unwrap()
    };
    // Same size: the texels themselves.
    let same = read(w as u32, h as u32);
    for (i, p) in image.data.iter().enumerate() {
        for c in 0..3 {
            let want = (p[c] * 255.0).round() as i32;
            assert!((same[4 * i + c] as i32 - want).abs() <= 1, "texel {i}");
        }
    }
    // Twice the size: the ramp stays a ramp (monotonic in x), the constant
    // channels stay constant.
    let big = read(2 * w as u32, 2 * h as u32);
    let row: Vec<u8> = (0..2 * w).map(|x| big[4 * x]).collect();
    assert!(
        row.windows(2).all(|p| p[1] >= p[0]),
        "not monotonic: {row:?}"
    );
    assert!(row[0] <= 1 && row[2 * w - 1] >= 254, "ends {row:?}");
    assert!((0..4 * w * h).all(|i| (big[4 * i + 1] as i32 - 64).abs() <= 1));
}
