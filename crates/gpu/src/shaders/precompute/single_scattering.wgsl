// Step 2: single scattering
// (aresky_atmosphere::precompute::single_scattering).

// single_scattering::compute_single_scattering: Rayleigh → out_3d_a,
// Mie → out_3d_b (no phase functions).
@compute @workgroup_size(8, 8, 1)
fn compute_single_scattering(@builtin(global_invocation_id) id: vec3<u32>) {
    if !in_scattering_table(id) {
        return;
    }
    let x = texel_of(id);
    var ray = vec3<f32>(0.0);
    var mie = vec3<f32>(0.0);
    var w = path_walk(x.r, x.mu, x.rho2, distance_to_nearest_boundary(x.r, x.mu, x.ground));
    while path_next(&w) {
        let r_c = clamp_radius(w.at.r);
        let mu_s_t = clamp((x.r * x.mu_s + w.t * x.nu) / r_c, -1.0, 1.0);
        let t_sun = transmittance_to_sun_rho(r_c, min(w.at.rho, horizon_length_m()), mu_s_t);
        let s = exp(-w.optical_depth) * t_sun * w.weight;
        ray += s * profile_density(0u, w.at.h);
        mie += s * profile_density(1u, w.at.h);
    }
    let e = atmosphere.solar_irradiance.xyz;
    textureStore(out_3d_a, id, vec4<f32>(ray * e * medium.rayleigh_scattering.xyz, 1.0));
    textureStore(out_3d_b, id, vec4<f32>(mie * e * medium.mie_scattering.xyz, 1.0));
}
