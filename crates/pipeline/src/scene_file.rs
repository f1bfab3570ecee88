//! Scenes by name: a built-in one or a scene TOML file, its paths (maps,
//! an atmosphere file) resolved against the file's folder.

use crate::{Error, Result};
use aresky_atmosphere::params::presets::PRESET_NAMES;
use aresky_scene::Scene;
use std::path::Path;

/// A built-in scene, or the scene file `name` (a `.toml` name or an
/// existing path).
pub fn load_scene(name: &str) -> Result<Scene> {
    let path = Path::new(name);
    if !(name.ends_with(".toml") || path.exists()) {
        return Ok(Scene::builtin(name)?);
    }
    let text = aresky_atmosphere::io::input::read_text(path)
        .map_err(|e| Error::Input(format!("scene file `{name}`: cannot read it: {e}")))?;
    let mut scene = Scene::parse(&text, name)?;
    scene.resolve_paths(path.parent().unwrap_or(Path::new(".")), PRESET_NAMES);
    Ok(scene)
}
