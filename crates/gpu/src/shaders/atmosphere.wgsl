// Evaluation of the precomputed atmosphere on the GPU. Each function mirrors
// the Rust function of the same name in aresky-atmosphere (physics/geometry,
// tables/parameterization, tables/lookup, tables/grid, physics/phase,
// evaluate/sky); the comments name the equation or the Rust source. Lengths
// in metres, angles as cosines, radiance in W m⁻² sr⁻¹ nm⁻¹.
//
// Tables are read with textureLoad and interpolated here, not by the
// sampler: the CPU's interpolation (geometric in μs and ν under a low sun,
// and in r for rays that miss the ground) is reproduced exactly and no
// filterable-float feature is needed.

struct Atmosphere {
    solar_irradiance: vec4<f32>,
    solar_radiance: vec4<f32>,
    ground_albedo: vec4<f32>,
    // Asymmetry parameter per channel (Cornette–Shanks, Henyey–Greenstein;
    // the two-term phase function's g1).
    mie_phase_g: vec4<f32>,
    // The two-term phase function's g2 and first lobe's weight α.
    mie_phase_g2: vec4<f32>,
    mie_phase_alpha: vec4<f32>,
    bottom_radius: f32,
    top_radius: f32,
    mu_s_min: f32,
    sun_angular_radius: f32,
    // A PHASE_* code (tables::PhaseCode).
    mie_phase_model: u32,
    phase_points: u32,
    // Scattering table sizes (r, μ, μs, ν).
    scattering_dims: vec4<u32>,
    // Transmittance (μ, r) and irradiance (μs, r) table sizes.
    table_dims: vec4<u32>,
}

@group(0) @binding(0) var<uniform> atmosphere: Atmosphere;
// Optical depth to the top boundary: x = μ, y = r.
@group(0) @binding(1) var optical_depth_texture: texture_2d<f32>;
// Sky irradiance: x = μs, y = r.
@group(0) @binding(2) var irradiance_texture: texture_2d<f32>;
// 4D tables in 3D textures: x = μs·Nν + ν, y = μ, z = r.
@group(0) @binding(3) var scattering_texture: texture_3d<f32>;
@group(0) @binding(4) var single_mie_scattering_texture: texture_3d<f32>;
// ln p of a tabulated phase function at u = sin(θ/2) = i / (n − 1).
@group(0) @binding(5) var<storage, read> phase_table: array<vec4<f32>>;
// Bilinear where the device filters rgba32float (HARDWARE_FILTERING).
@group(0) @binding(6) var table_sampler: sampler;

// The constants PI, LOG_FLOOR, HORIZON_BAND_MU, LIFT_MARGIN_M,
// MAX_LIFT_FRACTION, IRRADIANCE_MU_S_MIN, SHADOW_WEIGHT_MU_S,
// MU_S_ANGLE_WEIGHT and the PHASE_* codes come from their Rust definitions
// (aresky_gpu::tables::atmosphere_prelude).

// Set by the pass: read the scattering tables with one bilinear sample in
// (μ, ν) per (r, μs) texel pair instead of four loads. The precomputation
// keeps exact texel loads.
override HARDWARE_FILTERING: bool = false;


// ---- physics::geometry ----------------------------------------------------

fn clamp_cosine(mu: f32) -> f32 {
    return clamp(mu, -1.0, 1.0);
}

fn safe_sqrt(a: f32) -> f32 {
    return sqrt(max(a, 0.0));
}

fn clamp_radius(r: f32) -> f32 {
    return clamp(r, atmosphere.bottom_radius, atmosphere.top_radius);
}

// r² − bottom², as (r − b)(r + b) to keep f32 precision near the ground.
fn rho_squared(r: f32) -> f32 {
    let b = atmosphere.bottom_radius;
    return (r - b) * (r + b);
}

fn horizon_length_m() -> f32 {
    let b = atmosphere.bottom_radius;
    let t = atmosphere.top_radius;
    return safe_sqrt((t - b) * (t + b));
}

// Largest root of |x + d v|² = top².
fn distance_to_top_boundary(r: f32, mu: f32) -> f32 {
    let t = atmosphere.top_radius;
    let disc = r * mu * r * mu - (r - t) * (r + t);
    return max(-r * mu + safe_sqrt(disc), 0.0);
}

