//! The control panel's widgets, in collapsible sections, each with a tooltip. Run
//! settings take effect on "Apply & reset"; view and analysis options at once.

use egui::{DragValue, RichText, Slider};

use super::control_widgets::{contact_controls, optional, realism_controls, spec_list};
use super::gear_view::GearViewOptions;
use super::live::LiveOptions;
use super::settings::{PAPER_SPEEDS_RPM, Settings};
use crate::gearset::{BUILTIN, MassMatrixVariant, Sampling, SensorModel, StiffnessModel};

/// What the panel asks of the app.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ControlAction {
    /// Apply the run settings and restart from t = 0.
    pub apply: bool,
    /// Open this file as the measured record.
    pub open_measured: Option<String>,
    /// Close the measured record.
    pub close_measured: bool,
}

/// What the panel shows of the loaded gear set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearSetFacts {
    /// Number of planets.
    pub planets: usize,
    /// Teeth of a planet (the faulty tooth's range in the controls).
    pub planet_teeth: u32,
    /// The preset's Rayleigh α (1/s) and β (s), the starting values of the overrides.
    pub damping: (f64, f64),
}

/// One collapsible section of the panel (its open state is egui's, kept between
/// sessions with the layout).
fn section(ui: &mut egui::Ui, title: &str, open: bool, body: impl FnOnce(&mut egui::Ui)) {
    egui::CollapsingHeader::new(RichText::new(title).heading())
        .default_open(open)
        .show(ui, body);
}

/// Draws the panel: *Apply & reset* (marked while `dirty`: run settings not yet
/// applied), then the sections, the most used first and open: the run (preset, fault,
/// speed), the views, then closed the analysis, more faults, the sensor, the model, a
/// measured record, realism and the display.
pub fn show(
    ui: &mut egui::Ui,
    (s, live, view): (&mut Settings, &mut LiveOptions, &mut GearViewOptions),
    facts: GearSetFacts,
    dirty: bool,
    measured: Option<&str>,
) -> ControlAction {
    let mut action = ControlAction::default();
    let label = if dirty {
        RichText::new("Apply & reset ●").strong()
    } else {
        RichText::new("Apply & reset")
    };
    if ui
        .button(label)
        .on_hover_text("Restart from t = 0 with these settings (● : run settings changed since).")
        .clicked()
    {
        action.apply = true;
    }
    section(ui, "Run", true, |ui| run_controls(ui, s, facts));
    section(ui, "Views", true, |ui| view_controls(ui, live));
    section(ui, "Analysis", false, |ui| analysis_controls(ui, s));
    section(ui, "More faults", false, |ui| {
        spec_list(
            ui,
            "Faults on any gear:",
            crate::mesh::faults::SPEC_HELP,
            "crack@planet1#3,depth=0.5",
            &mut s.faults,
        );
    });
    section(ui, "Sensor", false, |ui| sensor_controls(ui, s));
    section(ui, "Model", false, |ui| {
        model_controls(ui, s, facts.damping)
    });
    // Open while a record is: a dropped file shows what was read.
    egui::CollapsingHeader::new(RichText::new("Measured record").heading())
        .id_salt(("measured record", measured.is_some()))
        .default_open(measured.is_some())
        .show(ui, |ui| measured_controls(ui, measured, &mut action));
    section(ui, "Realism", false, |ui| realism_controls(ui, s));
    section(ui, "Display", false, |ui| display_controls(ui, live, view));
    action
}

