//! The view's panel (egui): sun, atmosphere, picture, go-to sites and a
//! screenshot button, with the HUD (frame rate, GPU times, where the camera
//! and the sun are).

use aresky_ephemeris::sites::MARS_SITES;
use aresky_ephemeris::UtcTime;
use aresky_frame::tonemap::ToneMapper;

/// How the sun is placed.
#[derive(Debug, Clone, PartialEq)]
pub enum SunMode {
    /// Azimuth (clockwise from north) and elevation at the camera, degrees.
    Local {
        azimuth_deg: f64,
        elevation_deg: f64,
    },
    /// From a UTC time (Mars24, or NOAA for Earth).
    Dated { utc: UtcTime, earth: bool },
}

/// What the panel edits.
#[derive(Debug, Clone, PartialEq)]
pub struct Controls {
    pub sun: SunMode,
    pub playing: bool,
    /// Simulated seconds per real second.
    pub time_lapse: f64,
    /// The atmosphere: a preset name or a file.
    pub atmosphere: String,
    /// The dust's vertical optical depth, as the atmosphere's `[dust]`
    /// defines it; None without dust.
    pub dust_optical_depth: Option<f64>,
    pub exposure: f64,
    /// Exposure follows the picture (log-average radiance to middle grey).
    pub auto_exposure: bool,
    pub mapper: ToneMapper,
}

/// What the HUD shows.
#[derive(Debug, Clone, Default)]
pub struct Hud {
    pub fps: f64,
    /// (label, milliseconds): GPU timestamps, or the CPU clock (the label
    /// says which).
    pub times: Vec<(String, f64)>,
    pub altitude_m: f64,
    pub sun_elevation_deg: f64,
    pub sun_azimuth_deg: f64,
    /// Local true solar time (hours) and Ls (degrees), for a dated Mars sun.
    pub ltst_h: Option<f64>,
    pub ls_deg: Option<f64>,
    /// Internal resolution as a fraction of the window's, and why it is
    /// lowered.
    pub render_scale: f64,
    pub status: Vec<String>,
}

/// A request from the panel that the view carries out.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    GoTo {
        latitude_deg: f64,
        longitude_deg: f64,
    },
    Screenshot,
}