// Smallest root of |x + d v|² = bottom².
fn distance_to_bottom_boundary(r: f32, mu: f32) -> f32 {
    let disc = r * mu * r * mu - rho_squared(r);
    return max(-r * mu - safe_sqrt(disc), 0.0);
}

fn ray_intersects_ground(r: f32, mu: f32) -> bool {
    return mu < 0.0 && r * mu * r * mu - rho_squared(r) >= 0.0;
}

fn mu_horizon(r: f32) -> f32 {
    return -safe_sqrt(rho_squared(r)) / r;
}

// (radius, zenith cosine) at distance d along (r, μ).
fn point_along_ray(r: f32, mu: f32, d: f32) -> vec2<f32> {
    let r_d = sqrt(max(d * d + 2.0 * r * mu * d + r * r, 0.0));
    var mu_d = 1.0;
    if r_d > 0.0 {
        mu_d = clamp_cosine((r * mu + d) / r_d);
    }
    return vec2<f32>(r_d, mu_d);
}

// ---- tables::grid ---------------------------------------------------------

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
fn sample_slice_filtered(table: texture_3d<f32>, ir: u32, imus: u32, rm: RMuWeights, sn: MuSNuWeights) -> vec3<f32> {
    let size = vec3<f32>(textureDimensions(table));
    let x = f32(imus * atmosphere.scattering_dims.w + sn.inu) + sn.fnu + 0.5;
    let y = f32(rm.imu) + rm.fmu + 0.5;
    let z = f32(ir) + 0.5;
    return textureSampleLevel(table, table_sampler, vec3<f32>(x, y, z) / size, 0.0).rgb;
}

// sample_table_4d, with hardware bilinear filtering in (μ, ν) if enabled.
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

// ---- tables::parameterization ---------------------------------------------

// TransmittanceGrid::unit_from_r_mu: (x_μ, x_r).
fn transmittance_unit_from_r_mu(r: f32, mu: f32) -> vec2<f32> {
    return transmittance_unit_from_r_rho_mu(r, safe_sqrt(rho_squared(r)), mu);
}

// The same with ρ = √(r² − bottom²) given (precise near the ground, where
// r − bottom is below f32 resolution).
fn transmittance_unit_from_r_rho_mu(r: f32, rho: f32, mu: f32) -> vec2<f32> {
    let h = horizon_length_m();
    let d = distance_to_top_boundary(r, mu);
    let d_min = atmosphere.top_radius - r;
    let d_max = rho + h;
    var x_mu = 0.0;
    if d_max > d_min {
        x_mu = (d - d_min) / (d_max - d_min);
    }
    return vec2<f32>(x_mu, rho / h);
}

// ScatteringGrid::unit_from_r
fn unit_from_r(r: f32) -> f32 {
    return safe_sqrt(rho_squared(r)) / horizon_length_m();
}

// parameterization::unit_from_sky_distance: x of y = 3x² / (1 + 2x).
fn unit_from_sky_distance(y: f32) -> f32 {
    return (y + sqrt(y * y + 3.0 * y)) / 3.0;
}

// parameterization::sky_distance_from_unit
fn sky_distance_from_unit(x: f32) -> f32 {
    return 3.0 * x * x / (1.0 + 2.0 * x);
}

// ScatteringGrid::unit_from_mu
fn unit_from_mu(r: f32, mu: f32, intersects_ground: bool) -> f32 {
    let h = horizon_length_m();
    let rho2 = rho_squared(r);
    let rho = safe_sqrt(rho2);
    let r_mu = r * mu;
    let disc = r_mu * r_mu - rho2;
    if intersects_ground {
        let d = -r_mu - safe_sqrt(disc);
        let d_min = r - atmosphere.bottom_radius;
        let d_max = rho;
        if d_max == d_min {
            return 0.0;
        }
        return clamp((d - d_min) / (d_max - d_min), 0.0, 1.0);
    }
    let d = -r_mu + safe_sqrt(disc + h * h);
    let d_min = atmosphere.top_radius - r;
    let d_max = rho + h;
    return unit_from_sky_distance(clamp((d - d_min) / (d_max - d_min), 0.0, 1.0));
}

