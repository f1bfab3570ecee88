// The precomputation on the GPU: one compute entry point per step of
// aresky_atmosphere::precompute (same names, same quadratures). Prepended:
// atmosphere.wgsl (group 0: constants, optical depth, phase table).

// The last members are sized to 16 bytes so that uniform arrays of layers
// and of profiles have strides that are multiples of 16 (32 and 144 bytes).
struct DensityLayer {
    width_m: f32,
    exp_term: f32,
    exp_scale_per_m: f32,
    linear_term_per_m: f32,
    @size(16) constant_term: f32,
}

struct DensityProfile {
    layers: array<DensityLayer, MAX_LAYERS>,
    @size(16) layer_count: u32,
}

struct Precompute {
    // m⁻¹ per channel.
    rayleigh_scattering: vec4<f32>,
    mie_scattering: vec4<f32>,
    mie_extinction: vec4<f32>,
    absorption_extinction: vec4<f32>,
    // path::ExtinctionEnvelope: Rayleigh, Mie, absorption coefficients.
    ladder_largest: vec4<f32>,
    ladder_smallest: vec4<f32>,
    // The per-channel factors of an accumulation (1, or the tail's).
    scale: vec4<f32>,
    // Rayleigh, Mie, absorption (no layers: absent).
    profiles: array<DensityProfile, 3>,
    // RayQuadrature::levels_m, 4 per entry.
    levels: array<vec4<f32>, LEVEL_VEC4S>,
    // Gauss–Legendre rule: x = node on [−1, 1], y = weight.
    rule: array<vec4<f32>, MAX_RULE>,
    level_count: u32,
    rule_order: u32,
    max_segment_m: f32,
    // Scattering order being computed (≥ 2 for the density).
    order: u32,
    density_polar: u32,
    density_azimuth: u32,
    irradiance_polar: u32,
    irradiance_azimuth: u32,
    // View nodes of the phase kernels (PhaseKernels::view_count).
    kernel_views: u32,
    // ScatteringGrid::texel_mu_s of every μs index, 4 per entry.
    mu_s_texels: array<vec4<f32>, MU_S_VEC4S>,
}

@group(1) @binding(0) var<uniform> pc: Precompute;
@group(1) @binding(1) var out_2d: texture_storage_2d<rgba32float, write>;
@group(1) @binding(2) var out_3d_a: texture_storage_3d<rgba32float, write>;
@group(1) @binding(3) var out_3d_b: texture_storage_3d<rgba32float, write>;
@group(1) @binding(4) var in_3d_a: texture_3d<f32>;
@group(1) @binding(5) var in_3d_b: texture_3d<f32>;
@group(1) @binding(6) var in_2d: texture_2d<f32>;
// Phase kernels B_km (PhaseKernels::data); for the order-1 irradiance,
// its phase weights (irradiance::order_one_phase_weights).
@group(1) @binding(7) var<storage, read> kernels: array<vec4<f32>>;
// Scattering density F_R, F_M: 6 floats per texel (Table4DInterleaved<6>).
@group(1) @binding(8) var<storage, read_write> density: array<f32>;
@group(1) @binding(9) var in_2d_b: texture_2d<f32>;
// The incoming field's cosine series per (r, μs, polar cell, mode), rgb:
// written by compute_density_field, read by compute_scattering_density.
@group(1) @binding(10) var<storage, read_write> field_modes: array<vec4<f32>>;

const MAX_CUTS: u32 = 80u;
// MAX_POLAR, MAX_MODES (the largest density quadrature on the GPU: polar
// cells × azimuthal modes) and the uniforms' array sizes come from
// precompute::uniforms::array_sizes.

// ---- params: densities and extinction --------------------------------------

// DensityLayer::density
fn layer_density(l: DensityLayer, h: f32) -> f32 {
    return clamp(l.exp_term * exp(l.exp_scale_per_m * h) + l.linear_term_per_m * h + l.constant_term, 0.0, 1.0);
}

// DensityProfile::density (altitudes absolute, as Bruneton 2017).
fn profile_density(i: u32, h: f32) -> f32 {
    let n = pc.profiles[i].layer_count;
    var base = 0.0;
    for (var k = 0u; k < n; k++) {
        let l = pc.profiles[i].layers[k];
        if k + 1u == n || h < base + l.width_m {
            return layer_density(l, h);
        }
        base += l.width_m;
    }
    return 0.0;
}

// AtmosphereParameters::extinction_at, m⁻¹.
fn extinction_at(h: f32) -> vec3<f32> {
    return pc.rayleigh_scattering.xyz * profile_density(0u, h)
        + pc.mie_extinction.xyz * profile_density(1u, h)
        + pc.absorption_extinction.xyz * profile_density(2u, h);
}

// ---- precompute::quadrature and path ---------------------------------------

