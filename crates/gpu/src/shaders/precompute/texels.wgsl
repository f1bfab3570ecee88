// The (r, μ, μs, ν) of a table texel: the twins of ScatteringGrid::texel_*
// and parameterization::clamp_nu, cos_azimuth_from_unit.

// ScatteringGrid::texel_r's ρ (exact, for ρ₀² = r² − bottom²).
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

// ScatteringGrid::density_texel_mu: uniform in the view zenith angle,
// zenith first, the poles exact.
fn density_texel_mu(imu: u32) -> f32 {
    let n = atmosphere.scattering_dims.y;
    if imu == 0u {
        return 1.0;
    }
    if imu == n - 1u {
        return -1.0;
    }
    return cos(PI * f32(imu) / f32(n - 1u));
}

// ScatteringGrid::density_r_mu_weights (acos_poly: see unit_from_azimuth).
fn density_r_mu_weights(r: f32, mu: f32) -> RMuWeights {
    let lr = lerp_index(unit_from_r(r), atmosphere.scattering_dims.x);
    let lm = lerp_index(acos_poly(clamp_cosine(mu)) / PI, atmosphere.scattering_dims.y);
    return RMuWeights(lr.i, lr.f, lm.i, lm.f);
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

// No Rust twin: the CPU walks its texels by index (ScatteringGrid::texel_r,
// texel_mu, texel_mu_s, texel_nu), which this gathers for one invocation.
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

// No Rust twin: whether an invocation lies in the table (a dispatch rounds up
// to whole workgroups).
fn in_scattering_table(id: vec3<u32>) -> bool {
    let d = atmosphere.scattering_dims;
    return id.x < d.z * d.w && id.y < d.y && id.z < d.x;
}