// ScatteringGrid::unit_from_mu_s (Bruneton 2017's map)
fn unit_from_mu_s(mu_s: f32) -> f32 {
    let b = atmosphere.bottom_radius;
    let d_min = atmosphere.top_radius - b;
    let d_max = horizon_length_m();
    let d = distance_to_top_boundary(b, mu_s);
    let a = (d - d_min) / (d_max - d_min);
    let big_d = distance_to_top_boundary(b, atmosphere.mu_s_min);
    let big_a = (big_d - d_min) / (d_max - d_min);
    let x_bruneton = clamp(max(1.0 - a / big_a, 0.0) / (1.0 + a), 0.0, 1.0);
    // acos by the CPU's polynomial: a GPU's acos may be 10⁻⁴ rad off.
    let x_angle = 1.0 - acos_poly(mu_s) / acos_poly(atmosphere.mu_s_min);
    return blend_mu_s_units(x_bruneton, x_angle);
}

// math::acos_poly (Abramowitz & Stegun 4.4.46).
fn acos_poly(x: f32) -> f32 {
    let a = min(abs(x), 1.0);
    var p = -0.0012624911;
    p = p * a + 0.0066700901;
    p = p * a - 0.0170881256;
    p = p * a + 0.0308918810;
    p = p * a - 0.0501743046;
    p = p * a + 0.0889789874;
    p = p * a - 0.2145988016;
    p = p * a + 1.5707963050;
    let r = sqrt(1.0 - a) * p;
    return select(r, PI - r, x < 0.0);
}

// math::atan_poly (Abramowitz & Stegun 4.4.49), |z| ≤ 1.
fn atan_poly(z: f32) -> f32 {
    let z2 = z * z;
    var p = 0.0028662257;
    p = p * z2 - 0.0161657367;
    p = p * z2 + 0.0429096138;
    p = p * z2 - 0.0752896400;
    p = p * z2 + 0.1065626393;
    p = p * z2 - 0.1420889944;
    p = p * z2 + 0.1999355085;
    p = p * z2 - 0.3333314528;
    p = p * z2 + 1.0;
    return z * p;
}

// math::angle_from_cos_sin: the angle in [0, π] of cosine ∝ c, sine ∝ s ≥ 0.
fn angle_from_cos_sin(c: f32, s_in: f32) -> f32 {
    let ac = abs(c);
    let s = max(s_in, 0.0);
    var a = 0.0;
    if ac >= s {
        if ac > 0.0 {
            a = atan_poly(s / ac);
        }
    } else {
        a = 0.5 * PI - atan_poly(ac / s);
    }
    return select(a, PI - a, c < 0.0);
}

// parameterization::blend_mu_s_units
fn blend_mu_s_units(x_bruneton: f32, x_angle: f32) -> f32 {
    return clamp((1.0 - MU_S_ANGLE_WEIGHT) * x_bruneton + MU_S_ANGLE_WEIGHT * x_angle, 0.0, 1.0);
}

// parameterization::cos_sun_azimuth
fn cos_sun_azimuth(mu: f32, mu_s: f32, nu: f32) -> f32 {
    let s = safe_sqrt((1.0 - mu * mu) * (1.0 - mu_s * mu_s));
    if s > 1e-6 {
        return clamp((nu - mu * mu_s) / s, -1.0, 1.0);
    }
    return 1.0;
}

// parameterization::unit_from_azimuth. acos_poly, not the built-in acos:
// Vulkan lets acos err by thousands of ulps (lavapipe: 3e-5 rad at
// cos φ = −0.98), the polynomial by 2e-8 rad on every driver.
fn unit_from_azimuth(cos_phi: f32) -> f32 {
    return 1.0 - sqrt(acos_poly(clamp(cos_phi, -1.0, 1.0)) / PI);
}

// ScatteringGrid::unit_from_nu
fn unit_from_nu(mu: f32, mu_s: f32, nu: f32) -> f32 {
    return unit_from_azimuth(cos_sun_azimuth(mu, mu_s, nu));
}

