//! The WGSL sources, split as Bevy splits its shaders: the types (the
//! uniforms, whose layouts Rust derives), the bindings, then one file of
//! functions per Rust module they mirror, and one file per precomputation
//! step. A shader is its files joined in order after a prelude of constants
//! written from Rust (`aresky_frame::gpu::prelude`); each file starts with a
//! `// ---- file` line, so that a naga error's line is easy to place.
//!
//! Each function mirrors the Rust function of the same name in
//! aresky-atmosphere; its comment names the equation or the Rust source.
//! Lengths in metres, angles as cosines, radiance in W m⁻² sr⁻¹ nm⁻¹.

/// `(name, source)` of each file, in order.
pub type Sources = &'static [(&'static str, &'static str)];

macro_rules! sources {
    ($($file:literal),* $(,)?) => {
        &[$(($file, include_str!(concat!("shaders/", $file)))),*]
    };
}

/// The atmosphere's evaluation (bind group 0): what the pass, the
/// precomputation and the twin tests share.
pub const ATMOSPHERE: Sources = sources!(
    "atmosphere/types.wgsl",
    "atmosphere/bindings.wgsl",
    "atmosphere/geometry.wgsl",
    "atmosphere/grid.wgsl",
    "atmosphere/parameterization.wgsl",
    "atmosphere/lookup.wgsl",
    "atmosphere/phase.wgsl",
    "atmosphere/medium.wgsl",
    "atmosphere/path.wgsl",
    "atmosphere/single.wgsl",
    "atmosphere/sky.wgsl",
);

/// The precomputation's steps (bind group 1), after [`ATMOSPHERE`].
pub const PRECOMPUTE: Sources = sources!(
    "precompute/types.wgsl",
    "precompute/bindings.wgsl",
    "precompute/texels.wgsl",
    "precompute/previous_order.wgsl",
    "precompute/transmittance.wgsl",
    "precompute/single_scattering.wgsl",
    "precompute/scattering_density.wgsl",
    "precompute/indirect_irradiance.wgsl",
    "precompute/multiple_scattering.wgsl",
    "precompute/accumulate.wgsl",
);

/// The atmosphere pass (bind group 1: the frame), after [`ATMOSPHERE`].
pub const PASS: Sources = sources!("pass.wgsl");

/// The files of `sources` joined into one shader's text.
pub fn join(sources: Sources) -> String {
    let mut out = String::new();
    for (name, text) in sources {
        out.push_str("// ---- ");
        out.push_str(name);
        out.push('\n');
        out.push_str(text);
        if !text.ends_with('\n') {
            out.push('\n');
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every .wgsl file under `src/shaders` is in a list, once (a file
    /// left out would be dead code that no test compiles).
    #[test]
    fn every_shader_file_is_listed_once() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/shaders");
        let mut on_disk = Vec::new();
        for entry in walk(&dir) {
            let rel = entry
                .strip_prefix(&dir)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            on_disk.push(rel);
        }
        on_disk.sort();
        let mut listed: Vec<String> = [ATMOSPHERE, PRECOMPUTE, PASS]
            .iter()
            .flat_map(|s| s.iter().map(|(n, _)| n.to_string()))
            .collect();
        listed.sort();
        assert_eq!(listed, on_disk);
    }

    fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
        let mut out = Vec::new();
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                out.extend(walk(&p));
            } else if p.extension().is_some_and(|x| x == "wgsl") {
                out.push(p);
            }
        }
        out
    }
}
