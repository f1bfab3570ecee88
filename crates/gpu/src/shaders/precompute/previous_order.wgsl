// The previous order's radiance and the ground's direct irradiance, which
// the density and the indirect irradiance read
// (aresky_atmosphere::precompute::radiance, irradiance).

// Table4D::sample_in_mu_s_nu with textureLoad only (the chain's textures are
// not filterable, and a shader that names the sampler with them does not
// validate): atmosphere/grid.wgsl's twin without sample_table_4d_fast.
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