// ScatteringGrid::r_mu_weights
fn r_mu_weights(r: f32, mu: f32, intersects_ground: bool) -> RMuWeights {
    let lr = lerp_index(unit_from_r(r), atmosphere.scattering_dims.x);
    let half = atmosphere.scattering_dims.y / 2u;
    let x = unit_from_mu(r, mu, intersects_ground);
    if intersects_ground {
        let lm = lerp_index(1.0 - x, half);
        return RMuWeights(lr.i, lr.f, lm.i, lm.f);
    }
    let lm = lerp_index(x, half);
    return RMuWeights(lr.i, lr.f, lm.i + half, lm.f);
}

// parameterization::sun_azimuth: φ ∈ [0, π] from cos φ and the sun's
// component across the view's vertical plane (exact where acos of a
// rounded cos φ is not: near 0 and π).
fn sun_azimuth(mu: f32, mu_s: f32, nu: f32, across: f32) -> f32 {
    let sin_s = safe_sqrt(1.0 - mu_s * mu_s);
    var sin_phi = 0.0;
    if sin_s > 1e-6 {
        sin_phi = min(abs(across) / sin_s, 1.0);
    }
    return angle_from_cos_sin(cos_sun_azimuth(mu, mu_s, nu), sin_phi);
}

// parameterization::unit_from_azimuth_angle
fn unit_from_azimuth_angle(phi: f32) -> f32 {
    return 1.0 - sqrt(clamp(phi, 0.0, PI) / PI);
}

// ScatteringGrid::mu_s_nu_weights
fn mu_s_nu_weights(mu: f32, mu_s: f32, nu: f32) -> MuSNuWeights {
    return mu_s_nu_weights_from_units(unit_from_mu_s(mu_s), unit_from_nu(mu, mu_s, nu));
}

// ScatteringGrid::mu_s_nu_weights_across
fn mu_s_nu_weights_across(mu: f32, mu_s: f32, nu: f32, across: f32) -> MuSNuWeights {
    let x_nu = unit_from_azimuth_angle(sun_azimuth(mu, mu_s, nu, across));
    return mu_s_nu_weights_from_units(unit_from_mu_s(mu_s), x_nu);
}

// parameterization::sun_across: sun · (up × view) / |up × view|, 0 for a
// vertical ray.
fn sun_across(up: vec3<f32>, view: vec3<f32>, sun: vec3<f32>) -> f32 {
    let n = cross(up, view);
    let l = length(n);
    if l > 1e-6 {
        return dot(sun, n) / l;
    }
    return 0.0;
}

// ScatteringGrid::mu_s_nu_weights_from_units
fn mu_s_nu_weights_from_units(x_mu_s: f32, x_nu: f32) -> MuSNuWeights {
    let n_nu = atmosphere.scattering_dims.w;
    let ls = lerp_index(x_mu_s, atmosphere.scattering_dims.z);
    let ln = lerp_index(x_nu, n_nu);
    var inu = ln.i;
    var fnu = ln.f;
    if fnu < 1e-6 {
        fnu = 0.0;
    } else if fnu > 1.0 - 1e-6 {
        inu += 1u;
        fnu = 0.0;
    }
    if inu + 1u >= n_nu {
        fnu = 0.0;
    }
    return MuSNuWeights(ls.i, ls.f, min(inu, n_nu - 1u), fnu);
}

// IrradianceGrid::unit_from_r_mu_s: (x_μs, x_r).
fn irradiance_unit_from_r_mu_s(r: f32, mu_s: f32) -> vec2<f32> {
    let b = atmosphere.bottom_radius;
    let x_r = (r - b) / (atmosphere.top_radius - b);
    let x_mu_s = (mu_s - IRRADIANCE_MU_S_MIN) / (1.0 - IRRADIANCE_MU_S_MIN);
    return vec2<f32>(x_mu_s, x_r);
}

// ---- tables::lookup -------------------------------------------------------

fn optical_depth_to_top_atmosphere_boundary(r: f32, mu: f32) -> vec3<f32> {
    let uv = transmittance_unit_from_r_mu(r, mu);
    return sample_table_2d(optical_depth_texture, uv.x, uv.y, atmosphere.table_dims.xy);
}

