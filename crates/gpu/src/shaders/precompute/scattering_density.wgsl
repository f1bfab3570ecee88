// Step 3 of each order: the scattering density
// (aresky_atmosphere::precompute::scattering_density).

// PhaseConvolution::at of the kernels' Mie shape (PhaseKernels::mie_shape,
// uploaded after the kernels, one view per μ texel): p ⊛ p at ν, linear in
// the angle.
fn mie_shape_at(nu: f32) -> vec3<f32> {
    let first = atmosphere.scattering_dims.y * pc.density_polar * (pc.density_azimuth / 2u);
    let n = arrayLength(&kernels) - first;
    let x = acos_poly(clamp(nu, -1.0, 1.0)) / PI * f32(n - 1u);
    let i = min(u32(floor(x)), n - 2u);
    let f = x - f32(i);
    return mix(kernels[first + i].xyz, kernels[first + i + 1u].xyz, f);
}

// ScatteringDensity::texel_nu: ν of the view (μ_v) and the sun (μs) at the
// azimuth cosine cos φ.
fn density_texel_nu(mu_v: f32, mu_s: f32, cos_phi: f32) -> f32 {
    let s = safe_sqrt((1.0 - mu_v * mu_v) * (1.0 - mu_s * mu_s));
    return clamp(mu_v * mu_s + s * cos_phi, -1.0, 1.0);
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
    let mu_s = texel_mu_s(imus);
    let field = (ir * dims.z + imus) * polar * modes;
    let n_mu = dims.y;
    let n_nu = dims.w;
    for (var imu = lid; imu < n_mu; imu += 64u) {
        let mu_v = density_texel_mu(imu);
        // The kernels of the texel's view (PhaseKernels: one per μ texel).
        let k0 = imu * polar * modes;
        var g_r: array<vec3<f32>, MAX_MODES>;
        var g_m: array<vec3<f32>, MAX_MODES>;
        for (var k = 0u; k < polar; k++) {
            for (var m = 0u; m < modes; m++) {
                let b = kernels[k0 + k * modes + m];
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
            var pm = max(fm, vec3<f32>(0.0));
            // Order 2's Mie part ÷ p ⊛ p (ScatteringDensity::mie_shape).
            if pc.order == 2u {
                pm /= mie_shape_at(density_texel_nu(mu_v, mu_s, cos_phi));
            }
            density[o] = pr.x;
            density[o + 1u] = pr.y;
            density[o + 2u] = pr.z;
            density[o + 3u] = pm.x;
            density[o + 4u] = pm.y;
            density[o + 5u] = pm.z;
        }
    }
}
