// Single scattering integrated along each view ray at evaluation: the twins
// of aresky_atmosphere::evaluate::single (the paper's eq. 8 with J
// restricted to direct sunlight, the real phase functions, the exact edge
// of the planet's shadow). Where the atmosphere's tables hold the light
// scattered more than once on its own (Atmosphere::single_integrated), the
// sky functions add it.

// single::shadow_crossings: distances t ∈ (0, d) where the ray (r, μ)
// crosses the edge of the planet's shadow (the cylinder of the bottom
// radius behind the planet along −sun), ascending; −1 where there is none.
fn shadow_crossings(r: f32, mu: f32, mu_s: f32, nu: f32, d: f32) -> vec2<f32> {
    var out = vec2<f32>(-1.0);
    let a = 1.0 - nu * nu;
    // (The CPU's 1e-12 is below f32's resolution of 1 − ν².)
    if a <= 1e-6 {
        return out;
    }
    let b = r * mu - r * mu_s * nu;
    // r²(1 − μs²) − R² as a product: no cancellation of two squares of
    // planetary radii in f32.
    let off_axis = r * safe_sqrt(1.0 - mu_s * mu_s);
    let bottom = atmosphere.bottom_radius;
    let c = (off_axis - bottom) * (off_axis + bottom);
    let disc = b * b - a * c;
    if disc <= 0.0 {
        return out;
    }
    let s = sqrt(disc);
    // Stable roots of a t² + 2 b t + c.
    let q = -(b + select(-s, s, b >= 0.0));
    var t0 = -s / a;
    var t1 = s / a;
    if q != 0.0 {
        t0 = min(q / a, c / q);
        t1 = max(q / a, c / q);
    }
    if t0 > 0.0 && t0 < d && r * mu_s + t0 * nu < 0.0 {
        out.x = t0;
    }
    if t1 > 0.0 && t1 < d && r * mu_s + t1 * nu < 0.0 {
        out.y = t1;
    }
    return out;
}

// AtmosphereModel::single_scattering: single-scattered sunlight,
// W m⁻² sr⁻¹ nm⁻¹, along (r, μ) over [0, d] m with the sun at zenith
// cosine μs and view–sun cosine ν, on the tables' own nodes (the ladder of
// path.wgsl), its pieces cut where the ray enters or leaves the planet's
// shadow.
fn single_scattering(r: f32, mu: f32, mu_s: f32, nu: f32, d: f32) -> vec3<f32> {
    if d <= 0.0 {
        return vec3<f32>(0.0);
    }
    let splits = shadow_crossings(r, mu, mu_s, nu, d);
    var rayleigh = vec3<f32>(0.0);
    var mie = vec3<f32>(0.0);
    var w = path_walk_split(r, mu, rho_squared(r), d, splits);
    while path_next(&w) {
        let r_c = clamp_radius(w.at.r);
        let mu_s_t = clamp((r * mu_s + w.t * nu) / r_c, -1.0, 1.0);
        let t_sun = transmittance_to_sun_rho(r_c, min(w.at.rho, horizon_length_m()), mu_s_t);
        let s = exp(-w.optical_depth) * t_sun * w.weight;
        rayleigh += s * profile_density(0u, w.at.h);
        mie += s * profile_density(1u, w.at.h);
    }
    return atmosphere.solar_irradiance.xyz
        * (rayleigh * medium.rayleigh_scattering.xyz * rayleigh_phase(nu)
            + mie * medium.mie_scattering.xyz * mie_phase(nu));
}

// AtmosphereModel::integrates_single_scattering
fn integrates_single_scattering() -> bool {
    return atmosphere.single_integrated != 0u;
}

// AtmosphereModel::integrated_single: single scattering along (r, μ) over
// [0, d] where it is integrated per ray, else 0 (the tables hold it).
fn integrated_single(r: f32, mu: f32, mu_s: f32, nu: f32, d: f32) -> vec3<f32> {
    if integrates_single_scattering() {
        return single_scattering(r, mu, mu_s, nu, d);
    }
    return vec3<f32>(0.0);
}
