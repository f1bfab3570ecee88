// Sky radiance (W m⁻² sr⁻¹ nm⁻¹), transmittance and irradiance at a point:
// the twins of aresky_atmosphere::evaluate::sky.

struct SkySample {
    radiance: vec3<f32>,
    transmittance: vec3<f32>,
}

struct RayInAtmosphere {
    r: f32,
    mu: f32,
    mu_s: f32,
    nu: f32,
    // The sun's component across the ray's vertical plane (sun_across), the
    // same all along the ray.
    across: f32,
    // Distance the camera was moved forward to enter the atmosphere, m.
    entry_m: f32,
    hits: bool,
}

// AtmosphereModel::enter: moves a camera outside the atmosphere to where
// its ray enters it; a camera below the ground sphere is put on it.
fn enter(camera_in: vec3<f32>, view: vec3<f32>, sun: vec3<f32>) -> RayInAtmosphere {
    let top = atmosphere.top_radius;
    let bottom = atmosphere.bottom_radius;
    var camera = camera_in;
    let r0 = length(camera);
    if r0 < bottom && r0 > 0.0 {
        camera *= bottom / r0;
    }
    var r = length(camera);
    var rmu = dot(camera, view);
    var entry_m = 0.0;
    if r > top {
        // top² − (distance of closest approach)², from |camera × view|
        // (no cancellation for far cameras), as the CPU twin.
        let perp = cross(camera, view);
        let disc = top * top - dot(perp, perp);
        if disc < 0.0 || rmu >= 0.0 {
            return RayInAtmosphere(r, 0.0, 0.0, 0.0, 0.0, 0.0, false);
        }
        let d = -rmu - sqrt(disc);
        if d <= 0.0 {
            return RayInAtmosphere(r, 0.0, 0.0, 0.0, 0.0, 0.0, false);
        }
        r = top;
        rmu = -sqrt(disc);
        entry_m = d;
    }
    let cam = camera + view * entry_m;
    return RayInAtmosphere(
        r,
        clamp(rmu / r, -1.0, 1.0),
        clamp(dot(cam, sun) / r, -1.0, 1.0),
        clamp(dot(view, sun), -1.0, 1.0),
        sun_across(cam / r, view, sun),
        entry_m,
        true
    );
}

// The classic tables' pair, or where single scattering is integrated
// (integrates_single_scattering) the pair of multiple scattering alone.
struct ScatteringPair {
    // Rayleigh single + all multiple orders divided by the Rayleigh phase.
    rayleigh: vec3<f32>,
    // Single Mie without its phase function.
    mie: vec3<f32>,
    // The Mie part of orders ≥ 2 ÷ its shape, 0 where it is not read apart.
    mie_quotient: vec3<f32>,
}

// PhaseConvolution::at of mie_quotient_shape: K(ν), linear in the angle.
fn phase_convolution_at(nu: f32) -> vec3<f32> {
    let n = atmosphere.mie_quotient_points;
    let x = acos_poly(clamp(nu, -1.0, 1.0)) / PI * f32(n - 1u);
    let i = min(u32(floor(x)), n - 2u);
    let f = x - f32(i);
    return mix(mie_quotient_shape[i].xyz, mie_quotient_shape[i + 1u].xyz, f);
}

// The geometric blend of AtmosphereModel::combined_scattering's sample: exp
// of the mixed logs, floored by LOG_FLOOR.
fn geometric_mix(a: vec3<f32>, b: vec3<f32>, f: f32) -> vec3<f32> {
    return max(exp(mix(log(a + LOG_FLOOR), log(b + LOG_FLOOR), f)) - LOG_FLOOR, vec3<f32>(0.0));
}

// The `sample` closure of AtmosphereModel::combined_scattering: geometric in
// r for sky rays.
fn sample_scattering_table(table: texture_3d<f32>, rm: RMuWeights, sn: MuSNuWeights, ground: bool, geometric: f32) -> vec3<f32> {
    if ground || rm.fr == 0.0 {
        return sample_in_mu_s_nu(table, rm, sn, geometric);
    }
    // Sky rays: radiance falls about exponentially with altitude.
    let lo = sample_in_mu_s_nu(table, RMuWeights(rm.ir, 0.0, rm.imu, rm.fmu), sn, geometric);
    let hi = sample_in_mu_s_nu(table, RMuWeights(rm.ir + 1u, 0.0, rm.imu, rm.fmu), sn, geometric);
    return geometric_mix(lo, hi, rm.fr);
}