/// The panel and the HUD; returns the actions asked for.
pub fn draw(
    ui: &mut egui::Ui,
    c: &mut Controls,
    hud: &Hud,
    utc_text: &mut String,
    file_text: &mut String,
) -> Vec<Action> {
    let mut actions = Vec::new();
    egui::Panel::left("aresky panel")
        .resizable(false)
        .default_size(250.0)
        .show(ui, |ui| {
            ui.heading("aresky view");
            ui.separator();
            ui.strong("Sun");
            match &mut c.sun {
                SunMode::Local {
                    azimuth_deg,
                    elevation_deg,
                } => {
                    ui.add(egui::Slider::new(azimuth_deg, 0.0..=360.0).text("azimuth °"));
                    ui.add(egui::Slider::new(elevation_deg, -20.0..=90.0).text("elevation °"));
                    if ui.button("From a date (now)").clicked() {
                        c.sun = SunMode::Dated {
                            utc: super::clock::now(),
                            earth: c.atmosphere.starts_with("earth"),
                        };
                        *utc_text = String::new();
                    }
                }
                SunMode::Dated { utc, earth } => {
                    ui.label(if *earth {
                        "Earth (NOAA)"
                    } else {
                        "Mars (Mars24)"
                    });
                    if utc_text.is_empty() {
                        *utc_text = utc.to_iso();
                    }
                    let edit = ui.add(egui::TextEdit::singleline(utc_text).hint_text("UTC"));
                    if edit.lost_focus() {
                        match UtcTime::parse(utc_text.trim()) {
                            Ok(t) => *utc = t,
                            Err(_) => *utc_text = utc.to_iso(),
                        }
                    }
                    if !edit.has_focus() {
                        *utc_text = utc.to_iso();
                    }
                    ui.horizontal(|ui| {
                        if ui.button("Now").clicked() {
                            *utc = super::clock::now();
                        }
                        let label = if c.playing { "Pause" } else { "Play" };
                        if ui.button(label).clicked() {
                            c.playing = !c.playing;
                        }
                    });
                    ui.add(
                        egui::Slider::new(&mut c.time_lapse, 1.0..=100_000.0)
                            .logarithmic(true)
                            .text("× time"),
                    );
                }
            }
            ui.separator();
            ui.strong("Atmosphere");
            egui::ComboBox::from_id_salt("atmosphere")
                .selected_text(c.atmosphere.as_str())
                .show_ui(ui, |ui| {
                    for p in aresky_atmosphere::params::presets::PRESET_NAMES {
                        ui.selectable_value(&mut c.atmosphere, p.to_string(), *p);
                    }
                });
            ui.horizontal(|ui| {
                ui.label("file");
                let edit =
                    ui.add(egui::TextEdit::singleline(file_text).hint_text("atmosphere.toml"));
                if edit.lost_focus() && !file_text.trim().is_empty() {
                    c.atmosphere = file_text.trim().to_string();
                    c.dust_optical_depth = None;
                }
            });
            if let Some(tau) = &mut c.dust_optical_depth {
                ui.add(egui::Slider::new(tau, 0.0..=5.0).text("dust τ"));
            }
            ui.separator();
            ui.strong("Picture");
            ui.add(
                egui::Slider::new(&mut c.exposure, 0.01..=100.0)
                    .logarithmic(true)
                    .text("exposure"),
            );
            egui::ComboBox::from_id_salt("tone mapper")
                .selected_text(format!("{:?}", c.mapper))
                .show_ui(ui, |ui| {
                    for name in ToneMapper::NAMES {
                        let m = ToneMapper::parse(name).expect("listed");
                        ui.selectable_value(&mut c.mapper, m, name);
                    }
                });
            ui.separator();
            ui.strong("Go to");
            ui.horizontal_wrapped(|ui| {
                for (name, lat, lon) in MARS_SITES {
                    if ui.button(*name).clicked() {
                        actions.push(Action::GoTo {
                            latitude_deg: *lat,
                            longitude_deg: *lon,
                        });
                    }
                }
            });
            ui.separator();
            if ui.button("Screenshot (PNG + EXR)").clicked() {
                actions.push(Action::Screenshot);
            }
            ui.separator();
            ui.strong("HUD");
            ui.label(format!("{:.1} fps", hud.fps));
            for (label, ms) in &hud.times {
                ui.label(format!("{label}: {ms:.2} ms"));
            }
            ui.label(format!("altitude {}", distance(hud.altitude_m)));
            ui.label(format!(
                "sun elevation {:.2}°, azimuth {:.1}°",
                hud.sun_elevation_deg, hud.sun_azimuth_deg
            ));
            if let (Some(t), Some(ls)) = (hud.ltst_h, hud.ls_deg) {
                let (h, m) = (t.floor(), (t.fract() * 60.0).floor());
                ui.label(format!("LTST {h:02}:{m:02}, Ls {ls:.1}°"));
            }
            if hud.render_scale < 1.0 {
                ui.label(format!(
                    "dynamic resolution: {:.0} % (CPU driver, holding ~5 fps)",
                    100.0 * hud.render_scale
                ));
            }
            for s in &hud.status {
                ui.label(s);
            }
            ui.small(
                "WASD move, Q/E down/up, right mouse button: look, Tab: hide this panel, Esc: quit",
            );
        });
    actions
}

/// A distance for people: m below 10 km, km above.
fn distance(m: f64) -> String {
    if m < 1.0e4 {
        format!("{m:.1} m")
    } else {
        format!("{:.1} km", m / 1e3)
    }
}