/// The preset, the broken tooth, the speed, the run-up and the healthy twin.
fn run_controls(ui: &mut egui::Ui, s: &mut Settings, facts: GearSetFacts) {
    egui::ComboBox::from_label("preset")
        .selected_text(s.preset.clone())
        .show_ui(ui, |ui| {
            for (name, _) in BUILTIN {
                ui.selectable_value(&mut s.preset, (*name).to_string(), *name);
            }
        })
        .response
        .on_hover_text("yang2017: the paper's gear box with the documented errata (docs/guide/src/readings.md); yang2017-printed: the values as printed; rig2017: the test rig (assumed values).");
    ui.horizontal(|ui| {
        ui.label("or TOML file");
        ui.text_edit_singleline(&mut s.preset)
            .on_hover_text("A path to a preset file (see assets/presets/ for the schema).");
    });
    ui.add(Slider::new(&mut s.breakage_size, 0.0..=1.0).text("breakage p"))
        .on_hover_text("p: the fraction of the tooth's contact arc that is lost (Eq. 13). 0 is healthy, 1 the whole tooth. Cracks, spalls and faults on any gear: More faults.");
    ui.add(Slider::new(&mut s.faulty_planet, 1..=facts.planets.max(1)).text("planet"));
    ui.add(Slider::new(&mut s.faulty_tooth, 1..=facts.planet_teeth.max(1)).text("tooth"));
    ui.add(
        DragValue::new(&mut s.set_speed_rpm)
            .range(1.0..=3000.0)
            .suffix(" rpm")
            .speed(1.0),
    )
    .on_hover_text("Set speed C of the carrier (Eqs. 15–16).");
    ui.horizontal_wrapped(|ui| {
        for rpm in PAPER_SPEEDS_RPM {
            if ui
                .selectable_label(s.set_speed_rpm == rpm, format!("{rpm:.0}"))
                .clicked()
            {
                s.set_speed_rpm = rpm;
            }
        }
    })
    .response
    .on_hover_text("The paper's seven speeds.");
    ui.checkbox(&mut s.run_up, "run-up 77 to 317 rpm in 20 s")
        .on_hover_text("The paper's speed range as one run-up (set speed 0:77,20:317, held at 317 rpm after 20 s): the loads of Eqs. 15–16 follow it; the spectrogram shows the mesh orders crossing the modes.");
    ui.checkbox(&mut s.compare_healthy, "compare with healthy")
        .on_hover_text("Also simulate p = 0 and overlay it in grey in every plot (halves the simulation speed).");
}

/// The stiffness model, the contact law, damping, the step, the mass matrix, the
/// history and the stop time.
fn model_controls(ui: &mut egui::Ui, s: &mut Settings, damping: (f64, f64)) {
    egui::ComboBox::from_label("stiffness model")
        .selected_text(s.stiffness_model.map_or("preset's", StiffnessModel::name))
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut s.stiffness_model, None, "preset's");
            ui.selectable_value(&mut s.stiffness_model, Some(StiffnessModel::Paper), "paper");
            ui.selectable_value(&mut s.stiffness_model, Some(StiffnessModel::Energy), "energy");
        })
        .response
        .on_hover_text("Mesh stiffness: paper (Eqs. 2–4, a parabola per pair) or energy (potential-energy method from the preset's [tooth] geometry, e.g. energy-demo).");
    contact_controls(ui, s);
    optional(
        ui,
        "α (1/s)",
        &mut s.alpha_per_s,
        damping.0,
        "Rayleigh mass coefficient: C = αM + βK. Unset: the preset's value.",
    );
    optional(
        ui,
        "β (s)",
        &mut s.beta_s,
        damping.1,
        "Rayleigh stiffness coefficient. Unset: the preset's value.",
    );
    ui.horizontal(|ui| {
        ui.label("dt");
        ui.add(DragValue::new(&mut s.dt_us).range(0.05..=20.0).suffix(" µs").speed(0.05));
        ui.label("sample rate");
        ui.add(DragValue::new(&mut s.sample_rate_hz).range(1000.0..=200_000.0).suffix(" Hz").speed(100.0));
    })
    .response
    .on_hover_text("Newmark step (the paper: 1 µs) and sensor rate (40 kHz); 1/rate must be a whole number of steps.");
    egui::ComboBox::from_label("mass matrix")
        .selected_text(match s.mass_matrix {
            None => "preset's",
            Some(MassMatrixVariant::Diagonal) => "diagonal",
            Some(MassMatrixVariant::Consistent) => "consistent",
        })
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut s.mass_matrix, None, "preset's");
            ui.selectable_value(&mut s.mass_matrix, Some(MassMatrixVariant::Diagonal), "diagonal (Table 2)");
            ui.selectable_value(&mut s.mass_matrix, Some(MassMatrixVariant::Consistent), "consistent");
        })
        .response
        .on_hover_text("diagonal: the paper's mass matrix, which reproduces Table 2; consistent: with the frame-transport cross terms (readings §3).");
    ui.horizontal(|ui| {
        ui.label("history");
        ui.add(DragValue::new(&mut s.history_s).range(0.1..=600.0).suffix(" s").speed(0.5));
        ui.label("stop at");
        ui.add(DragValue::new(&mut s.duration_s).range(0.0..=3600.0).suffix(" s").speed(0.5));
    })
    .response
    .on_hover_text("history: the ring buffer kept for scrubbing and plots (about 60 MB per 10 s with 3 planets and the healthy twin). stop at: 0 runs until paused.");
}

