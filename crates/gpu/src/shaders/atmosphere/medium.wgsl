// The medium's density profiles and extinction: the twins of
// aresky_atmosphere::params (DensityLayer, DensityProfile, extinction_at).

// DensityLayer::density
fn layer_density(l: DensityLayer, h: f32) -> f32 {
    return clamp(l.exp_term * exp(l.exp_scale_per_m * h) + l.linear_term_per_m * h + l.constant_term, 0.0, 1.0);
}

// DensityProfile::density (altitudes absolute, as Bruneton 2017).
fn profile_density(i: u32, h: f32) -> f32 {
    let n = medium.profiles[i].layer_count;
    var base = 0.0;
    for (var k = 0u; k < n; k++) {
        let l = medium.profiles[i].layers[k];
        if k + 1u == n || h < base + l.width_m {
            return layer_density(l, h);
        }
        base += l.width_m;
    }
    return 0.0;
}

// AtmosphereParameters::extinction_at, m⁻¹.
fn extinction_at(h: f32) -> vec3<f32> {
    return medium.rayleigh_scattering.xyz * profile_density(0u, h)
        + medium.mie_extinction.xyz * profile_density(1u, h)
        + medium.absorption_extinction.xyz * profile_density(2u, h);
}
