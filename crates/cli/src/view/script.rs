//! `aresky view --script FILE`: the view driven without a person, for CI
//! and for timings. TOML: the window size, whether the UI is drawn, then
//! steps, each changing the state at its start, drawing frames and
//! optionally writing a screenshot.

use anyhow::{bail, Context, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Largest scripted window side and frame count (a script is a test, not a
/// film).
const MAX_SIDE: u32 = 8192;
const MAX_FRAMES: u32 = 100_000;

#[derive(Debug, Clone, PartialEq)]
pub struct Script {
    pub width: u32,
    pub height: u32,
    pub hide_ui: bool,
    /// Render below the window's resolution to hold the frame rate (off
    /// unless asked: scripted frames are full resolution).
    pub dynamic_resolution: bool,
    /// Read GPU times and the exposure meter back each frame, waited for
    /// (the default: deterministic); false: as the interactive view does,
    /// when they come back, never waiting.
    pub wait_for_reads: bool,
    pub steps: Vec<Step>,
}

/// The camera a step flies to.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScriptCamera {
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    /// Above the terrain, m.
    pub altitude_m: f64,
    pub heading_deg: f64,
    pub pitch_deg: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// Frames drawn in this step (after its changes).
    pub frames: u32,
    /// PNG written after the step (relative to the script's folder).
    pub screenshot: Option<PathBuf>,
    /// Also the linear EXR (radiance, Z distance) beside the PNG.
    #[serde(default)]
    pub exr: bool,
    pub dust_optical_depth: Option<f64>,
    pub utc: Option<String>,
    pub exposure: Option<f64>,
    /// Exposure from the picture (log-average radiance to middle grey).
    pub auto_exposure: Option<bool>,
    pub tone_mapper: Option<String>,
    pub camera: Option<ScriptCamera>,
    /// Seconds the clock advances per frame (time-lapse); 0 stops it.
    pub time_lapse_s_per_frame: Option<f64>,
    /// Input held during the step's frames, as the keyboard would give it:
    /// forward, right, up in [−1, 1], flown at the altitude-scaled speed,
    /// `seconds_per_frame` of flight per frame.
    pub fly: Option<Fly>,
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fly {
    #[serde(default)]
    pub forward: f64,
    #[serde(default)]
    pub right: f64,
    #[serde(default)]
    pub up: f64,
    pub seconds_per_frame: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScriptFile {
    width: u32,
    height: u32,
    #[serde(default)]
    hide_ui: bool,
    #[serde(default)]
    dynamic_resolution: bool,
    #[serde(default = "yes")]
    wait_for_reads: bool,
    step: Vec<Step>,
}

fn yes() -> bool {
    true
}

fn finite(name: &str, v: f64) -> Result<f64> {
    if !v.is_finite() {
        bail!("{name} = {v}: must be finite");
    }
    Ok(v)
}

impl Script {
    /// Parses a script; paths are made relative to `dir`.
    pub fn parse(text: &str, source: &str, dir: &Path) -> Result<Script> {
        let f: ScriptFile = toml::from_str(text).with_context(|| format!("script `{source}`"))?;
        let check = || -> Result<()> {
            for (name, v) in [("width", f.width), ("height", f.height)] {
                if v == 0 || v > MAX_SIDE {
                    bail!("{name} = {v}: must be in [1, {MAX_SIDE}]");
                }
            }
            if f.step.is_empty() {
                bail!("no [[step]]: a script draws at least one step");
            }
            for (i, s) in f.step.iter().enumerate() {
                let at = |what: &str| format!("step {}: {what}", i + 1);
                if s.frames == 0 || s.frames > MAX_FRAMES {
                    bail!(
                        "{}",
                        at(&format!(
                            "frames = {}: must be in [1, {MAX_FRAMES}]",
                            s.frames
                        ))
                    );
                }
                if let Some(t) = s.dust_optical_depth {
                    if !(t.is_finite() && (0.0..=20.0).contains(&t)) {
                        bail!(
                            "{}",
                            at(&format!("dust_optical_depth = {t}: must be in [0, 20]"))
                        );
                    }
                }
                if let Some(e) = s.exposure {
                    if !(e.is_finite() && e > 0.0) {
                        bail!("{}", at(&format!("exposure = {e}: must be finite and > 0")));
                    }
                }
                if let Some(t) = &s.tone_mapper {
                    if aresky_frame::tonemap::ToneMapper::parse(t).is_none() {
                        bail!(
                            "{}",
                            at(&format!(
                                "tone_mapper `{t}`: unknown; one of {}",
                                aresky_frame::tonemap::ToneMapper::NAMES.join(", ")
                            ))
                        );
                    }
                }
                if let Some(u) = &s.utc {
                    aresky_ephemeris::UtcTime::parse(u)
                        .map_err(|e| anyhow::anyhow!(at(&e.to_string())))?;
                }
                if let Some(t) = s.time_lapse_s_per_frame {
                    finite(&at("time_lapse_s_per_frame"), t)?;
                }
                if let Some(c) = &s.camera {
                    finite(&at("camera.latitude_deg"), c.latitude_deg)?;
                    finite(&at("camera.longitude_deg"), c.longitude_deg)?;
                    finite(&at("camera.heading_deg"), c.heading_deg)?;
                    finite(&at("camera.pitch_deg"), c.pitch_deg)?;
                    if !(-90.0..=90.0).contains(&c.latitude_deg) {
                        bail!(
                            "{}",
                            at(&format!(
                                "camera.latitude_deg = {}: must be in [−90, 90]",
                                c.latitude_deg
                            ))
                        );
                    }
                    if !(-90.0..=90.0).contains(&c.pitch_deg) {
                        bail!(
                            "{}",
                            at(&format!(
                                "camera.pitch_deg = {}: must be in [−90, 90]",
                                c.pitch_deg
                            ))
                        );
                    }
                    let a = c.altitude_m;
                    use crate::view::flight::{MAX_ALTITUDE_M, MIN_CLEARANCE_M};
                    if !(a.is_finite() && (MIN_CLEARANCE_M..=MAX_ALTITUDE_M).contains(&a)) {
                        bail!(
                            "{}",
                            at(&format!(
                                "camera.altitude_m = {a}: must be in [{MIN_CLEARANCE_M}, {MAX_ALTITUDE_M}] m above the terrain"
                            ))
                        );
                    }
                }
                if let Some(fly) = &s.fly {
                    for (name, v) in [
                        ("forward", fly.forward),
                        ("right", fly.right),
                        ("up", fly.up),
                    ] {
                        if !(v.is_finite() && (-1.0..=1.0).contains(&v)) {
                            bail!("{}", at(&format!("fly.{name} = {v}: must be in [−1, 1]")));
                        }
                    }
                    let s = fly.seconds_per_frame;
                    if !(s.is_finite() && s > 0.0 && s <= 60.0) {
                        bail!(
                            "{}",
                            at(&format!("fly.seconds_per_frame = {s}: must be in (0, 60]"))
                        );
                    }
                }
                if let Some(p) = &s.screenshot {
                    if p.extension().and_then(|e| e.to_str()) != Some("png") {
                        bail!(
                            "{}",
                            at(&format!("screenshot `{}`: must end in .png", p.display()))
                        );
                    }
                }
                if s.exr && s.screenshot.is_none() {
                    bail!("{}", at("exr = true needs a screenshot"));
                }
            }
            Ok(())
        };
        check().with_context(|| format!("script `{source}`"))?;
        Ok(Script {
            width: f.width,
            height: f.height,
            hide_ui: f.hide_ui,
            dynamic_resolution: f.dynamic_resolution,
            wait_for_reads: f.wait_for_reads,
            steps: f
                .step
                .into_iter()
                .map(|mut s| {
                    s.screenshot = s
                        .screenshot
                        .map(|p| if p.is_relative() { dir.join(p) } else { p });
                    s
                })
                .collect(),
        })
    }

    /// Reads and parses the script file at `path`.
    pub fn load(path: &Path) -> Result<Script> {
        let text = aresky_atmosphere::io::input::read_text(path)
            .with_context(|| format!("--script `{}`: cannot read it", path.display()))?;
        Script::parse(
            &text,
            &path.display().to_string(),
            path.parent().unwrap_or(Path::new(".")),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Script> {
        Script::parse(text, "t.toml", Path::new("/d"))
    }

    #[test]
    fn a_full_script_parses() {
        let s = parse(
            "width = 320\nheight = 180\nhide_ui = true\n[[step]]\nframes = 3\nscreenshot = \"a.png\"\nexr = true\n\
             dust_optical_depth = 2.0\nutc = \"2026-01-01T12:00:00Z\"\nexposure = 2.0\ntone_mapper = \"aces\"\n\
             camera = { latitude_deg = 1.0, longitude_deg = 2.0, altitude_m = 100.0, heading_deg = 90.0, pitch_deg = 5.0 }\n\
             [[step]]\nframes = 1\nfly = { forward = 1.0, seconds_per_frame = 0.1 }\n",
        )
        .unwrap();
        assert_eq!(
            (s.width, s.height, s.hide_ui, s.steps.len()),
            (320, 180, true, 2)
        );
        assert_eq!(
            s.steps[0].screenshot.as_deref(),
            Some(Path::new("/d/a.png"))
        );
        assert_eq!(s.steps[0].dust_optical_depth, Some(2.0));
        assert_eq!(s.steps[1].fly.unwrap().forward, 1.0);
    }

    #[test]
    fn bad_scripts_say_what_is_wrong() {
        let cases = [
            ("width = 0\nheight = 1\n[[step]]\nframes = 1\n", "width = 0"),
            ("width = 10\nheight = 10\n", "missing field `step`"),
            ("width = 10\nheight = 10\nstep = []\n", "no [[step]]"),
            ("width = 10\nheight = 10\nwobble = 1\n[[step]]\nframes = 1\n", "unknown field `wobble`"),
            ("width = 10\nheight = 10\n[[step]]\nframes = 0\n", "step 1: frames = 0"),
            ("width = 10\nheight = 10\n[[step]]\nframes = 1\ndust_optical_depth = -1.0\n", "dust_optical_depth = -1"),
            ("width = 10\nheight = 10\n[[step]]\nframes = 1\nexposure = nan\n", "exposure = NaN"),
            ("width = 10\nheight = 10\n[[step]]\nframes = 1\ntone_mapper = \"x\"\n", "tone_mapper `x`"),
            ("width = 10\nheight = 10\n[[step]]\nframes = 1\nutc = \"yesterday\"\n", "step 1: utc"),
            ("width = 10\nheight = 10\n[[step]]\nframes = 1\nscreenshot = \"a.jpg\"\n", "must end in .png"),
            ("width = 10\nheight = 10\n[[step]]\nframes = 1\nexr = true\n", "needs a screenshot"),
            (
                "width = 10\nheight = 10\n[[step]]\nframes = 1\ncamera = { latitude_deg = 0.0, longitude_deg = 0.0, altitude_m = 0.5, heading_deg = 0.0, pitch_deg = 0.0 }\n",
                "camera.altitude_m = 0.5",
            ),
            ("width = 10\nheight = 10\n[[step]]\nframes = 1\nfly = { forward = 2.0, seconds_per_frame = 1.0 }\n", "fly.forward = 2"),
        ];
        for (text, want) in cases {
            let e = format!("{:#}", parse(text).unwrap_err());
            assert!(e.contains(want) && e.contains("t.toml"), "{text:?}: {e}");
        }
    }
}
