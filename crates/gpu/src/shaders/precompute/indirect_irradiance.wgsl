// Step 4 of each order: the indirect irradiance
// (aresky_atmosphere::precompute::irradiance).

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
