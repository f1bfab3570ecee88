// From linear radiance to the display, on the GPU: the twins of
// aresky_frame::tonemap (ToneMapper::apply, srgb_encode) and a blit.

struct Display {
    // Input texture size, output size (pixels).
    input_size: vec2<f32>,
    output_size: vec2<f32>,
    exposure: f32,
    // A TONE_* code (ToneMapper as u32, from the prelude).
    mapper: u32,
    // 1: triangular dither before the 8-bit target rounds (Quantise).
    dither: u32,
}
@group(0) @binding(0) var<uniform> display: Display;
@group(0) @binding(1) var source: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let xy = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(xy * 2.0 - 1.0, 0.0, 1.0);
}

// ToneMapper::apply: the curve at x ≥ 0.
fn apply(mapper: u32, x_in: f32) -> f32 {
    let x = max(x_in, 0.0);
    switch mapper {
        case TONE_REINHARD: { return x / (1.0 + x); }
        case TONE_EXPONENTIAL: { return 1.0 - exp(-x); }
        case TONE_ACES: {
            return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
        }
        default: { return min(x, 1.0); }
    }
}

// srgb_encode: the sRGB transfer function (IEC 61966-2-1) of v in [0, 1].
fn srgb_encode(v_in: f32) -> f32 {
    let v = clamp(v_in, 0.0, 1.0);
    if v <= 0.0031308 {
        return 12.92 * v;
    }
    return 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

// A NaN or ±∞ radiance reads as 0: tonemap::to_srgb8_quantised's `is_finite`
// test.
fn finite_or_zero(v: vec3<f32>) -> vec3<f32> {
    // NaN fails every comparison; ±∞ exceeds the largest f32.
    let ok = (v == v) & (abs(v) <= vec3<f32>(3.4e38));
    return select(vec3<f32>(0.0), v, ok);
}

// The source at output pixel `p`: bilinear between texel centres (exact
// texels when the sizes agree), with textureLoad (rgba32float need not be
// filterable).
// No Rust twin: the CPU tone-maps the image at its own size (the display's
// resampling is GPU only).
fn source_at(p: vec2<f32>) -> vec3<f32> {
    let s = p * display.input_size / display.output_size - 0.5;
    let hi = vec2<i32>(display.input_size) - 1;
    let base = floor(s);
    let f = s - base;
    let i0 = clamp(vec2<i32>(base), vec2<i32>(0), hi);
    let i1 = clamp(vec2<i32>(base) + 1, vec2<i32>(0), hi);
    let a = finite_or_zero(textureLoad(source, vec2<i32>(i0.x, i0.y), 0).rgb);
    let b = finite_or_zero(textureLoad(source, vec2<i32>(i1.x, i0.y), 0).rgb);
    let c = finite_or_zero(textureLoad(source, vec2<i32>(i0.x, i1.y), 0).rgb);
    let d = finite_or_zero(textureLoad(source, vec2<i32>(i1.x, i1.y), 0).rgb);
    return mix(mix(a, b, f.x), mix(c, d, f.x), f.y);
}

// hash: the 32-bit integer hash of tonemap.rs.
fn hash(x_in: u32) -> u32 {
    var x = x_in;
    x ^= x >> 16u;
    x *= 0x7feb352du;
    x ^= x >> 15u;
    x *= 0x846ca68bu;
    return x ^ (x >> 16u);
}

// triangular_noise: TPDF noise in (−1, 1) steps for pixel (x, y), channel c.
fn triangular_noise(x: u32, y: u32, c: u32) -> f32 {
    let h = hash(x ^ hash(y ^ hash(c)));
    let u1 = f32(h & 0xffffu) / 65536.0;
    let u2 = f32(h >> 16u) / 65536.0;
    return u1 + u2 - 1.0;
}

// One encoded channel, dithered as to_srgb8_quantised does (never at the
// curve's ends); the 8-bit target then rounds to the nearest step.
// The channel step of tonemap::to_srgb8_quantised.
fn quantised(e: f32, pixel: vec2<u32>, c: u32) -> f32 {
    if display.dither == 0u || e <= 0.0 || e >= 1.0 {
        return e;
    }
    return clamp(e + triangular_noise(pixel.x, pixel.y, c) / 255.0, 0.0, 1.0);
}

@fragment
fn fs_tone_map(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    let v = source_at(p.xy) * display.exposure;
    let pixel = vec2<u32>(p.xy);
    return vec4<f32>(
        quantised(srgb_encode(apply(display.mapper, v.r)), pixel, 0u),
        quantised(srgb_encode(apply(display.mapper, v.g)), pixel, 1u),
        quantised(srgb_encode(apply(display.mapper, v.b)), pixel, 2u),
        1.0,
    );
}

// Copies an already display-encoded image (to a swapchain of another
// format or size).
@fragment
fn fs_blit(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(source_at(p.xy), 1.0);
}
