// The sums of the chain of orders (OrderBackend's accumulate_* and total)
// and the δ-M single-scattering correction.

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

// OrderBackend::accumulate_mie_quotient: out_3d_a = in_3d_a + scale in_3d_b.
@compute @workgroup_size(8, 8, 1)
fn accumulate_mie_quotient(@builtin(global_invocation_id) id: vec3<u32>) {
    if !in_scattering_table(id) {
        return;
    }
    let sum = textureLoad(in_3d_a, id, 0).rgb + textureLoad(in_3d_b, id, 0).rgb * pc.scale.rgb;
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
