// Table reads and their interpolation: the twins of
// aresky_atmosphere::tables::grid. Tables are read with textureLoad and
// interpolated here, not by the sampler, so the CPU's interpolation
// (geometric in μs and ν under a low sun, and in r for rays that miss the
// ground) is reproduced exactly.

struct LerpIndex {
    i: u32,
    f: f32,
}

fn lerp_index(x: f32, n: u32) -> LerpIndex {
    let f = clamp(x, 0.0, 1.0) * f32(n - 1u);
    let i = min(u32(f), n - 2u);
    return LerpIndex(i, f - f32(i));
}

// Bilinear sample of a vertex-centred 2D table at unit coordinates.
// Table2D::sample.
fn sample_table_2d(table: texture_2d<f32>, x: f32, y: f32, dims: vec2<u32>) -> vec3<f32> {
    let lx = lerp_index(x, dims.x);
    let ly = lerp_index(y, dims.y);
    let a = mix(
        textureLoad(table, vec2<u32>(lx.i, ly.i), 0).rgb,
        textureLoad(table, vec2<u32>(lx.i + 1u, ly.i), 0).rgb,
        lx.f
    );
    let b = mix(
        textureLoad(table, vec2<u32>(lx.i, ly.i + 1u), 0).rgb,
        textureLoad(table, vec2<u32>(lx.i + 1u, ly.i + 1u), 0).rgb,
        lx.f
    );
    return mix(a, b, ly.f);
}

struct RMuWeights {
    ir: u32,
    fr: f32,
    imu: u32,
    fmu: f32,
}

struct MuSNuWeights {
    imus: u32,
    fmus: f32,
    inu: u32,
    fnu: f32,
}

// Table4D::get: one texel of a 4D table in its 3D texture (x = μs·Nν + ν, y =
// μ, z = r).
fn load_4d(table: texture_3d<f32>, ir: u32, imu: u32, imus: u32, inu: u32) -> vec3<f32> {
    let n_nu = atmosphere.scattering_dims.w;
    return textureLoad(table, vec3<u32>(imus * n_nu + inu, imu, ir), 0).rgb;
}

// Table4D::sample: quadrilinear interpolation.
fn sample_table_4d(table: texture_3d<f32>, rm: RMuWeights, sn: MuSNuWeights) -> vec3<f32> {
    var acc = vec3<f32>(0.0);
    for (var dr = 0u; dr < 2u; dr++) {
        let wr = select(1.0 - rm.fr, rm.fr, dr == 1u);
        for (var dm = 0u; dm < 2u; dm++) {
            let wm = select(1.0 - rm.fmu, rm.fmu, dm == 1u);
            for (var ds = 0u; ds < 2u; ds++) {
                let w = wr * wm * select(1.0 - sn.fmus, sn.fmus, ds == 1u);
                if w == 0.0 {
                    continue;
                }
                var v = load_4d(table, rm.ir + dr, rm.imu + dm, sn.imus + ds, sn.inu);
                if sn.fnu != 0.0 {
                    v = mix(v, load_4d(table, rm.ir + dr, rm.imu + dm, sn.imus + ds, sn.inu + 1u), sn.fnu);
                }
                acc += v * w;
            }
        }
    }
    return acc;
}

// One (r, μs) slice of a 4D table, bilinear in (μ, ν) by the sampler: the
// same weights as sample_table_4d's (texel centres at i + 0.5; ν stays
// inside its μs block, μ inside its half of the table).
// No Rust twin: the sampler's bilinear filtering, which the CPU does in
// Table4D::sample; the pass tests hold the two together.
fn sample_slice_filtered(table: texture_3d<f32>, ir: u32, imus: u32, rm: RMuWeights, sn: MuSNuWeights) -> vec3<f32> {
    let size = vec3<f32>(textureDimensions(table));
    let x = f32(imus * atmosphere.scattering_dims.w + sn.inu) + sn.fnu + 0.5;
    let y = f32(rm.imu) + rm.fmu + 0.5;
    let z = f32(ir) + 0.5;
    return textureSampleLevel(table, table_sampler, vec3<f32>(x, y, z) / size, 0.0).rgb;
}

// sample_table_4d, with hardware bilinear filtering in (μ, ν) if enabled.
// Table4D::sample (see sample_slice_filtered).
fn sample_table_4d_fast(table: texture_3d<f32>, rm: RMuWeights, sn: MuSNuWeights) -> vec3<f32> {
    if !HARDWARE_FILTERING {
        return sample_table_4d(table, rm, sn);
    }
    var acc = sample_slice_filtered(table, rm.ir, sn.imus, rm, sn) * ((1.0 - rm.fr) * (1.0 - sn.fmus));
    if rm.fr != 0.0 {
        acc += sample_slice_filtered(table, rm.ir + 1u, sn.imus, rm, sn) * (rm.fr * (1.0 - sn.fmus));
    }
    if sn.fmus != 0.0 {
        acc += sample_slice_filtered(table, rm.ir, sn.imus + 1u, rm, sn) * ((1.0 - rm.fr) * sn.fmus);
        if rm.fr != 0.0 {
            acc += sample_slice_filtered(table, rm.ir + 1u, sn.imus + 1u, rm, sn) * (rm.fr * sn.fmus);
        }
    }
    return acc;
}

// grid::unfloor: exp(ln L) back to L, 0 where every tap was 0 (exp(ln floor)
// − floor is rounding).
fn unfloor(v: vec3<f32>) -> vec3<f32> {
    return select(v - LOG_FLOOR, vec3<f32>(0.0), v <= vec3<f32>(LOG_FLOOR * 1.0001));
}

// grid::shadow_weight: the weight of geometric (μs, ν) interpolation.
fn shadow_weight(mu_s: f32) -> f32 {
    let t = clamp((SHADOW_WEIGHT_MU_S - mu_s) / SHADOW_WEIGHT_MU_S, 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// Table4D::sample_in_mu_s_nu: linear in r and μ; in (μs, ν) linear blended
// with geometric (linear in ln(L + floor)) by `geometric`. Written as the
// quadrilinear lookup and geometric_in_mu_s_nu: lavapipe's shader compiler
// (LLVM) took over 10 minutes on this pass with the blend inside one loop.
fn sample_in_mu_s_nu(table: texture_3d<f32>, rm: RMuWeights, sn: MuSNuWeights, geometric: f32) -> vec3<f32> {
    let lin = sample_table_4d_fast(table, rm, sn);
    if geometric == 0.0 || (sn.fmus == 0.0 && sn.fnu == 0.0) {
        return lin;
    }
    return mix(lin, geometric_in_mu_s_nu(table, rm, sn), geometric);
}

// The geometric part of Table4D::sample_in_mu_s_nu.
fn geometric_in_mu_s_nu(table: texture_3d<f32>, rm: RMuWeights, sn: MuSNuWeights) -> vec3<f32> {
    var ln = vec3<f32>(0.0);
    for (var ds = 0u; ds < 2u; ds++) {
        let ws = select(1.0 - sn.fmus, sn.fmus, ds == 1u);
        for (var dn = 0u; dn < 2u; dn++) {
            let w = ws * select(1.0 - sn.fnu, sn.fnu, dn == 1u);
            if w == 0.0 {
                continue;
            }
            let v = sample_table_4d_fast(table, rm, MuSNuWeights(sn.imus + ds, 0.0, sn.inu + dn, 0.0));
            ln += log(max(v, vec3<f32>(0.0)) + LOG_FLOOR) * w;
        }
    }
    return max(exp(ln) - LOG_FLOOR, vec3<f32>(0.0));
}
