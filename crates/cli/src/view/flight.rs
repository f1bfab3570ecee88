//! Flying the view's camera: WASD/QE and mouse look, with the speed scaled
//! by the height above the terrain, so that one flight goes from
//! 10,000 km down to 2 m. The camera is held above the terrain (its
//! altitude is measured from the ground under it), so it cannot pass
//! through it.

use aresky_scene::{AltitudeReference, SceneCamera};

/// The lowest the camera goes above the terrain, m.
pub const MIN_CLEARANCE_M: f64 = 2.0;
/// The highest, m (above the terrain).
pub const MAX_ALTITUDE_M: f64 = 1.0e7;

/// Horizontal speed at full stick, in heights above the ground per second:
/// the ground appears to move at the same rate at every altitude.
const SPEED_HEIGHTS_PER_S: f64 = 1.0;
/// Climb rate at full stick: the altitude changes by e per second.
const CLIMB_E_PER_S: f64 = 1.0;
/// Degrees turned per pixel of mouse motion.
const LOOK_DEG_PER_PIXEL: f64 = 0.15;

/// Input held during a frame: each axis in [−1, 1].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stick {
    pub forward: f64,
    pub right: f64,
    pub up: f64,
}

/// The camera, in the scene camera's terms (altitude above the terrain).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    pub altitude_m: f64,
    pub heading_deg: f64,
    pub pitch_deg: f64,
    pub vertical_fov_deg: f64,
}

impl Flight {
    /// From a scene's camera; a datum altitude becomes a height above
    /// `ground_m` (the terrain there).
    pub fn from_scene(c: &SceneCamera, ground_m: f64) -> Self {
        let altitude_m = match c.altitude_reference {
            AltitudeReference::Terrain => c.altitude_m,
            AltitudeReference::Datum => c.altitude_m - ground_m,
        };
        Flight {
            latitude_deg: c.latitude_deg,
            longitude_deg: c.longitude_deg,
            altitude_m: altitude_m.clamp(MIN_CLEARANCE_M, MAX_ALTITUDE_M),
            heading_deg: c.heading_deg,
            pitch_deg: c.pitch_deg,
            vertical_fov_deg: c.vertical_fov_deg,
        }
    }

    /// The scene camera of a `width` × `height` frame.
    pub fn camera(&self, width: usize, height: usize) -> SceneCamera {
        SceneCamera {
            latitude_deg: self.latitude_deg,
            longitude_deg: self.longitude_deg,
            altitude_m: self.altitude_m,
            altitude_reference: AltitudeReference::Terrain,
            heading_deg: self.heading_deg,
            pitch_deg: self.pitch_deg,
            roll_deg: 0.0,
            vertical_fov_deg: self.vertical_fov_deg,
            width,
            height,
        }
    }

    /// Flies `dt_s` seconds with `stick` on a sphere of `radius_m`:
    /// horizontal motion along the heading (great circle steps), climb as a
    /// factor of the altitude.
    pub fn fly(&mut self, stick: Stick, dt_s: f64, radius_m: f64) {
        let speed = SPEED_HEIGHTS_PER_S * self.altitude_m;
        let (f, r) = (stick.forward * speed * dt_s, stick.right * speed * dt_s);
        if f != 0.0 || r != 0.0 {
            let h = self.heading_deg.to_radians();
            // North and east displacement, m.
            let north = f * h.cos() - r * h.sin();
            let east = f * h.sin() + r * h.cos();
            let distance = north.hypot(east);
            let bearing = east.atan2(north);
            let (lat, lon) = (
                self.latitude_deg.to_radians(),
                self.longitude_deg.to_radians(),
            );
            let d = distance / radius_m;
            let lat2 = (lat.sin() * d.cos() + lat.cos() * d.sin() * bearing.cos()).asin();
            let lon2 =
                lon + (bearing.sin() * d.sin() * lat.cos()).atan2(d.cos() - lat.sin() * lat2.sin());
            self.latitude_deg = lat2.to_degrees();
            self.longitude_deg = lon2.to_degrees().rem_euclid(360.0);
        }
        self.altitude_m = (self.altitude_m * (stick.up * CLIMB_E_PER_S * dt_s).exp())
            .clamp(MIN_CLEARANCE_M, MAX_ALTITUDE_M);
    }

    /// Turns by a mouse motion of (dx, dy) pixels.
    pub fn look(&mut self, dx: f64, dy: f64) {
        self.heading_deg = (self.heading_deg + dx * LOOK_DEG_PER_PIXEL).rem_euclid(360.0);
        self.pitch_deg = (self.pitch_deg - dy * LOOK_DEG_PER_PIXEL).clamp(-89.0, 89.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(altitude_m: f64) -> Flight {
        Flight {
            latitude_deg: 0.0,
            longitude_deg: 10.0,
            altitude_m,
            heading_deg: 90.0,
            pitch_deg: 0.0,
            vertical_fov_deg: 60.0,
        }
    }

    #[test]
    fn speed_scales_with_altitude() {
        let r = 3.3895e6;
        for h in [2.0, 1e3, 1e6] {
            let mut c = at(h);
            c.fly(
                Stick {
                    forward: 1.0,
                    ..Default::default()
                },
                0.5,
                r,
            );
            // East along the equator: half a height per half second.
            let moved = (c.longitude_deg - 10.0).to_radians() * r;
            assert!((moved / h - 0.5).abs() < 1e-6, "{h}: moved {moved}");
            assert!(c.latitude_deg.abs() < 1e-9);
        }
    }

    #[test]
    fn altitude_stays_between_the_ground_and_the_ceiling() {
        let mut c = at(10.0);
        for _ in 0..100 {
            c.fly(
                Stick {
                    up: -1.0,
                    ..Default::default()
                },
                1.0,
                3.3895e6,
            );
        }
        assert_eq!(c.altitude_m, MIN_CLEARANCE_M);
        for _ in 0..100 {
            c.fly(
                Stick {
                    up: 1.0,
                    ..Default::default()
                },
                1.0,
                3.3895e6,
            );
        }
        assert_eq!(c.altitude_m, MAX_ALTITUDE_M);
    }

    #[test]
    fn a_round_trip_returns_home() {
        let mut c = at(5e3);
        c.heading_deg = 37.0;
        let start = c;
        c.fly(
            Stick {
                forward: 1.0,
                ..Default::default()
            },
            2.0,
            3.3895e6,
        );
        c.heading_deg = (c.heading_deg + 180.0).rem_euclid(360.0);
        // Great circles: the heading back is the reverse bearing at the far
        // point, close to the start's for a short hop.
        c.fly(
            Stick {
                forward: 1.0,
                ..Default::default()
            },
            2.0,
            3.3895e6,
        );
        let d = (c.latitude_deg - start.latitude_deg).hypot(c.longitude_deg - start.longitude_deg);
        assert!(d < 1e-4, "{d}°");
    }

    #[test]
    fn look_clamps_pitch() {
        let mut c = at(10.0);
        c.look(0.0, -1e6);
        assert_eq!(c.pitch_deg, 89.0);
        c.look(2400.0, 0.0);
        assert!((c.heading_deg - (90.0 + 360.0f64).rem_euclid(360.0)).abs() < 1e-9);
    }
}