// A point at distance t along the ray (r, μ): radius, ρ = √(r² − bottom²)
// and altitude, from ρ₀² of the ray's start (exact for table texels) so
// that altitudes near the ground keep their precision in f32, where
// r − bottom would be below the resolution of r.
struct RayPoint {
    r: f32,
    rho: f32,
    h: f32,
}

fn point_at(r: f32, mu: f32, rho2: f32, t: f32) -> RayPoint {
    let rho_t2 = max(t * t + 2.0 * r * mu * t + rho2, 0.0);
    let b = atmosphere.bottom_radius;
    let r_t = sqrt(rho_t2 + b * b);
    return RayPoint(r_t, sqrt(rho_t2), rho_t2 / (r_t + b));
}

struct Cuts {
    t: array<f32, MAX_CUTS>,
    count: u32,
}

// RayQuadrature::segments: the ray (r, μ) over [0, d] cut at the tangent
// point and where it crosses each level, sorted.
fn ray_cuts(r: f32, mu: f32, d: f32) -> Cuts {
    var c: Cuts;
    c.t[0] = 0.0;
    c.t[1] = d;
    c.count = 2u;
    let r_mu = r * mu;
    if -r_mu > 0.0 && -r_mu < d {
        c.t[c.count] = -r_mu;
        c.count++;
    }
    for (var i = 0u; i < pc.level_count; i++) {
        let rl = atmosphere.bottom_radius + pc.levels[i / 4u][i % 4u];
        let disc = r_mu * r_mu - (r - rl) * (r + rl);
        if disc < 0.0 {
            continue;
        }
        let s = sqrt(disc);
        for (var j = 0u; j < 2u; j++) {
            let t = select(-r_mu - s, -r_mu + s, j == 1u);
            if t > 0.0 && t < d && c.count < MAX_CUTS {
                c.t[c.count] = t;
                c.count++;
            }
        }
    }
    // Insertion sort (a few dozen values).
    for (var i = 1u; i < c.count; i++) {
        let v = c.t[i];
        var j = i;
        while j > 0u && c.t[j - 1u] > v {
            c.t[j] = c.t[j - 1u];
            j--;
        }
        c.t[j] = v;
    }
    return c;
}

// Number of pieces [a, b] is split into (RayQuadrature: ≤ max_segment_m).
fn piece_count(a: f32, b: f32) -> u32 {
    return max(u32(ceil((b - a) / pc.max_segment_m)), 1u);
}

// path::ladder_piece_end (its constants come from Rust, in the prelude):
// the end of piece k of [a, b] that starts at t0, entered at optical depth
// `depth` of the interval's deepest channel, `tau` over [a, b].
fn ladder_piece_end(t0: f32, a: f32, b: f32, k: u32, max_len: f32, tau: f32, depth: f32) -> f32 {
    let len = b - a;
    var step = max_len;
    if tau > 0.0 {
        step = min(max(depth, FIRST_PIECE_OPTICAL_DEPTH) / tau * len, max_len);
    }
    if k + 1u >= MAX_OPTICAL_PIECES || t0 + step >= b - 1e-9 * len {
        return b;
    }
    return t0 + step;
}

// path::scattering_segments, walked interval by interval: the optical
// depths so far in ExtinctionEnvelope's largest and smallest coefficients,
// and the interval's own (largest) with its longest piece, m.
struct Ladder {
    deepest: f32,
    shallowest: f32,
    tau: f32,
    max_len: f32,
}

// Enters the interval [a, b] of the ray (r, μ); false where the ray's
// integral stops (NEGLIGIBLE_OPTICAL_DEPTH in the smallest coefficients).
fn ladder_enter(l: ptr<function, Ladder>, r: f32, mu: f32, rho2: f32, a: f32, b: f32) -> bool {
    if (*l).shallowest >= NEGLIGIBLE_OPTICAL_DEPTH {
        return false;
    }
    let integrals = segment_density_integrals(r, mu, rho2, a, b);
    (*l).tau = dot(pc.ladder_largest.xyz, integrals);
    (*l).shallowest += dot(pc.ladder_smallest.xyz, integrals);
    (*l).max_len = (b - a) / f32(piece_count(a, b));
    return true;
}

// The end of piece k of [a, b], which starts at t0; the ladder's depth
// moves past it.
fn ladder_next(l: ptr<function, Ladder>, t0: f32, a: f32, b: f32, k: u32) -> f32 {
    let t1 = ladder_piece_end(t0, a, b, k, (*l).max_len, (*l).tau, (*l).deepest);
    (*l).deepest += (*l).tau * (t1 - t0) / (b - a);
    return t1;
}

// path::segment_density_integrals: ∫ ρ dt over [t0, t1] of the Rayleigh,
// Mie and absorption profiles, m.
fn segment_density_integrals(r: f32, mu: f32, rho2: f32, t0: f32, t1: f32) -> vec3<f32> {
    let half = 0.5 * (t1 - t0);
    let mid = 0.5 * (t1 + t0);
    var sum = vec3<f32>(0.0);
    for (var j = 0u; j < pc.rule_order; j++) {
        let h = point_at(r, mu, rho2, mid + half * pc.rule[j].x).h;
        sum += vec3<f32>(profile_density(0u, h), profile_density(1u, h), profile_density(2u, h)) * (half * pc.rule[j].y);
    }
    return sum;
}

