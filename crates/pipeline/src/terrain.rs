//! The terrain around a camera, as `render` and `view` both draw it: the
//! scene's terrain, the heightfield under the camera (ground heights, shadow
//! rays), the sun's shadows on it, and the clipmap the GPU raster draws.

use crate::{Error, Result};
use aresky_scene::clipmap::{Clipmap, Sources};
use aresky_scene::shadows::SunShadows;
use aresky_scene::terrain::{direction, ProceduralTerrain};
use aresky_scene::{AltitudeReference, Heightfield, Lighting, PlacedCamera, SceneCamera};
use std::sync::Arc;

/// The heightfield's finest spacing for `camera`, m: a quarter of its
/// clearance (finer is invisible, coarser shows facets at grazing angles).
pub fn terrain_spacing_m(camera: &SceneCamera) -> f64 {
    let clearance = match camera.altitude_reference {
        AltitudeReference::Terrain => camera.altitude_m,
        AltitudeReference::Datum => camera.altitude_m.abs().max(1.0),
    };
    (clearance * 0.25).max(0.25)
}

/// The heightfield of `terrain` centred under `camera`, levels out to
/// 3,000 km.
pub fn heightfield_around(terrain: &ProceduralTerrain, camera: &SceneCamera) -> Heightfield {
    let site = direction(camera.latitude_deg, camera.longitude_deg);
    Heightfield::new(terrain, site, terrain_spacing_m(camera), 3.0e6)
}

/// `camera` placed over the ground of `heightfield` on a planet of datum
/// radius `radius_m`, with that ground's height (m above the datum).
pub fn place_over(
    heightfield: &Heightfield,
    camera: &SceneCamera,
    radius_m: f64,
) -> (PlacedCamera, f64) {
    let ground = heightfield.height(direction(camera.latitude_deg, camera.longitude_deg));
    (camera.place(radius_m, ground), ground)
}

/// [`place_over`], and an error (naming `scene`) for a camera given above
/// the datum that lies below the terrain.
pub fn place_camera(
    heightfield: &Heightfield,
    camera: &SceneCamera,
    radius_m: f64,
    scene: &str,
) -> Result<(PlacedCamera, f64)> {
    let (placed, ground) = place_over(heightfield, camera, radius_m);
    if camera.altitude_reference == AltitudeReference::Datum && camera.altitude_m <= ground {
        return Err(Error::Input(format!(
            "scene `{scene}`: camera.altitude_m {} m (above the datum) is below the terrain there ({ground:.1} m)",
            camera.altitude_m
        )));
    }
    Ok((placed, ground))
}

/// What the terrain's samples are taken from: the terrain, the heightfield
/// under `camera` and its sun shadows for `lighting`.
#[derive(Clone)]
pub struct TerrainSources {
    pub terrain: Arc<ProceduralTerrain>,
    pub heightfield: Arc<Heightfield>,
    pub shadows: Option<Arc<SunShadows>>,
    /// The camera the heightfield is centred under.
    pub camera: SceneCamera,
    /// The light the shadows (and a clipmap's lit fractions) are for.
    pub lighting: Lighting,
}

impl TerrainSources {
    /// Sources over `heightfield`, with shadows for `lighting` computed now.
    pub fn new(
        terrain: Arc<ProceduralTerrain>,
        heightfield: Arc<Heightfield>,
        camera: SceneCamera,
        lighting: Lighting,
    ) -> Self {
        let shadows = Some(Arc::new(SunShadows::new(&heightfield, lighting.sun)));
        TerrainSources {
            terrain,
            heightfield,
            shadows,
            camera,
            lighting,
        }
    }

    pub fn sources(&self) -> Sources<'_> {
        Sources {
            terrain: &self.terrain,
            shadows: self.shadows.as_deref().map(|s| (&*self.heightfield, s)),
        }
    }

    /// The clipmap the GPU raster draws for `camera` (placed over ground
    /// `ground_m` high): heights and albedo from the terrain, shadows in
    /// the lit colour, or as the sun's visibility for the pass to light
    /// albedo with.
    pub fn clipmap(&self, camera: &PlacedCamera, ground_m: f64) -> Clipmap {
        Clipmap::for_camera(camera, ground_m, self.sources())
    }
}
