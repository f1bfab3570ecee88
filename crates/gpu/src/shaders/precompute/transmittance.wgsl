// Step 1: the optical depth table
// (aresky_atmosphere::precompute::transmittance).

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