// ∫ β_e dt over [t0, t1] along (r, μ) with the rule; ρ₀² = r² − bottom².
fn segment_optical_depth(r: f32, mu: f32, rho2: f32, t0: f32, t1: f32) -> vec3<f32> {
    let half = 0.5 * (t1 - t0);
    let mid = 0.5 * (t1 + t0);
    var tau = vec3<f32>(0.0);
    for (var j = 0u; j < pc.rule_order; j++) {
        let t = mid + half * pc.rule[j].x;
        tau += extinction_at(point_at(r, mu, rho2, t).h) * (half * pc.rule[j].y);
    }
    return tau;
}

// path::optical_depth over [0, d].
fn optical_depth(r: f32, mu: f32, rho2: f32, d: f32) -> vec3<f32> {
    let cuts = ray_cuts(r, mu, d);
    var tau = vec3<f32>(0.0);
    for (var c = 0u; c + 1u < cuts.count; c++) {
        let a = cuts.t[c];
        let b = cuts.t[c + 1u];
        if b - a <= 1e-7 * d {
            continue;
        }
        let n = piece_count(a, b);
        let step = (b - a) / f32(n);
        for (var k = 0u; k < n; k++) {
            let t1 = select(a + f32(k + 1u) * step, b, k + 1u == n);
            tau += segment_optical_depth(r, mu, rho2, a + f32(k) * step, t1);
        }
    }
    return tau;
}

// ---- table texels (ScatteringGrid::texel_*, r_mu_from_unit) -----------------

fn texel_rho(ir: u32) -> f32 {
    return horizon_length_m() * f32(ir) / f32(atmosphere.scattering_dims.x - 1u);
}

fn texel_r(ir: u32) -> f32 {
    let rho = texel_rho(ir);
    return sqrt(rho * rho + atmosphere.bottom_radius * atmosphere.bottom_radius);
}

struct TexelMu {
    mu: f32,
    ground: bool,
}

fn texel_mu(r: f32, imu: u32) -> TexelMu {
    let b = atmosphere.bottom_radius;
    let h = horizon_length_m();
    let rho = safe_sqrt(rho_squared(r));
    let half = atmosphere.scattering_dims.y / 2u;
    if imu < half {
        let x = f32(half - 1u - imu) / f32(half - 1u);
        let d_min = r - b;
        let d = d_min + (rho - d_min) * x;
        // The nadir exactly (f32 would tilt it, and its sun azimuth with it).
        if d == 0.0 || x == 0.0 {
            return TexelMu(-1.0, true);
        }
        return TexelMu(clamp_cosine(-(rho * rho + d * d) / (2.0 * r * d)), true);
    }
    let x = f32(imu - half) / f32(half - 1u);
    let d_min = atmosphere.top_radius - r;
    let d = d_min + (rho + h - d_min) * sky_distance_from_unit(x);
    // The zenith exactly (f32 would tilt it, and its sun azimuth with it).
    if d == 0.0 || x == 0.0 {
        return TexelMu(1.0, false);
    }
    return TexelMu(clamp_cosine((h * h - rho * rho - d * d) / (2.0 * r * d)), false);
}

fn texel_mu_s(imus: u32) -> f32 {
    // From the CPU (the map's inverse is a bisection, and a GPU's cos may
    // be 5·10⁻⁴ off): exactly the CPU's texels.
    return pc.mu_s_texels[imus / 4u][imus % 4u];
}

// parameterization::clamp_nu
fn clamp_nu(nu: f32, mu: f32, mu_s: f32) -> f32 {
    let s = safe_sqrt((1.0 - mu * mu) * (1.0 - mu_s * mu_s));
    return clamp(nu, mu * mu_s - s, mu * mu_s + s);
}

// parameterization::cos_azimuth_from_unit
fn cos_azimuth_from_unit(u: f32) -> f32 {
    let y = clamp(1.0 - u, 0.0, 1.0);
    return cos(PI * y * y);
}

// ScatteringGrid::texel_nu
fn texel_nu(inu: u32, mu: f32, mu_s: f32) -> f32 {
    let cos_phi = cos_azimuth_from_unit(f32(inu) / f32(atmosphere.scattering_dims.w - 1u));
    let s = safe_sqrt((1.0 - mu * mu) * (1.0 - mu_s * mu_s));
    return clamp_nu(mu * mu_s + s * cos_phi, mu, mu_s);
}

// ScatteringGrid::texel_sun_across
fn texel_sun_across(inu: u32, mu_s: f32) -> f32 {
    let y = 1.0 - f32(inu) / f32(atmosphere.scattering_dims.w - 1u);
    return sin(PI * y * y) * safe_sqrt(1.0 - mu_s * mu_s);
}