fn optical_depth_to_top_atmosphere_boundary_rho(r: f32, rho: f32, mu: f32) -> vec3<f32> {
    let uv = transmittance_unit_from_r_rho_mu(r, rho, mu);
    return sample_table_2d(optical_depth_texture, uv.x, uv.y, atmosphere.table_dims.xy);
}

fn transmittance_to_top_atmosphere_boundary(r: f32, mu: f32) -> vec3<f32> {
    return exp(-optical_depth_to_top_atmosphere_boundary(r, mu));
}

// Transmittance over d metres along (r, μ) from two optical depths to the
// top (reversed rays for rays that meet the ground).
fn transmittance_along_ray(r: f32, mu: f32, d: f32, intersects_ground: bool) -> vec3<f32> {
    let p = point_along_ray(r, mu, d);
    let r_d = clamp_radius(p.x);
    var tau: vec3<f32>;
    if intersects_ground {
        tau = optical_depth_to_top_atmosphere_boundary(r_d, -p.y)
            - optical_depth_to_top_atmosphere_boundary(r, -mu);
    } else {
        tau = optical_depth_to_top_atmosphere_boundary(r, mu)
            - optical_depth_to_top_atmosphere_boundary(r_d, p.y);
    }
    return exp(-max(tau, vec3<f32>(0.0)));
}

// Fraction of the sun disc above the horizon (Bruneton's smoothstep).
fn sun_visible_fraction(r: f32, mu_s: f32) -> f32 {
    return sun_visible_fraction_rho(r, safe_sqrt(rho_squared(r)), mu_s);
}

fn sun_visible_fraction_rho(r: f32, rho: f32, mu_s: f32) -> f32 {
    let sin_theta_h = atmosphere.bottom_radius / r;
    let cos_theta_h = -rho / r;
    let e = sin_theta_h * atmosphere.sun_angular_radius;
    return smoothstep(-e, e, mu_s - cos_theta_h);
}

// AtmosphereModel::transmittance_to_sun (radius clamped to the shell).
fn transmittance_to_sun(r_in: f32, mu_s: f32) -> vec3<f32> {
    let r = clamp_radius(r_in);
    let v = sun_visible_fraction(r, mu_s);
    if v == 0.0 {
        return vec3<f32>(0.0);
    }
    return transmittance_to_top_atmosphere_boundary(r, mu_s) * v;
}

// transmittance_to_sun at radius r (in the shell) with ρ given.
fn transmittance_to_sun_rho(r: f32, rho: f32, mu_s: f32) -> vec3<f32> {
    let v = sun_visible_fraction_rho(r, rho, mu_s);
    if v == 0.0 {
        return vec3<f32>(0.0);
    }
    return exp(-optical_depth_to_top_atmosphere_boundary_rho(r, rho, mu_s)) * v;
}

// AtmosphereModel::transmittance_to_top (0 for rays that meet the ground).
fn transmittance_to_top(r_in: f32, mu: f32) -> vec3<f32> {
    let r = clamp_radius(r_in);
    if ray_intersects_ground(r, mu) {
        return vec3<f32>(0.0);
    }
    return transmittance_to_top_atmosphere_boundary(r, mu);
}

fn irradiance(r: f32, mu_s: f32) -> vec3<f32> {
    let uv = irradiance_unit_from_r_mu_s(r, mu_s);
    return sample_table_2d(irradiance_texture, uv.x, uv.y, atmosphere.table_dims.zw);
}

// ---- physics::phase -------------------------------------------------------

// Paper eq. 2.
fn rayleigh_phase(nu: f32) -> f32 {
    return 3.0 / (16.0 * PI) * (1.0 + nu * nu);
}

// Paper eq. 5.
fn cornette_shanks_phase(g: vec3<f32>, nu: f32) -> vec3<f32> {
    let k = 3.0 / (8.0 * PI) * (1.0 - g * g) / (2.0 + g * g);
    let denom = max(1.0 + g * g - 2.0 * g * nu, vec3<f32>(1e-30));
    return k * (1.0 + nu * nu) / (denom * sqrt(denom));
}