/// The demodulation band and the analysis window.
fn analysis_controls(ui: &mut egui::Ui, s: &mut Settings) {
    let mut auto = s.band_hz.is_none();
    ui.checkbox(&mut auto, "automatic band (kurtogram)")
        .on_hover_text("Pick the demodulation band where the spectral kurtosis is largest; otherwise the band below (the paper: 1700–2500 Hz).");
    if auto {
        s.band_hz = None;
    } else {
        let nyquist = s.sample_rate_hz / 2.0 * 0.98;
        let band = s.band_hz.get_or_insert([1700.0, 2500.0]);
        ui.horizontal(|ui| {
            ui.label("band");
            let (lo_max, hi_min) = (band[1] - 1.0, band[0] + 1.0);
            ui.add(
                DragValue::new(&mut band[0])
                    .range(1.0..=lo_max)
                    .suffix(" Hz"),
            );
            ui.add(
                DragValue::new(&mut band[1])
                    .range(hi_min..=nyquist)
                    .suffix(" Hz"),
            );
        });
    }
    ui.add(
        Slider::new(&mut s.analysis_window_s, 0.05..=4.0)
            .logarithmic(true)
            .text("window (s)"),
    )
    .on_hover_text("The sliding window of the spectra: the newest this-many seconds.");
}

/// What the plots span and which views are on.
fn view_controls(ui: &mut egui::Ui, live: &mut LiveOptions) {
    ui.add(
        Slider::new(&mut live.time_span_s, 0.001..=2.0)
            .logarithmic(true)
            .text("time span (s)"),
    )
    .on_hover_text("Width of the stiffness and waveform plots.");
    ui.add(
        Slider::new(&mut live.spectrum_max_hz, 100.0..=20_000.0)
            .logarithmic(true)
            .text("spectrum to (Hz)"),
    );
    let below = live.spectrum_max_hz * 0.99;
    live.spectrum_min_hz = live.spectrum_min_hz.min(below);
    ui.add(Slider::new(&mut live.spectrum_min_hz, 0.0..=below).text("spectrum from (Hz)"))
        .on_hover_text("The spectrum's left end: zoom onto a mesh line and its sidebands.");
    ui.add(
        Slider::new(&mut live.envelope_max_hz, 10.0..=1000.0)
            .logarithmic(true)
            .text("envelope to (Hz)"),
    );
    ui.checkbox(&mut live.spectrogram, "spectrogram")
        .on_hover_text("The short-time spectrum of the newest 4 s (0–4 kHz, dB), scrolling with the simulation; against carrier speed, with the mesh orders, during a run-up.");
    angle_controls(ui, live);
}

/// The gear view's overlays and zoom, the simulation's pace (the legends and the
/// frame-time overlay are in the *View* menu).
fn display_controls(ui: &mut egui::Ui, live: &mut LiveOptions, view: &mut GearViewOptions) {
    ui.checkbox(&mut view.line_of_action, "lines of action");
    ui.checkbox(&mut view.labels, "labels");
    ui.add(
        Slider::new(&mut view.exaggeration, 1.0..=10_000.0)
            .logarithmic(true)
            .text("vibration ×"),
    )
    .on_hover_text("Draw the bodies' vibration displacements (µm) this many times larger.");
    if ui
        .button("Fit to view")
        .on_hover_text("Or double-click the gears. Drag pans, scroll zooms.")
        .clicked()
    {
        view.view = None;
    }
    pace_control(ui, &mut live.pace_x);
}

