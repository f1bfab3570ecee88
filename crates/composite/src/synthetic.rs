//! A synthetic renderer frame: a smooth sphere of terrain seen by a camera
//! above its pole, with exact depth, a flat colour and normals. Used by the
//! tests of the CPU and GPU passes (the same inputs for both) and by
//! examples; the real planet renderer is `aresky-scene`.

use aresky_frame::LinearImage;
use aresky_frame::{pixel_ndc_x, pixel_ndc_y, CameraFrame, DepthConvention, PlanetFrame};
use glam::{DQuat, DVec3, DVec4};

/// What to draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereFrameSpec {
    pub width: usize,
    pub height: usize,
    /// Radius of the datum (the atmosphere's bottom), m.
    pub datum_radius_m: f64,
    /// Height of the drawn sphere above the datum, m (negative: below).
    pub terrain_above_datum_m: f64,
    /// Camera altitude above the datum, m.
    pub altitude_m: f64,
    /// Camera pitch below the horizontal, degrees (positive looks down).
    pub pitch_deg: f64,
    /// Vertical field of view, degrees.
    pub fov_deg: f64,
    /// The renderer's length unit, metres.
    pub unit_m: f64,
    pub depth: DepthConvention,
    /// Surface colour (radiance or albedo, per channel).
    pub color: [f32; 3],
}

impl SphereFrameSpec {
    pub fn new(width: usize, height: usize, datum_radius_m: f64) -> Self {
        SphereFrameSpec {
            width,
            height,
            datum_radius_m,
            terrain_above_datum_m: 500.0,
            altitude_m: 2000.0,
            pitch_deg: 5.0,
            fov_deg: 60.0,
            unit_m: 1.0,
            depth: DepthConvention::ReversedZ,
            color: [0.05, 0.03, 0.02],
        }
    }
}

/// A renderer's output for one frame.
#[derive(Debug, Clone)]
pub struct SyntheticFrame {
    pub camera: CameraFrame,
    pub planet: PlanetFrame,
    pub color: LinearImage,
    pub depth: Vec<f32>,
    /// World-space unit normals.
    pub normals: Vec<[f32; 3]>,
}

/// Renders the sphere: planet centred away from the world origin, camera
/// above its pole looking along +x, pitched down by `pitch_deg`.
pub fn sphere_frame(spec: &SphereFrameSpec) -> SyntheticFrame {
    let (w, h, unit_m) = (spec.width, spec.height, spec.unit_m);
    let center = DVec3::new(1.0e5, -2.0e5, 3.0e4) / unit_m;
    let eye = center + DVec3::Z * (spec.datum_radius_m + spec.altitude_m) / unit_m;
    let pitch = spec.pitch_deg.to_radians();
    let forward = DVec3::new(pitch.cos(), 0.0, -pitch.sin());
    let view = glam::dcamera::rh::view::look_at_mat4(eye, eye + forward, DVec3::Z);
    let (fov, aspect) = (spec.fov_deg.to_radians(), w as f64 / h as f64);
    // A near plane scaled to the altitude, as an orbit camera would use
    // (standard-Z f32 depth loses ~1 % of distance at 1000 km with 10 m).
    let near = (10.0f64).max(spec.altitude_m / 100.0) / unit_m;
    let projection = match spec.depth {
        DepthConvention::Standard => {
            glam::dcamera::rh::proj::directx::perspective(fov, aspect, near, 2.0e7 / unit_m)
        }
        DepthConvention::ReversedZ => {
            glam::dcamera::rh::proj::directx::perspective_infinite_reverse(fov, aspect, near)
        }
    };
    let camera = CameraFrame {
        view,
        projection,
        depth: spec.depth,
    };
    let inv = (projection * view).inverse();
    let r_terrain = (spec.datum_radius_m + spec.terrain_above_datum_m) / unit_m;
    let mut depth = vec![spec.depth.far_plane_depth() as f32; w * h];
    let mut color = LinearImage::new(w, h);
    let mut normals = vec![[0.0f32, 0.0, 1.0]; w * h];
    let rel = eye - center;
    for y in 0..h {
        for x in 0..w {
            let ndc = DVec4::new(pixel_ndc_x(x, w), pixel_ndc_y(y, h), 0.5, 1.0);
            let p = inv * ndc;
            let dir = (p.truncate() / p.w - eye).normalize();
            let b = rel.dot(dir);
            let disc = b * b - (rel.length_squared() - r_terrain * r_terrain);
            if disc < 0.0 {
                continue;
            }
            let t = -b - disc.sqrt();
            if t <= 0.0 {
                continue;
            }
            let hit = eye + dir * t;
            let clip = projection * view * hit.extend(1.0);
            let i = y * w + x;
            // Nearer than the near plane: on it, as a raster's clipping
            // would put it (a depth buffer holds [0, 1]).
            depth[i] = ((clip.z / clip.w) as f32).clamp(0.0, 1.0);
            color.data[i] = spec.color;
            let n = (hit - center).normalize();
            normals[i] = [n.x as f32, n.y as f32, n.z as f32];
        }
    }
    SyntheticFrame {
        camera,
        planet: PlanetFrame {
            center,
            orientation: DQuat::IDENTITY,
            metres_per_unit: unit_m,
        },
        color,
        depth,
        normals,
    }
}