fn henyey_greenstein_phase(g: vec3<f32>, nu: f32) -> vec3<f32> {
    let denom = max(1.0 + g * g - 2.0 * g * nu, vec3<f32>(1e-30));
    return (1.0 - g * g) / (4.0 * PI * denom * sqrt(denom));
}

// two_term_henyey_greenstein_phase: α HG(g1) + (1 − α) HG(g2).
fn two_term_henyey_greenstein_phase(g1: vec3<f32>, g2: vec3<f32>, alpha: vec3<f32>, nu: f32) -> vec3<f32> {
    return alpha * henyey_greenstein_phase(g1, nu) + (1.0 - alpha) * henyey_greenstein_phase(g2, nu);
}

// TabulatedPhase::evaluate: ln p linear in u = sin(θ/2).
fn tabulated_phase(nu: f32) -> vec3<f32> {
    let n = atmosphere.phase_points;
    let u = sqrt(max(0.5 * (1.0 - nu), 0.0));
    let x = min(u, 1.0) * f32(n - 1u);
    let i = min(u32(x), n - 2u);
    let f = x - f32(i);
    return exp(mix(phase_table[i].xyz, phase_table[i + 1u].xyz, f));
}

// AtmosphereParameters::mie_phase
fn mie_phase(nu: f32) -> vec3<f32> {
    switch atmosphere.mie_phase_model {
        case PHASE_CORNETTE_SHANKS: {
            return cornette_shanks_phase(atmosphere.mie_phase_g.xyz, nu);
        }
        case PHASE_HENYEY_GREENSTEIN: {
            return henyey_greenstein_phase(atmosphere.mie_phase_g.xyz, nu);
        }
        case PHASE_TABULATED: {
            return tabulated_phase(nu);
        }
        case PHASE_TWO_TERM_HENYEY_GREENSTEIN: {
            let a = atmosphere;
            return two_term_henyey_greenstein_phase(a.mie_phase_g.xyz, a.mie_phase_g2.xyz, a.mie_phase_alpha.xyz, nu);
        }
        default: {
            return vec3<f32>(0.0);
        }
    }
}

// ---- evaluate::sky --------------------------------------------------------

struct SkySample {
    radiance: vec3<f32>,
    transmittance: vec3<f32>,
}

struct RayInAtmosphere {
    r: f32,
    mu: f32,
    mu_s: f32,
    nu: f32,
    // The sun's component across the ray's vertical plane (sun_across), the
    // same all along the ray.
    across: f32,
    // Distance the camera was moved forward to enter the atmosphere, m.
    entry_m: f32,
    hits: bool,
}

// AtmosphereModel::enter: moves a camera outside the atmosphere to where
// its ray enters it; a camera below the ground sphere is put on it.
fn enter(camera_in: vec3<f32>, view: vec3<f32>, sun: vec3<f32>) -> RayInAtmosphere {
    let top = atmosphere.top_radius;
    let bottom = atmosphere.bottom_radius;
    var camera = camera_in;
    let r0 = length(camera);
    if r0 < bottom && r0 > 0.0 {
        camera *= bottom / r0;
    }
    var r = length(camera);
    var rmu = dot(camera, view);
    var entry_m = 0.0;
    if r > top {
        // top² − (distance of closest approach)², from |camera × view|
        // (no cancellation for far cameras), as the CPU twin.
        let perp = cross(camera, view);
        let disc = top * top - dot(perp, perp);
        if disc < 0.0 || rmu >= 0.0 {
            return RayInAtmosphere(r, 0.0, 0.0, 0.0, 0.0, 0.0, false);
        }
        let d = -rmu - sqrt(disc);
        if d <= 0.0 {
            return RayInAtmosphere(r, 0.0, 0.0, 0.0, 0.0, 0.0, false);
        }
        r = top;
        rmu = -sqrt(disc);
        entry_m = d;
    }
    let cam = camera + view * entry_m;
    return RayInAtmosphere(
        r,
        clamp(rmu / r, -1.0, 1.0),
        clamp(dot(cam, sun) / r, -1.0, 1.0),
        clamp(dot(view, sun), -1.0, 1.0),
        sun_across(cam / r, view, sun),
        entry_m,
        true
    );
}

