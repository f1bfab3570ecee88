// The tables' coordinates from (r, μ, μs, ν) and back: the twins of
// aresky_atmosphere::tables::parameterization.

// TransmittanceGrid::unit_from_r_mu: (x_μ, x_r).
fn transmittance_unit_from_r_mu(r: f32, mu: f32) -> vec2<f32> {
    return transmittance_unit_from_r_rho_mu(r, safe_sqrt(rho_squared(r)), mu);
}

// The same with ρ = √(r² − bottom²) given (precise near the ground, where
// r − bottom is below f32 resolution).
// TransmittanceGrid::unit_from_r_mu with ρ given.
fn transmittance_unit_from_r_rho_mu(r: f32, rho: f32, mu: f32) -> vec2<f32> {
    let h = horizon_length_m();
    let d = distance_to_top_boundary(r, mu);
    let d_min = atmosphere.top_radius - r;
    let d_max = rho + h;
    var x_mu = 0.0;
    if d_max > d_min {
        x_mu = (d - d_min) / (d_max - d_min);
    }
    return vec2<f32>(x_mu, rho / h);
}

// ScatteringGrid::unit_from_r
fn unit_from_r(r: f32) -> f32 {
    return safe_sqrt(rho_squared(r)) / horizon_length_m();
}

// parameterization::unit_from_sky_distance: x of y = 3x² / (1 + 2x).
fn unit_from_sky_distance(y: f32) -> f32 {
    return (y + sqrt(y * y + 3.0 * y)) / 3.0;
}

// parameterization::sky_distance_from_unit
fn sky_distance_from_unit(x: f32) -> f32 {
    return 3.0 * x * x / (1.0 + 2.0 * x);
}

// ScatteringGrid::unit_from_mu
fn unit_from_mu(r: f32, mu: f32, intersects_ground: bool) -> f32 {
    let h = horizon_length_m();
    let rho2 = rho_squared(r);
    let rho = safe_sqrt(rho2);
    let r_mu = r * mu;
    let disc = r_mu * r_mu - rho2;
    if intersects_ground {
        let d = -r_mu - safe_sqrt(disc);
        let d_min = r - atmosphere.bottom_radius;
        let d_max = rho;
        if d_max == d_min {
            return 0.0;
        }
        return clamp((d - d_min) / (d_max - d_min), 0.0, 1.0);
    }
    let d = -r_mu + safe_sqrt(disc + h * h);
    let d_min = atmosphere.top_radius - r;
    let d_max = rho + h;
    return unit_from_sky_distance(clamp((d - d_min) / (d_max - d_min), 0.0, 1.0));
}

// ScatteringGrid::unit_from_mu_s (Bruneton 2017's map)
fn unit_from_mu_s(mu_s: f32) -> f32 {
    let b = atmosphere.bottom_radius;
    let d_min = atmosphere.top_radius - b;
    let d_max = horizon_length_m();
    let d = distance_to_top_boundary(b, mu_s);
    let a = (d - d_min) / (d_max - d_min);
    let big_d = distance_to_top_boundary(b, atmosphere.mu_s_min);
    let big_a = (big_d - d_min) / (d_max - d_min);
    let x_bruneton = clamp(max(1.0 - a / big_a, 0.0) / (1.0 + a), 0.0, 1.0);
    // acos by the CPU's polynomial: a GPU's acos may be 10⁻⁴ rad off.
    let x_angle = 1.0 - acos_poly(mu_s) / acos_poly(atmosphere.mu_s_min);
    return blend_mu_s_units(x_bruneton, x_angle);
}

// math::acos_poly (Abramowitz & Stegun 4.4.46).
fn acos_poly(x: f32) -> f32 {
    let a = min(abs(x), 1.0);
    var p = -0.0012624911;
    p = p * a + 0.0066700901;
    p = p * a - 0.0170881256;
    p = p * a + 0.0308918810;
    p = p * a - 0.0501743046;
    p = p * a + 0.0889789874;
    p = p * a - 0.2145988016;
    p = p * a + 1.5707963050;
    let r = sqrt(1.0 - a) * p;
    return select(r, PI - r, x < 0.0);
}

// math::atan_poly (Abramowitz & Stegun 4.4.49), |z| ≤ 1.
fn atan_poly(z: f32) -> f32 {
    let z2 = z * z;
    var p = 0.0028662257;
    p = p * z2 - 0.0161657367;
    p = p * z2 + 0.0429096138;
    p = p * z2 - 0.0752896400;
    p = p * z2 + 0.1065626393;
    p = p * z2 - 0.1420889944;
    p = p * z2 + 0.1999355085;
    p = p * z2 - 0.3333314528;
    p = p * z2 + 1.0;
    return z * p;
}

// math::angle_from_cos_sin: the angle in [0, π] of cosine ∝ c, sine ∝ s ≥ 0.
fn angle_from_cos_sin(c: f32, s_in: f32) -> f32 {
    let ac = abs(c);
    let s = max(s_in, 0.0);
    var a = 0.0;
    if ac >= s {
        if ac > 0.0 {
            a = atan_poly(s / ac);
        }
    } else {
        a = 0.5 * PI - atan_poly(ac / s);
    }
    return select(a, PI - a, c < 0.0);
}