/// Sensor model, sampling and the housing sensor's angle.
fn sensor_controls(ui: &mut egui::Ui, s: &mut Settings) {
    egui::ComboBox::from_label("sensor")
        .selected_text(s.sensor.map_or("preset's", SensorModel::name))
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut s.sensor, None, "preset's");
            for m in [SensorModel::Paper, SensorModel::TransferPath, SensorModel::Both] {
                ui.selectable_value(&mut s.sensor, Some(m), m.name());
            }
        })
        .response
        .on_hover_text("paper: Eq. 18, the ring's acceleration. transfer-path: a housing accelerometer hearing each planet through a Hann window of its distance from the sensor (drawn on the housing). both: side by side.");
    egui::ComboBox::from_label("sampling")
        .selected_text(s.sampling.map_or("preset's", Sampling::name))
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut s.sampling, None, "preset's");
            for m in [Sampling::Point, Sampling::Antialiased] {
                ui.selectable_value(&mut s.sampling, Some(m), m.name());
            }
        })
        .response
        .on_hover_text("point: every (1/fs)/dt-th step, no anti-alias filter (the paper's; content near multiples of fs folds onto the mesh lines). antialiased: FIR low-pass to 0.4 fs, ≥ 80 dB from 0.5 fs, then decimation.");
    ui.horizontal(|ui| {
        let mut set = s.sensor_angle_deg.is_some();
        ui.checkbox(&mut set, "sensor angle");
        let mut a = s.sensor_angle_deg.unwrap_or(0.0);
        if set {
            ui.add(DragValue::new(&mut a).range(0.0..=359.9).suffix("°").speed(1.0));
        }
        s.sensor_angle_deg = set.then_some(a);
    })
    .response
    .on_hover_text("Where the transfer-path sensor sits on the housing, degrees in [0, 360) counter-clockwise from +x. Unset: the preset's.");
}

/// The orders and TSA views and the revolutions they take.
fn angle_controls(ui: &mut egui::Ui, live: &mut LiveOptions) {
    ui.checkbox(&mut live.residual, "residual (faulty − healthy)")
        .on_hover_text("With compare with healthy: the waveform and the spectra show the run minus its healthy twin at the same instants, the fault's signature alone — a crack's change is visible there even where it is 0.1 % of the RMS.");
    ui.checkbox(&mut live.orders, "orders")
        .on_hover_text("The spectrum and envelope spectrum in carrier orders: the newest revolutions resampled at constant carrier angle (order tracking, as analyze --orders), so that a speed change does not smear the lines. Cursors in orders.");
    ui.checkbox(&mut live.tsa, "TSA")
        .on_hover_text("The time-synchronous average over the newest whole carrier revolutions, with FM4, NA4 and ER; with the transfer-path sensor also each planet's separated average (McFadden), as analyze --tsa --planet-separation --indicators.");
    if live.orders || live.tsa {
        ui.add(
            Slider::new(
                &mut live.revolutions,
                super::diagnostics::MIN_REVOLUTIONS..=100.0,
            )
            .logarithmic(true)
            .fixed_decimals(0)
            .text("revolutions"),
        )
        .on_hover_text("Carrier revolutions the orders and TSA views take (at most what the history holds; the TSA needs 3 whole ones).");
    }
}

/// The measured record: what is open, a path to open, close.
fn measured_controls(ui: &mut egui::Ui, measured: Option<&str>, action: &mut ControlAction) {
    match measured {
        Some(about) => {
            ui.label(about);
            if ui.button("Close record").clicked() {
                action.close_measured = true;
            }
        }
        None => {
            ui.label("None: drop a WAV or CSV on the window, or give a path.");
        }
    }
    let id = ui.scope_id().with("measured path");
    let mut draft: String = ui.data_mut(|d| d.get_temp(id)).unwrap_or_default();
    ui.horizontal(|ui| {
        ui.add(egui::TextEdit::singleline(&mut draft).hint_text("path/to/record.wav"))
            .on_hover_text("A WAV (its own rate) or a CSV with a time column; its carrier speed from a carrier_speed_rpm column, else the set speed. Other rates, channels and tachs: gearscope app --input F --fs --tach ….");
        if ui.button("Open").clicked() && !draft.trim().is_empty() {
            action.open_measured = Some(draft.trim().to_string());
        }
    });
    ui.data_mut(|d| d.insert_temp(id, draft));
}

/// The simulation's pace: off, or at most a multiple of real time.
fn pace_control(ui: &mut egui::Ui, pace_x: &mut Option<f64>) {
    ui.horizontal(|ui| {
        let mut on = pace_x.is_some();
        let label = ui
            .checkbox(&mut on, "pace ≤")
            .on_hover_text("Hold the simulation to at most this many × real time, so that a machine without a GPU has cores left to draw with (gearscope app --pace; auto: 1.5× on a CPU adapter).")
            .id;
        let mut x = pace_x.unwrap_or(super::pace::CPU_ADAPTER_PACE_X);
        if on {
            ui.add(
                DragValue::new(&mut x)
                    .range(super::pace::PACE_RANGE_X)
                    .speed(0.05)
                    .suffix(" × real time"),
            )
            .labelled_by(label);
        }
        *pace_x = on.then_some(x);
    });
}
