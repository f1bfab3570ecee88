// Step 5 of each order: the multiple scattering
// (aresky_atmosphere::precompute::multiple_scattering).

// One texel of ScatteringDensity::table (a Table4DChannels, 6 per texel):
// F_R, F_M.
fn load_density(ir: u32, imu: u32, imus: u32, inu: u32) -> array<f32, 6> {
    let d = atmosphere.scattering_dims;
    let o = 6u * (((ir * d.y + imu) * d.z + imus) * d.w + inu);
    return array<f32, 6>(density[o], density[o + 1u], density[o + 2u], density[o + 3u], density[o + 4u], density[o + 5u]);
}

// The density's two parts at one lookup: c_r ⊙ F_R and c_m ⊙ F_M.
struct DensityParts {
    rayleigh: vec3<f32>,
    mie: vec3<f32>,
}

// multiple_scattering::weighted_slice_into, add_bilinear, to_log and
// add_geometric at one lookup: the density weighted by the node's factors,
// c_r ⊙ F_R and c_m ⊙ F_M apart (the Mie part is kept ÷ its shape,
// tables::MieQuotient), each linear in (r, μ) and in (μs, ν) linear
// blended with geometric by `geometric`.
fn weighted_density_in_mu_s_nu(rm: RMuWeights, sn: MuSNuWeights, c_r: vec3<f32>, c_m: vec3<f32>, geometric: f32) -> DensityParts {
    var ln_r = vec3<f32>(0.0);
    var ln_m = vec3<f32>(0.0);
    var lin_r = vec3<f32>(0.0);
    var lin_m = vec3<f32>(0.0);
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
            var j_r = vec3<f32>(0.0);
            var j_m = vec3<f32>(0.0);
            for (var dr = 0u; dr < 2u; dr++) {
                let wr = select(1.0 - rm.fr, rm.fr, dr == 1u);
                for (var dm = 0u; dm < 2u; dm++) {
                    let w = wr * select(1.0 - rm.fmu, rm.fmu, dm == 1u);
                    if w == 0.0 {
                        continue;
                    }
                    let v = load_density(rm.ir + dr, rm.imu + dm, sn.imus + ds, sn.inu + dn);
                    j_r += c_r * vec3<f32>(v[0], v[1], v[2]) * w;
                    j_m += c_m * vec3<f32>(v[3], v[4], v[5]) * w;
                }
            }
            lin_r += j_r * wn;
            lin_m += j_m * wn;
            if geometric > 0.0 {
                ln_r += log(max(j_r, vec3<f32>(0.0)) + LOG_FLOOR) * wn;
                ln_m += log(max(j_m, vec3<f32>(0.0)) + LOG_FLOOR) * wn;
            }
        }
    }
    if geometric == 0.0 {
        return DensityParts(lin_r, lin_m);
    }
    return DensityParts(
        mix(lin_r, unfloor(exp(ln_r)), geometric),
        mix(lin_m, unfloor(exp(ln_m)), geometric)
    );
}

// multiple_scattering::compute_multiple_scattering → out_3d_a, and its
// Mie part ÷ p ⊛ p at the texel's ν (the quotient table) → out_3d_b.
@compute @workgroup_size(8, 8, 1)
fn compute_multiple_scattering(@builtin(global_invocation_id) id: vec3<u32>) {
    if !in_scattering_table(id) {
        return;
    }
    let x = texel_of(id);
    // The sun's component across the ray's vertical plane: the same at
    // every node (parameterization::sun_azimuth).
    let across = texel_sun_across(x.inu, x.mu_s);
    var l = vec3<f32>(0.0);
    // The Mie part is looked up alone; order 2's density holds it ÷ p ⊛ p.
    let divided = pc.order == 2u;
    var l_m = vec3<f32>(0.0);
    var w = path_walk(x.r, x.mu, x.rho2, distance_to_nearest_boundary(x.r, x.mu, x.ground));
    while path_next(&w) {
        let r_t = w.at.r;
        let r_c = clamp_radius(r_t);
        var mu_t = 1.0;
        if r_t > 0.0 {
            mu_t = clamp((x.r * x.mu + w.t) / r_t, -1.0, 1.0);
        }
        let s = exp(-w.optical_depth) * w.weight;
        let mu_s_t = clamp((x.r * x.mu_s + w.t * x.nu) / r_c, -1.0, 1.0);
        let rm = density_r_mu_weights(r_c, mu_t);
        let sn = mu_s_nu_weights_from_units(
            unit_from_mu_s(mu_s_t),
            unit_from_azimuth_angle(sun_azimuth(mu_t, mu_s_t, x.nu, across)),
        );
        let c_r = s * medium.rayleigh_scattering.xyz * profile_density(0u, w.at.h);
        let c_m = s * medium.mie_scattering.xyz * profile_density(1u, w.at.h);
        let g = shadow_weight(mu_s_t);
        let j = weighted_density_in_mu_s_nu(rm, sn, c_r, c_m, g);
        l += j.rayleigh;
        l_m += j.mie;
    }
    let k = mie_shape_at(x.nu);
    var quotient = l_m;
    if divided {
        l += l_m * k;
    } else {
        l += l_m;
        quotient = l_m / k;
    }
    textureStore(out_3d_b, id, vec4<f32>(quotient, 1.0));
    textureStore(out_3d_a, id, vec4<f32>(l, 1.0));
}
