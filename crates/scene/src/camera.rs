//! A camera placed on a planet by latitude, longitude and altitude, turned
//! by heading, pitch and roll in the local east–north–up frame; it becomes
//! the renderer-agnostic [`CameraFrame`] (planet frame, metres, reversed-Z).

use crate::heightfield::tangent_basis;
use crate::terrain::direction;
use aresky_frame::{CameraFrame, DepthConvention};
use glam::{DMat4, DVec3};

/// What the altitude is measured from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AltitudeReference {
    Terrain,
    Datum,
}

/// A camera as a scene file gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneCamera {
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    pub altitude_m: f64,
    pub altitude_reference: AltitudeReference,
    /// Degrees clockwise from north.
    pub heading_deg: f64,
    /// Degrees above the horizontal.
    pub pitch_deg: f64,
    pub roll_deg: f64,
    pub vertical_fov_deg: f64,
    pub width: usize,
    pub height: usize,
}

/// The camera resolved against the terrain.
#[derive(Debug, Clone, Copy)]
pub struct PlacedCamera {
    pub frame: CameraFrame,
    /// Eye position, planet frame, m.
    pub eye: DVec3,
    pub forward: DVec3,
    /// Local east, north, up at the eye.
    pub east: DVec3,
    pub north: DVec3,
    pub up: DVec3,
    /// Angle subtended by one pixel, radians.
    pub pixel_angle: f64,
    pub width: usize,
    pub height: usize,
    pub roll_deg: f64,
}

impl SceneCamera {
    /// Places the camera above `ground_height_m` (the terrain's height
    /// under it) on a planet of `radius_m`.
    pub fn place(&self, radius_m: f64, ground_height_m: f64) -> PlacedCamera {
        let up = direction(self.latitude_deg, self.longitude_deg);
        let (east, north) = tangent_basis(up);
        let base = match self.altitude_reference {
            AltitudeReference::Terrain => ground_height_m,
            AltitudeReference::Datum => 0.0,
        };
        let eye = up * (radius_m + base + self.altitude_m);
        let (h, p, r) = (
            self.heading_deg.to_radians(),
            self.pitch_deg.to_radians(),
            self.roll_deg.to_radians(),
        );
        let horizontal = east * h.sin() + north * h.cos();
        let forward = horizontal * p.cos() + up * p.sin();
        let right0 = forward.cross(up).try_normalize().unwrap_or(east);
        let up0 = right0.cross(forward);
        let cam_up = up0 * r.cos() - right0 * r.sin();
        let view = glam::dcamera::rh::view::look_at_mat4(eye, eye + forward, cam_up);
        let clearance = (base + self.altitude_m - ground_height_m).max(0.01);
        let near = (clearance * 0.05).clamp(0.01, 1000.0);
        let fov = self.vertical_fov_deg.to_radians();
        let projection = glam::dcamera::rh::proj::directx::perspective_infinite_reverse(
            fov,
            self.width as f64 / self.height as f64,
            near,
        );
        PlacedCamera {
            frame: CameraFrame {
                view,
                projection,
                depth: DepthConvention::ReversedZ,
            },
            eye,
            forward,
            east,
            north,
            up,
            pixel_angle: fov / self.height as f64,
            width: self.width,
            height: self.height,
            roll_deg: self.roll_deg,
        }
    }
}

impl PlacedCamera {
    /// Depth-buffer value of a point at distance `t` along unit `dir`. A
    /// point nearer than the near plane (a wide frame's edge, beside the
    /// camera) is put on it, as a raster's clipping would: a depth buffer
    /// holds [0, 1].
    pub fn depth_of(&self, dir: DVec3, t: f64) -> f32 {
        let p = self.eye + dir * t;
        let clip = self.frame.projection * self.frame.view * p.extend(1.0);
        ((clip.z / clip.w) as f32).min(1.0)
    }

    /// View × projection, for renderers that need it.
    pub fn view_projection(&self) -> DMat4 {
        self.frame.projection * self.frame.view
    }
}