// The texel (r, μ, μs, ν) of a 3D-texture coordinate.
struct Texel {
    // ρ² = r² − bottom², exact.
    rho2: f32,
    ir: u32,
    imu: u32,
    imus: u32,
    inu: u32,
    r: f32,
    mu: f32,
    ground: bool,
    mu_s: f32,
    nu: f32,
}

fn texel_of(id: vec3<u32>) -> Texel {
    let n_nu = atmosphere.scattering_dims.w;
    let imus = id.x / n_nu;
    let inu = id.x % n_nu;
    let r = texel_r(id.z);
    let m = texel_mu(r, id.y);
    let mu_s = texel_mu_s(imus);
    let rho = texel_rho(id.z);
    return Texel(rho * rho, id.z, id.y, imus, inu, r, m.mu, m.ground, mu_s, texel_nu(inu, m.mu, mu_s));
}

fn in_scattering_table(id: vec3<u32>) -> bool {
    let d = atmosphere.scattering_dims;
    return id.x < d.z * d.w && id.y < d.y && id.z < d.x;
}

// ---- transmittance ----------------------------------------------------------

// transmittance::compute_optical_depth_table: τ to the top boundary.
@compute @workgroup_size(8, 8, 1)
fn compute_optical_depth_table(@builtin(global_invocation_id) id: vec3<u32>) {
    let dims = atmosphere.table_dims.xy;
    if id.x >= dims.x || id.y >= dims.y {
        return;
    }
    // TransmittanceGrid::r_mu_from_unit
    let h = horizon_length_m();
    let rho = h * f32(id.y) / f32(dims.y - 1u);
    let r = sqrt(rho * rho + atmosphere.bottom_radius * atmosphere.bottom_radius);
    let d_min = atmosphere.top_radius - r;
    let d_max = rho + h;
    let d = d_min + f32(id.x) / f32(dims.x - 1u) * (d_max - d_min);
    var mu = 1.0;
    if d != 0.0 {
        mu = clamp_cosine((h * h - rho * rho - d * d) / (2.0 * r * d));
    }
    let tau = optical_depth(r, mu, rho * rho, distance_to_top_boundary(r, mu));
    textureStore(out_2d, id.xy, vec4<f32>(tau, 1.0));
}

// ---- single scattering ------------------------------------------------------
//
// The ray's pieces are walked inline in each kernel (here and in
// compute_multiple_scattering) rather than collected into an array first:
// a 128-piece private array made the precomputation 2.6× slower on
// lavapipe.

fn distance_to_nearest_boundary(r: f32, mu: f32, ground: bool) -> f32 {
    if ground {
        return distance_to_bottom_boundary(r, mu);
    }
    return distance_to_top_boundary(r, mu);
}

// single_scattering::compute_single_scattering: Rayleigh → out_3d_a,
// Mie → out_3d_b (no phase functions).
@compute @workgroup_size(8, 8, 1)
fn compute_single_scattering(@builtin(global_invocation_id) id: vec3<u32>) {
    if !in_scattering_table(id) {
        return;
    }
    let x = texel_of(id);
    let d = distance_to_nearest_boundary(x.r, x.mu, x.ground);
    let cuts = ray_cuts(x.r, x.mu, d);
    var ray = vec3<f32>(0.0);
    var mie = vec3<f32>(0.0);
    var depth_before = vec3<f32>(0.0);
    var ladder = Ladder(0.0, 0.0, 0.0, 0.0);
    for (var c = 0u; c + 1u < cuts.count; c++) {
        let a = cuts.t[c];
        let b = cuts.t[c + 1u];
        if b - a <= 1e-7 * d {
            continue;
        }
        if !ladder_enter(&ladder, x.r, x.mu, x.rho2, a, b) {
            break;
        }
        var t0 = a;
        for (var k = 0u; k < MAX_OPTICAL_PIECES; k++) {
            let t1 = ladder_next(&ladder, t0, a, b, k);
            let half = 0.5 * (t1 - t0);
            let mid = 0.5 * (t1 + t0);
            for (var j = 0u; j < pc.rule_order; j++) {
                let t = mid + half * pc.rule[j].x;
                let tau = depth_before + segment_optical_depth(x.r, x.mu, x.rho2, t0, t);
                let p = point_at(x.r, x.mu, x.rho2, t);
                let h = p.h;
                let r_c = clamp_radius(p.r);
                let mu_s_t = clamp((x.r * x.mu_s + t * x.nu) / r_c, -1.0, 1.0);
                let t_sun = transmittance_to_sun_rho(r_c, min(p.rho, horizon_length_m()), mu_s_t);
                let w = exp(-tau) * t_sun * (half * pc.rule[j].y);
                ray += w * profile_density(0u, h);
                mie += w * profile_density(1u, h);
            }
            depth_before += segment_optical_depth(x.r, x.mu, x.rho2, t0, t1);
            if t1 >= b {
                break;
            }
            t0 = t1;
        }
    }
    let e = atmosphere.solar_irradiance.xyz;
    textureStore(out_3d_a, id, vec4<f32>(ray * e * pc.rayleigh_scattering.xyz, 1.0));
    textureStore(out_3d_b, id, vec4<f32>(mie * e * pc.mie_scattering.xyz, 1.0));
}

