//! Read-backs that do not wait: the bytes a submitted copy wrote come back
//! through `try_take` once the GPU is done, the buffer is busy in between
//! and free again after; GPU timers read the same way.

use aresky_frame::gpu::readback::Readback;
use aresky_frame::gpu::test_context;
use aresky_frame::gpu::timing::GpuTimer;
use aresky_frame::wgpu;

#[test]
fn a_requested_copy_comes_back_without_waiting_and_frees_the_buffer() {
    let Some(ctx) = test_context() else { return };
    let (device, queue) = (&ctx.device, &ctx.queue);
    let readback = Readback::new(device, 256, "test");
    assert_eq!(
        readback.try_take(device).unwrap(),
        None,
        "nothing was asked"
    );
    for round in 0..3u8 {
        let data: Vec<u8> = (0..=255u8)
            .map(|b| b.wrapping_mul(7).wrapping_add(round))
            .collect();
        let source = device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: 256,
            usage: wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        queue.write_buffer(&source, 0, &data);
        assert!(readback.is_free());
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(&source, 0, readback.buffer(), 0, 256);
        queue.submit([encoder.finish()]);
        readback.request();
        assert!(!readback.is_free(), "a read is under way");
        let mut polls = 0;
        let bytes = loop {
            if let Some(b) = readback.try_take(device).unwrap() {
                break b;
            }
            polls += 1;
            assert!(polls < 100_000, "the read never came back");
            std::thread::yield_now();
        };
        assert_eq!(bytes, data, "round {round}");
        assert!(readback.is_free(), "free again after the take");
        assert_eq!(readback.try_take(device).unwrap(), None);
    }
}

#[test]
fn a_timer_reads_back_without_waiting() {
    let Some(ctx) = test_context() else { return };
    let Some(timer) = GpuTimer::new(&ctx).filter(|t| t.inside_encoders) else {
        println!("skipping: the adapter has no timestamps inside encoders");
        return;
    };
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    timer.write(&mut encoder, 0);
    timer.write(&mut encoder, 1);
    timer.resolve(&mut encoder);
    ctx.queue.submit([encoder.finish()]);
    timer.request();
    assert!(!timer.is_free());
    let ms = loop {
        if let Some(ms) = timer.try_read_ms(&ctx.device).unwrap() {
            break ms;
        }
        std::thread::yield_now();
    };
    assert!((0.0..1e4).contains(&ms), "{ms} ms");
    assert!(timer.is_free());
}
