//! Where the scenes' planet is in their world.

use aresky_composite::PlanetFrame;
use glam::{DQuat, DVec3};

/// The planet frame of the scenes: the planet at the world origin, metres.
pub const PLANET: PlanetFrame = PlanetFrame {
    center: DVec3::ZERO,
    orientation: DQuat::IDENTITY,
    metres_per_unit: 1.0,
};