// ---- the previous order and the ground --------------------------------------

// Table4D::sample_in_mu_s_nu with textureLoad only (the chain's textures are
// not filterable, and a shader that names the sampler with them does not
// validate): atmosphere.wgsl's twin without sample_table_4d_fast.
fn sample_loaded_in_mu_s_nu(table: texture_3d<f32>, rm: RMuWeights, sn: MuSNuWeights, geometric: f32) -> vec3<f32> {
    var ln = vec3<f32>(0.0);
    var lin = vec3<f32>(0.0);
    for (var c = 0u; c < 4u; c++) {
        let ds = c / 2u;
        let dn = c % 2u;
        let w = select(1.0 - sn.fmus, sn.fmus, ds == 1u) * select(1.0 - sn.fnu, sn.fnu, dn == 1u);
        if w == 0.0 {
            continue;
        }
        let v = sample_table_4d(table, rm, MuSNuWeights(sn.imus + ds, 0.0, sn.inu + dn, 0.0));
        lin += v * w;
        if geometric > 0.0 {
            ln += log(max(v, vec3<f32>(0.0)) + LOG_FLOOR) * w;
        }
    }
    if geometric == 0.0 {
        return lin;
    }
    return mix(lin, unfloor(exp(ln)), geometric);
}

// PreviousOrder::radiance: order 1 from the single tables (in_3d_a Rayleigh,
// in_3d_b Mie), later orders from in_3d_a.
fn previous_radiance(r: f32, mu: f32, mu_s: f32, nu: f32, ground: bool) -> vec3<f32> {
    let rm = r_mu_weights(r, mu, ground);
    let sn = mu_s_nu_weights(mu, mu_s, nu);
    let g = shadow_weight(mu_s);
    if pc.order == 2u {
        return sample_loaded_in_mu_s_nu(in_3d_a, rm, sn, g) * rayleigh_phase(nu)
            + sample_loaded_in_mu_s_nu(in_3d_b, rm, sn, g) * mie_phase(nu);
    }
    return sample_loaded_in_mu_s_nu(in_3d_a, rm, sn, g);
}

// irradiance::compute_direct_irradiance, W m⁻² nm⁻¹.
fn compute_direct_irradiance(r: f32, mu_s: f32) -> vec3<f32> {
    let alpha = atmosphere.sun_angular_radius;
    var average_cosine = mu_s;
    if mu_s < -alpha {
        average_cosine = 0.0;
    } else if mu_s <= alpha {
        average_cosine = (mu_s + alpha) * (mu_s + alpha) / (4.0 * alpha);
    }
    return atmosphere.solar_irradiance.xyz * transmittance_to_top_atmosphere_boundary(r, mu_s) * average_cosine;
}

// ---- scattering density -----------------------------------------------------

// scattering_density::view_weights: the kernels' view node below μ_v
// (nodes uniform in θ_v) and the weight of the next.
fn kernel_view_weights(views: u32, mu_v: f32) -> vec2<f32> {
    let x = acos(clamp(mu_v, -1.0, 1.0)) / PI * f32(views - 1u);
    let i = min(floor(x), f32(views - 2u));
    return vec2<f32>(i, x - i);
}

// The first part of scattering_density::compute_scattering_density: the
// incoming field of the table point (r, μs) = (id.z, id.y) in polar cell
// k = id.x, as a cosine series in azimuth.
@compute @workgroup_size(64, 1, 1)
fn compute_density_field(@builtin(global_invocation_id) id: vec3<u32>) {
    let polar = pc.density_polar;
    let k = id.x;
    let imus = id.y;
    let ir = id.z;
    if k >= polar {
        return;
    }
    let modes = pc.density_azimuth / 2u;
    let half_az = pc.density_azimuth / 2u;
    let dphi = 2.0 * PI / f32(pc.density_azimuth);
    let r = texel_r(ir);
    let mu_s = texel_mu_s(imus);
    let sin_s = safe_sqrt(1.0 - mu_s * mu_s);
    let bottom = atmosphere.bottom_radius;
    let th = PI * (f32(k) + 0.5) / f32(polar);
    let mu_i = cos(th);
    let sin_i = sin(th);
    let hits_ground = ray_intersects_ground(r, mu_i);
    var a: array<vec3<f32>, MAX_MODES>;
    let base = 2.0 / f32(pc.density_azimuth);
    for (var l = 0u; l < half_az; l++) {
        let phi = (f32(l) + 0.5) * dphi;
        let nu_i = sin_i * cos(phi) * sin_s + mu_i * mu_s;
        var li = previous_radiance(r, mu_i, mu_s, nu_i, hits_ground);
        if hits_ground {
            let d = distance_to_bottom_boundary(r, mu_i);
            let t = transmittance_along_ray(r, mu_i, d, true);
            let mu_s_g = clamp((r * mu_s + d * nu_i) / bottom, -1.0, 1.0);
            var e: vec3<f32>;
            if pc.order == 2u {
                e = compute_direct_irradiance(bottom, mu_s_g);
            } else {
                let uv = irradiance_unit_from_r_mu_s(bottom, mu_s_g);
                e = sample_table_2d(in_2d, uv.x, uv.y, atmosphere.table_dims.zw);
            }
            li += t * atmosphere.ground_albedo.xyz / PI * e;
        }
        a[0] += li * base;
        for (var m = 1u; m < modes; m++) {
            a[m] += li * (2.0 * base * cos(f32(m) * phi));
        }
    }
    let o = ((ir * atmosphere.scattering_dims.z + imus) * polar + k) * modes;
    for (var m = 0u; m < modes; m++) {
        field_modes[o + m] = vec4<f32>(a[m], 0.0);
    }
}