struct ScatteringPair {
    // Rayleigh single + all multiple orders divided by the Rayleigh phase.
    rayleigh: vec3<f32>,
    // Single Mie without its phase function.
    mie: vec3<f32>,
}

fn geometric_mix(a: vec3<f32>, b: vec3<f32>, f: f32) -> vec3<f32> {
    return max(exp(mix(log(a + LOG_FLOOR), log(b + LOG_FLOOR), f)) - LOG_FLOOR, vec3<f32>(0.0));
}

fn sample_scattering_table(table: texture_3d<f32>, rm: RMuWeights, sn: MuSNuWeights, ground: bool, geometric: f32) -> vec3<f32> {
    if ground || rm.fr == 0.0 {
        return sample_in_mu_s_nu(table, rm, sn, geometric);
    }
    // Sky rays: radiance falls about exponentially with altitude.
    let lo = sample_in_mu_s_nu(table, RMuWeights(rm.ir, 0.0, rm.imu, rm.fmu), sn, geometric);
    let hi = sample_in_mu_s_nu(table, RMuWeights(rm.ir + 1u, 0.0, rm.imu, rm.fmu), sn, geometric);
    return geometric_mix(lo, hi, rm.fr);
}

// AtmosphereModel::combined_scattering
fn combined_scattering(r: f32, mu: f32, mu_s: f32, nu: f32, across: f32, ground: bool) -> ScatteringPair {
    let rm = r_mu_weights(r, mu, ground);
    let sn = mu_s_nu_weights_across(mu, mu_s, nu, across);
    let geometric = shadow_weight(mu_s);
    return ScatteringPair(
        sample_scattering_table(scattering_texture, rm, sn, ground, geometric),
        sample_scattering_table(single_mie_scattering_texture, rm, sn, ground, geometric)
    );
}

fn apply_phases(s: ScatteringPair, nu: f32) -> vec3<f32> {
    return s.rayleigh * rayleigh_phase(nu) + s.mie * mie_phase(nu);
}

// AtmosphereModel::sky_radiance: radiance along the ray until it leaves the
// atmosphere or meets the ground sphere (no sun disc, no ground light).
fn sky_radiance(camera: vec3<f32>, view_in: vec3<f32>, sun_in: vec3<f32>) -> SkySample {
    let view = normalize(view_in);
    let sun = normalize(sun_in);
    let ray = enter(camera, view, sun);
    if !ray.hits {
        return SkySample(vec3<f32>(0.0), vec3<f32>(1.0));
    }
    let ground = ray_intersects_ground(ray.r, ray.mu);
    var transmittance = vec3<f32>(0.0);
    if !ground {
        transmittance = transmittance_to_top(ray.r, ray.mu);
    }
    let s = combined_scattering(ray.r, ray.mu, ray.mu_s, ray.nu, ray.across, ground);
    return SkySample(apply_phases(s, ray.nu), transmittance);
}

// AtmosphereModel::scattering_to_distance: the paper's rough-terrain
// correction (section 5.2), L(x) − T(x, p) L(p).
fn scattering_to_distance(r: f32, mu: f32, mu_s: f32, nu: f32, across: f32, d_in: f32) -> SkySample {
    let ground = ray_intersects_ground(r, mu);
    var d = d_in;
    if ground {
        d = min(d, distance_to_bottom_boundary(r, mu));
    }
    let t = transmittance_along_ray(r, mu, d, ground);
    let s0 = combined_scattering(r, mu, mu_s, nu, across, ground);
    let p = point_along_ray(r, mu, d);
    let r_p = clamp_radius(p.x);
    let mu_s_p = clamp((r * mu_s + d * nu) / r_p, -1.0, 1.0);
    let s1 = combined_scattering(r_p, p.y, mu_s_p, nu, across, ground);
    let s = ScatteringPair(
        max(s0.rayleigh - t * s1.rayleigh, vec3<f32>(0.0)),
        max(s0.mie - t * s1.mie, vec3<f32>(0.0))
    );
    return SkySample(apply_phases(s, nu), t);
}