// AtmosphereModel::combined_scattering
fn combined_scattering(r: f32, mu: f32, mu_s: f32, nu: f32, across: f32, ground: bool) -> ScatteringPair {
    let rm = r_mu_weights(r, mu, ground);
    let sn = mu_s_nu_weights_across(mu, mu_s, nu, across);
    let geometric = shadow_weight(mu_s);
    var apart = vec3<f32>(0.0);
    if atmosphere.mie_quotient_points > 0u {
        apart = sample_scattering_table(mie_quotient_texture, rm, sn, ground, geometric);
    }
    return ScatteringPair(
        sample_scattering_table(scattering_texture, rm, sn, ground, geometric),
        sample_scattering_table(single_mie_scattering_texture, rm, sn, ground, geometric),
        apart
    );
}

fn apply_phases(s: ScatteringPair, nu: f32) -> vec3<f32> {
    var apart = vec3<f32>(0.0);
    if atmosphere.mie_quotient_points > 0u {
        apart = s.mie_quotient * phase_convolution_at(nu);
    }
    return s.rayleigh * rayleigh_phase(nu) + s.mie * mie_phase(nu) + apart;
}

// AtmosphereModel::sky_radiance: radiance along the ray until it leaves the
// atmosphere or meets the ground sphere (no sun disc, no ground light).
fn sky_radiance(camera: vec3<f32>, view_in: vec3<f32>, sun_in: vec3<f32>) -> SkySample {
    let view = normalize(view_in);
    let sun = normalize(sun_in);
    let ray = enter(camera, view, sun);
    if !ray.hits {
        return SkySample(vec3<f32>(0.0), vec3<f32>(1.0));
    }
    let ground = ray_intersects_ground(ray.r, ray.mu);
    var transmittance = vec3<f32>(0.0);
    if !ground {
        transmittance = transmittance_to_top(ray.r, ray.mu);
    }
    let s = combined_scattering(ray.r, ray.mu, ray.mu_s, ray.nu, ray.across, ground);
    let d = distance_to_nearest_boundary(ray.r, ray.mu, ground);
    return SkySample(apply_phases(s, ray.nu) + integrated_single(ray.r, ray.mu, ray.mu_s, ray.nu, d), transmittance);
}

// AtmosphereModel::scattering_to_distance: the paper's rough-terrain
// correction (section 5.2), L(x) − T(x, p) L(p), for the tables' part;
// single scattering over [0, d] itself where it is integrated.
fn scattering_to_distance(r: f32, mu: f32, mu_s: f32, nu: f32, across: f32, d_in: f32) -> SkySample {
    let ground = ray_intersects_ground(r, mu);
    var d = d_in;
    if ground {
        d = min(d, distance_to_bottom_boundary(r, mu));
    }
    let t = transmittance_along_ray(r, mu, d, ground);
    let s0 = combined_scattering(r, mu, mu_s, nu, across, ground);
    let p = point_along_ray(r, mu, d);
    let r_p = clamp_radius(p.x);
    let mu_s_p = clamp((r * mu_s + d * nu) / r_p, -1.0, 1.0);
    let s1 = combined_scattering(r_p, p.y, mu_s_p, nu, across, ground);
    let s = ScatteringPair(
        max(s0.rayleigh - t * s1.rayleigh, vec3<f32>(0.0)),
        max(s0.mie - t * s1.mie, vec3<f32>(0.0)),
        max(s0.mie_quotient - t * s1.mie_quotient, vec3<f32>(0.0))
    );
    return SkySample(apply_phases(s, nu) + integrated_single(r, mu, mu_s, nu, d), t);
}