// The second part of scattering_density::compute_scattering_density for
// one (r, μs): the field convolved with the phase kernels for every (μ, ν).
@compute @workgroup_size(64, 1, 1)
fn compute_scattering_density(
    @builtin(workgroup_id) wg: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
) {
    let imus = wg.x;
    let ir = wg.y;
    let dims = atmosphere.scattering_dims;
    let polar = pc.density_polar;
    let modes = pc.density_azimuth / 2u;
    let r = texel_r(ir);
    let mu_s = texel_mu_s(imus);
    let field = (ir * dims.z + imus) * polar * modes;
    let n_mu = dims.y;
    let n_nu = dims.w;
    for (var imu = lid; imu < n_mu; imu += 64u) {
        let mu_v = texel_mu(r, imu).mu;
        // The kernels of the two view nodes about μ_v.
        let vw = kernel_view_weights(pc.kernel_views, mu_v);
        let k0 = u32(vw.x) * polar * modes;
        let k1 = k0 + polar * modes;
        var g_r: array<vec3<f32>, MAX_MODES>;
        var g_m: array<vec3<f32>, MAX_MODES>;
        for (var k = 0u; k < polar; k++) {
            for (var m = 0u; m < modes; m++) {
                let b0 = kernels[k0 + k * modes + m];
                let b = b0 + (kernels[k1 + k * modes + m] - b0) * vw.y;
                let ak = field_modes[field + k * modes + m].xyz;
                g_r[m] += ak * b.x;
                g_m[m] += ak * b.yzw;
            }
        }
        for (var inu = 0u; inu < n_nu; inu++) {
            // The texel's own azimuth (not recovered from its ν, which
            // loses it near 0 and π in f32).
            let cos_phi = cos_azimuth_from_unit(f32(inu) / f32(n_nu - 1u));
            // cos(mφ) by the Chebyshev recurrence.
            var c_prev = 1.0;
            var c = cos_phi;
            var fr = g_r[0];
            var fm = g_m[0];
            for (var m = 1u; m < modes; m++) {
                fr += g_r[m] * c;
                fm += g_m[m] * c;
                let c_next = 2.0 * cos_phi * c - c_prev;
                c_prev = c;
                c = c_next;
            }
            let o = 6u * (((ir * n_mu + imu) * dims.z + imus) * n_nu + inu);
            let pr = max(fr, vec3<f32>(0.0));
            let pm = max(fm, vec3<f32>(0.0));
            density[o] = pr.x;
            density[o + 1u] = pr.y;
            density[o + 2u] = pr.z;
            density[o + 3u] = pm.x;
            density[o + 4u] = pm.y;
            density[o + 5u] = pm.z;
        }
    }
}

// ---- indirect irradiance ----------------------------------------------------