// AtmosphereModel::lift_above_ground: translates a segment dipping below
// the ground sphere (terrain below the datum) so its lowest point is on it.
fn lift_above_ground(camera: vec3<f32>, view: vec3<f32>, dist: f32) -> vec3<f32> {
    let t_min = clamp(-dot(camera, view), 0.0, dist);
    let lowest = camera + view * t_min;
    let r_min = length(lowest);
    let bottom = atmosphere.bottom_radius;
    let max_dip = MAX_LIFT_FRACTION * (atmosphere.top_radius - bottom);
    if r_min >= bottom || r_min == 0.0 || bottom - r_min > max_dip {
        return camera;
    }
    return camera + lowest / r_min * (bottom - r_min + LIFT_MARGIN_M);
}

// AtmosphereModel::segment
fn segment(camera_in: vec3<f32>, view: vec3<f32>, dist: f32, sun: vec3<f32>) -> SkySample {
    let camera = lift_above_ground(camera_in, view, dist);
    let ray = enter(camera, view, sun);
    if ray.hits && dist > ray.entry_m {
        return scattering_to_distance(ray.r, ray.mu, ray.mu_s, ray.nu, ray.across, dist - ray.entry_m);
    }
    return SkySample(vec3<f32>(0.0), vec3<f32>(1.0));
}

// AtmosphereModel::sky_radiance_to_point: aerial perspective between the
// camera and a point (above or below the ground sphere).
fn sky_radiance_to_point(camera: vec3<f32>, point: vec3<f32>, sun_in: vec3<f32>) -> SkySample {
    let sun = normalize(sun_in);
    let nothing = SkySample(vec3<f32>(0.0), vec3<f32>(1.0));
    let to_point = point - camera;
    let dist = length(to_point);
    if dist == 0.0 {
        return nothing;
    }
    let view = to_point / dist;
    let start = lift_above_ground(camera, view, dist);
    let ray = enter(start, view, sun);
    if !ray.hits || dist <= ray.entry_m {
        return nothing;
    }
    let origin = start + view * ray.entry_m;
    let d = dist - ray.entry_m;
    let mu_h = mu_horizon(ray.r);
    if abs(ray.mu - mu_h) >= HORIZON_BAND_MU {
        return scattering_to_distance(ray.r, ray.mu, ray.mu_s, ray.nu, ray.across, d);
    }
    // Inside the band around the horizon: interpolate between the rays at
    // its edges, in the vertical plane of the view.
    let up = origin / ray.r;
    var horizontal = view - up * dot(view, up);
    if length(horizontal) > 0.0 {
        horizontal = normalize(horizontal);
    } else {
        horizontal = normalize(select(cross(up, vec3<f32>(1.0, 0.0, 0.0)), cross(up, vec3<f32>(0.0, 1.0, 0.0)), abs(up.x) > 0.9));
    }
    let mu_lo = mu_h - HORIZON_BAND_MU;
    let mu_hi = mu_h + HORIZON_BAND_MU;
    let lo = segment(origin, horizontal * safe_sqrt(1.0 - mu_lo * mu_lo) + up * mu_lo, d, sun);
    let hi = segment(origin, horizontal * safe_sqrt(1.0 - mu_hi * mu_hi) + up * mu_hi, d, sun);
    let f = (ray.mu - mu_lo) / (mu_hi - mu_lo);
    return SkySample(mix(lo.radiance, hi.radiance, f), mix(lo.transmittance, hi.transmittance, f));
}

struct Irradiance {
    sun: vec3<f32>,
    sky: vec3<f32>,
}

// AtmosphereModel::sun_and_sky_irradiance, W m⁻² nm⁻¹: the sky part scales
// the horizontal-surface table by (1 + n·z)/2.
fn sun_and_sky_irradiance(point: vec3<f32>, normal_in: vec3<f32>, sun_in: vec3<f32>) -> Irradiance {
    let sun = normalize(sun_in);
    let normal = normalize(normal_in);
    let r = length(point);
    let up = point / r;
    let mu_s = clamp(dot(up, sun), -1.0, 1.0);
    let rc = clamp_radius(r);
    let sky = irradiance(rc, mu_s) * (0.5 * (1.0 + dot(normal, up)));
    let sun_e = atmosphere.solar_irradiance.xyz * transmittance_to_sun(rc, mu_s) * max(dot(normal, sun), 0.0);
    return Irradiance(sun_e, sky);
}