// AtmosphereModel::lift_above_ground: translates a segment dipping below
// the ground sphere (terrain below the datum) so its lowest point is on it.
fn lift_above_ground(camera: vec3<f32>, view: vec3<f32>, dist: f32) -> vec3<f32> {
    let t_min = clamp(-dot(camera, view), 0.0, dist);
    let lowest = camera + view * t_min;
    let r_min = length(lowest);
    let bottom = atmosphere.bottom_radius;
    let max_dip = MAX_LIFT_FRACTION * (atmosphere.top_radius - bottom);
    if r_min >= bottom || r_min == 0.0 || bottom - r_min > max_dip {
        return camera;
    }
    return camera + lowest / r_min * (bottom - r_min + LIFT_MARGIN_M);
}

// AtmosphereModel::segment
fn segment(camera_in: vec3<f32>, view: vec3<f32>, dist: f32, sun: vec3<f32>) -> SkySample {
    let camera = lift_above_ground(camera_in, view, dist);
    let ray = enter(camera, view, sun);
    if ray.hits && dist > ray.entry_m {
        return scattering_to_distance(ray.r, ray.mu, ray.mu_s, ray.nu, ray.across, dist - ray.entry_m);
    }
    return SkySample(vec3<f32>(0.0), vec3<f32>(1.0));
}

// AtmosphereModel::sky_radiance_to_point: aerial perspective between the
// camera and a point (above or below the ground sphere).
fn sky_radiance_to_point(camera: vec3<f32>, point: vec3<f32>, sun_in: vec3<f32>) -> SkySample {
    let sun = normalize(sun_in);
    let nothing = SkySample(vec3<f32>(0.0), vec3<f32>(1.0));
    let to_point = point - camera;
    let dist = length(to_point);
    if dist == 0.0 {
        return nothing;
    }
    let view = to_point / dist;
    let start = lift_above_ground(camera, view, dist);
    let ray = enter(start, view, sun);
    if !ray.hits || dist <= ray.entry_m {
        return nothing;
    }
    let origin = start + view * ray.entry_m;
    let d = dist - ray.entry_m;
    let mu_h = mu_horizon(ray.r);
    if abs(ray.mu - mu_h) >= HORIZON_BAND_MU {
        return scattering_to_distance(ray.r, ray.mu, ray.mu_s, ray.nu, ray.across, d);
    }
    // Inside the band around the horizon: interpolate between the rays at
    // its edges, in the vertical plane of the view.
    let up = origin / ray.r;
    var horizontal = view - up * dot(view, up);
    if length(horizontal) > 0.0 {
        horizontal = normalize(horizontal);
    } else {
        horizontal = normalize(select(cross(up, vec3<f32>(1.0, 0.0, 0.0)), cross(up, vec3<f32>(0.0, 1.0, 0.0)), abs(up.x) > 0.9));
    }
    let mu_lo = mu_h - HORIZON_BAND_MU;
    let mu_hi = mu_h + HORIZON_BAND_MU;
    let lo = segment(origin, horizontal * safe_sqrt(1.0 - mu_lo * mu_lo) + up * mu_lo, d, sun);
    let hi = segment(origin, horizontal * safe_sqrt(1.0 - mu_hi * mu_hi) + up * mu_hi, d, sun);
    let f = (ray.mu - mu_lo) / (mu_hi - mu_lo);
    return SkySample(mix(lo.radiance, hi.radiance, f), mix(lo.transmittance, hi.transmittance, f));
}

struct Irradiance {
    sun: vec3<f32>,
    sky: vec3<f32>,
}

// AtmosphereModel::sun_and_sky_irradiance, W m⁻² nm⁻¹: the sky part scales
// the horizontal-surface table by (1 + n·z)/2.
fn sun_and_sky_irradiance(point: vec3<f32>, normal_in: vec3<f32>, sun_in: vec3<f32>) -> Irradiance {
    let sun = normalize(sun_in);
    let normal = normalize(normal_in);
    let r = length(point);
    let up = point / r;
    let mu_s = clamp(dot(up, sun), -1.0, 1.0);
    let rc = clamp_radius(r);
    let sky = irradiance(rc, mu_s) * (0.5 * (1.0 + dot(normal, up)));
    let sun_e = atmosphere.solar_irradiance.xyz * transmittance_to_sun(rc, mu_s) * max(dot(normal, sun), 0.0);
    return Irradiance(sun_e, sky);
}