// irradiance::compute_indirect_irradiance → out_2d.
@compute @workgroup_size(8, 8, 1)
fn compute_indirect_irradiance(@builtin(global_invocation_id) id: vec3<u32>) {
    let dims = atmosphere.table_dims.zw;
    if id.x >= dims.x || id.y >= dims.y {
        return;
    }
    // IrradianceGrid::r_mu_s_from_unit
    let b = atmosphere.bottom_radius;
    let r = b + f32(id.y) / f32(dims.y - 1u) * (atmosphere.top_radius - b);
    let mu_s = clamp_cosine(IRRADIANCE_MU_S_MIN + f32(id.x) / f32(dims.x - 1u) * (1.0 - IRRADIANCE_MU_S_MIN));
    let sin_s = safe_sqrt(1.0 - mu_s * mu_s);
    let polar = pc.irradiance_polar;
    let half_az = pc.irradiance_azimuth / 2u;
    let dphi = 2.0 * PI / f32(pc.irradiance_azimuth);
    var e = vec3<f32>(0.0);
    for (var k = 0u; k < polar; k++) {
        let th0 = 0.5 * PI * f32(k) / f32(polar);
        let th1 = 0.5 * PI * f32(k + 1u) / f32(polar);
        let th = 0.5 * (th0 + th1);
        let mu = cos(th);
        let sin_t = sin(th);
        let w = 0.5 * (cos(th0) * cos(th0) - cos(th1) * cos(th1)) * dphi * 2.0;
        for (var l = 0u; l < half_az; l++) {
            let phi = (f32(l) + 0.5) * dphi;
            let nu = sin_t * cos(phi) * sin_s + mu * mu_s;
            if pc.order == 2u {
                // Order 1: S at the cell centre times the phase integrated
                // over the cell (irradiance::order_one_phase_weights, bound
                // where the density step binds its kernels).
                let rm = r_mu_weights(r, mu, false);
                let sn = mu_s_nu_weights(mu, mu_s, nu);
                let pw = kernels[(id.x * polar + k) * half_az + l];
                e += sample_table_4d(in_3d_a, rm, sn) * pw.x + sample_table_4d(in_3d_b, rm, sn) * pw.yzw;
            } else {
                e += previous_radiance(r, mu, mu_s, nu, false) * w;
            }
        }
    }
    textureStore(out_2d, id.xy, vec4<f32>(e, 1.0));
}

// ---- multiple scattering ----------------------------------------------------

fn load_density(ir: u32, imu: u32, imus: u32, inu: u32) -> array<f32, 6> {
    let d = atmosphere.scattering_dims;
    let o = 6u * (((ir * d.y + imu) * d.z + imus) * d.w + inu);
    return array<f32, 6>(density[o], density[o + 1u], density[o + 2u], density[o + 3u], density[o + 4u], density[o + 5u]);
}

// multiple_scattering's weighted_slice_into, add_bilinear, to_log and
// add_geometric at one lookup: the density weighted by the node's factors,
// c_r ⊙ F_R + c_m ⊙ F_M, linear in (r, μ) and in (μs, ν) linear blended with
// geometric by `geometric`.
fn weighted_density_in_mu_s_nu(rm: RMuWeights, sn: MuSNuWeights, c_r: vec3<f32>, c_m: vec3<f32>, geometric: f32) -> vec3<f32> {
    var ln = vec3<f32>(0.0);
    var lin = vec3<f32>(0.0);
    for (var ds = 0u; ds < 2u; ds++) {
        let ws = select(1.0 - sn.fmus, sn.fmus, ds == 1u);
        if ws == 0.0 {
            continue;
        }
        for (var dn = 0u; dn < 2u; dn++) {
            if dn == 1u && sn.fnu == 0.0 {
                break;
            }
            let wn = ws * select(1.0 - sn.fnu, sn.fnu, dn == 1u);
            var j = vec3<f32>(0.0);
            for (var dr = 0u; dr < 2u; dr++) {
                let wr = select(1.0 - rm.fr, rm.fr, dr == 1u);
                for (var dm = 0u; dm < 2u; dm++) {
                    let w = wr * select(1.0 - rm.fmu, rm.fmu, dm == 1u);
                    if w == 0.0 {
                        continue;
                    }
                    let v = load_density(rm.ir + dr, rm.imu + dm, sn.imus + ds, sn.inu + dn);
                    j += (c_r * vec3<f32>(v[0], v[1], v[2]) + c_m * vec3<f32>(v[3], v[4], v[5])) * w;
                }
            }
            lin += j * wn;
            if geometric > 0.0 {
                ln += log(max(j, vec3<f32>(0.0)) + LOG_FLOOR) * wn;
            }
        }
    }
    if geometric == 0.0 {
        return lin;
    }
    return mix(lin, unfloor(exp(ln)), geometric);
}