// parameterization::blend_mu_s_units
fn blend_mu_s_units(x_bruneton: f32, x_angle: f32) -> f32 {
    return clamp((1.0 - MU_S_ANGLE_WEIGHT) * x_bruneton + MU_S_ANGLE_WEIGHT * x_angle, 0.0, 1.0);
}

// parameterization::cos_sun_azimuth
fn cos_sun_azimuth(mu: f32, mu_s: f32, nu: f32) -> f32 {
    let s = safe_sqrt((1.0 - mu * mu) * (1.0 - mu_s * mu_s));
    if s > 1e-6 {
        return clamp((nu - mu * mu_s) / s, -1.0, 1.0);
    }
    return 1.0;
}

// parameterization::unit_from_azimuth. acos_poly, not the built-in acos:
// Vulkan lets acos err by thousands of ulps (lavapipe: 3e-5 rad at
// cos φ = −0.98), the polynomial by 2e-8 rad on every driver.
fn unit_from_azimuth(cos_phi: f32) -> f32 {
    return 1.0 - sqrt(acos_poly(clamp(cos_phi, -1.0, 1.0)) / PI);
}

// ScatteringGrid::unit_from_nu
fn unit_from_nu(mu: f32, mu_s: f32, nu: f32) -> f32 {
    return unit_from_azimuth(cos_sun_azimuth(mu, mu_s, nu));
}

// ScatteringGrid::r_mu_weights
fn r_mu_weights(r: f32, mu: f32, intersects_ground: bool) -> RMuWeights {
    let lr = lerp_index(unit_from_r(r), atmosphere.scattering_dims.x);
    let half = atmosphere.scattering_dims.y / 2u;
    let x = unit_from_mu(r, mu, intersects_ground);
    if intersects_ground {
        let lm = lerp_index(1.0 - x, half);
        return RMuWeights(lr.i, lr.f, lm.i, lm.f);
    }
    let lm = lerp_index(x, half);
    return RMuWeights(lr.i, lr.f, lm.i + half, lm.f);
}

// parameterization::sun_azimuth: φ ∈ [0, π] from cos φ and the sun's
// component across the view's vertical plane (exact where acos of a
// rounded cos φ is not: near 0 and π).
fn sun_azimuth(mu: f32, mu_s: f32, nu: f32, across: f32) -> f32 {
    let sin_s = safe_sqrt(1.0 - mu_s * mu_s);
    var sin_phi = 0.0;
    if sin_s > 1e-6 {
        sin_phi = min(abs(across) / sin_s, 1.0);
    }
    return angle_from_cos_sin(cos_sun_azimuth(mu, mu_s, nu), sin_phi);
}

// parameterization::unit_from_azimuth_angle
fn unit_from_azimuth_angle(phi: f32) -> f32 {
    return 1.0 - sqrt(clamp(phi, 0.0, PI) / PI);
}

// ScatteringGrid::mu_s_nu_weights
fn mu_s_nu_weights(mu: f32, mu_s: f32, nu: f32) -> MuSNuWeights {
    return mu_s_nu_weights_from_units(unit_from_mu_s(mu_s), unit_from_nu(mu, mu_s, nu));
}

// ScatteringGrid::mu_s_nu_weights_across
fn mu_s_nu_weights_across(mu: f32, mu_s: f32, nu: f32, across: f32) -> MuSNuWeights {
    let x_nu = unit_from_azimuth_angle(sun_azimuth(mu, mu_s, nu, across));
    return mu_s_nu_weights_from_units(unit_from_mu_s(mu_s), x_nu);
}

// parameterization::sun_across: sun · (up × view) / |up × view|, 0 for a
// vertical ray.
fn sun_across(up: vec3<f32>, view: vec3<f32>, sun: vec3<f32>) -> f32 {
    let n = cross(up, view);
    let l = length(n);
    if l > 1e-6 {
        return dot(sun, n) / l;
    }
    return 0.0;
}

// ScatteringGrid::mu_s_nu_weights_from_units
fn mu_s_nu_weights_from_units(x_mu_s: f32, x_nu: f32) -> MuSNuWeights {
    let n_nu = atmosphere.scattering_dims.w;
    let ls = lerp_index(x_mu_s, atmosphere.scattering_dims.z);
    let ln = lerp_index(x_nu, n_nu);
    var inu = ln.i;
    var fnu = ln.f;
    if fnu < 1e-6 {
        fnu = 0.0;
    } else if fnu > 1.0 - 1e-6 {
        inu += 1u;
        fnu = 0.0;
    }
    if inu + 1u >= n_nu {
        fnu = 0.0;
    }
    return MuSNuWeights(ls.i, ls.f, min(inu, n_nu - 1u), fnu);
}

// IrradianceGrid::unit_from_r_mu_s: (x_μs, x_r).
fn irradiance_unit_from_r_mu_s(r: f32, mu_s: f32) -> vec2<f32> {
    let b = atmosphere.bottom_radius;
    let x_r = (r - b) / (atmosphere.top_radius - b);
    let x_mu_s = (mu_s - IRRADIANCE_MU_S_MIN) / (1.0 - IRRADIANCE_MU_S_MIN);
    return vec2<f32>(x_mu_s, x_r);
}