// multiple_scattering::compute_multiple_scattering → out_3d_a.
@compute @workgroup_size(8, 8, 1)
fn compute_multiple_scattering(@builtin(global_invocation_id) id: vec3<u32>) {
    if !in_scattering_table(id) {
        return;
    }
    let x = texel_of(id);
    let d = distance_to_nearest_boundary(x.r, x.mu, x.ground);
    let cuts = ray_cuts(x.r, x.mu, d);
    // The sun's component across the ray's vertical plane: the same at
    // every node (parameterization::sun_azimuth).
    let across = texel_sun_across(x.inu, x.mu_s);
    var l = vec3<f32>(0.0);
    var depth_before = vec3<f32>(0.0);
    var ladder = Ladder(0.0, 0.0, 0.0, 0.0);
    for (var c = 0u; c + 1u < cuts.count; c++) {
        let a = cuts.t[c];
        let b = cuts.t[c + 1u];
        if b - a <= 1e-7 * d {
            continue;
        }
        if !ladder_enter(&ladder, x.r, x.mu, x.rho2, a, b) {
            break;
        }
        var t0 = a;
        for (var k = 0u; k < MAX_OPTICAL_PIECES; k++) {
            let t1 = ladder_next(&ladder, t0, a, b, k);
            let half = 0.5 * (t1 - t0);
            let mid = 0.5 * (t1 + t0);
            for (var j = 0u; j < pc.rule_order; j++) {
                let t = mid + half * pc.rule[j].x;
                let tau = depth_before + segment_optical_depth(x.r, x.mu, x.rho2, t0, t);
                let p = point_at(x.r, x.mu, x.rho2, t);
                let r_t = p.r;
                let h = p.h;
                let r_c = clamp_radius(r_t);
                var mu_t = 1.0;
                if r_t > 0.0 {
                    mu_t = clamp((x.r * x.mu + t) / r_t, -1.0, 1.0);
                }
                let w = exp(-tau) * (half * pc.rule[j].y);
                let mu_s_t = clamp((x.r * x.mu_s + t * x.nu) / r_c, -1.0, 1.0);
                l += weighted_density_in_mu_s_nu(
                    r_mu_weights(r_c, mu_t, x.ground),
                    mu_s_nu_weights_from_units(
                        unit_from_mu_s(mu_s_t),
                        unit_from_azimuth_angle(sun_azimuth(mu_t, mu_s_t, x.nu, across)),
                    ),
                    w * pc.rayleigh_scattering.xyz * profile_density(0u, h),
                    w * pc.mie_scattering.xyz * profile_density(1u, h),
                    shadow_weight(mu_s_t),
                );
            }
            depth_before += segment_optical_depth(x.r, x.mu, x.rho2, t0, t1);
            if t1 >= b {
                break;
            }
            t0 = t1;
        }
    }
    textureStore(out_3d_a, id, vec4<f32>(l, 1.0));
}

// ---- accumulation -----------------------------------------------------------

// precompute::delta_m_single, bound to the exact atmosphere's group (its
// single Mie table S_M and its phase p): out_3d_a = S_M + (S*_M − (1 − f)
// S_M) min(p, c) / ((1 − f) p), with the δ-M chain's S*_M in in_3d_b,
// 1 − f in kernels[0] and the truncation's cap c in kernels[1].
@compute @workgroup_size(8, 8, 1)
fn delta_m_single(@builtin(global_invocation_id) id: vec3<u32>) {
    if !in_scattering_table(id) {
        return;
    }
    let x = texel_of(id);
    let kept = kernels[0].xyz;
    let s = textureLoad(single_mie_scattering_texture, id, 0).rgb;
    let p = mie_phase(x.nu);
    let share = select(vec3<f32>(0.0), min(p, kernels[1].xyz) / (kept * p), p > vec3<f32>(0.0));
    let d = textureLoad(in_3d_b, id, 0).rgb - kept * s;
    textureStore(out_3d_a, id, vec4<f32>(s + d * share, 1.0));
}

// OrderBackend::accumulate_scattering: out_3d_a = in_3d_a + scale in_3d_b / p_R(ν).
@compute @workgroup_size(8, 8, 1)
fn accumulate_scattering(@builtin(global_invocation_id) id: vec3<u32>) {
    if !in_scattering_table(id) {
        return;
    }
    let x = texel_of(id);
    let sum = textureLoad(in_3d_a, id, 0).rgb + textureLoad(in_3d_b, id, 0).rgb * (pc.scale.rgb / rayleigh_phase(x.nu));
    textureStore(out_3d_a, id, vec4<f32>(sum, 1.0));
}

// OrderBackend::accumulate_irradiance: out_2d = in_2d + scale in_2d_b.
@compute @workgroup_size(8, 8, 1)
fn accumulate_irradiance(@builtin(global_invocation_id) id: vec3<u32>) {
    let dims = atmosphere.table_dims.zw;
    if id.x >= dims.x || id.y >= dims.y {
        return;
    }
    let sum = textureLoad(in_2d, id.xy, 0).rgb + textureLoad(in_2d_b, id.xy, 0).rgb * pc.scale.rgb;
    textureStore(out_2d, id.xy, vec4<f32>(sum, 1.0));
}

// OrderBackend::total, per (μ, r) row of the scattering table: the sum of
// in_3d_a's texels per channel (plus in_3d_b's, order 2: the single
// tables) into density[3 (ir · n_μ + iμ) + channel]; the CPU adds the
// rows up.
@compute @workgroup_size(8, 8, 1)
fn table_total(@builtin(global_invocation_id) id: vec3<u32>) {
    let d = atmosphere.scattering_dims;
    if id.x >= d.y || id.y >= d.x {
        return;
    }
    var s = vec3<f32>(0.0);
    for (var x = 0u; x < d.z * d.w; x++) {
        let p = vec3<u32>(x, id.x, id.y);
        s += textureLoad(in_3d_a, p, 0).rgb;
        if pc.order == 2u {
            s += textureLoad(in_3d_b, p, 0).rgb;
        }
    }
    let row = 3u * (id.y * d.y + id.x);
    density[row] = s.x;
    density[row + 1u] = s.y;
    density[row + 2u] = s.z;
}
