//! The desktop explorer (eframe/egui, wgpu): the planetary stage animated by the gear
//! pass, the simulation on a background thread, and live linked plots.
//!
//! Data flow: [`worker`] (the stepper) → sample batches → [`history`] (ring buffers) →
//! gear view at the playhead ([`playback`]), time plots, and the sliding-window
//! [`analysis`] thread → spectra. Nothing here computes physics of its own.

mod actions;
pub mod analysis;
mod control_widgets;
pub mod controls;
pub mod convergence_check;
pub mod diagnostics;
pub mod export;
mod export_preset;
mod facts;
pub mod failure;
pub mod gear_view;
pub mod heap;
pub mod history;
pub mod keys;
pub mod lesson;
mod lesson_panel;
pub mod measured;
pub mod pace;
pub mod playback;
pub mod plot_cache;
pub mod plot_data;
mod plot_panel;
pub mod plots;
pub mod settings;
pub mod spectrogram;
pub mod stats;
mod submit;
pub mod tsa_plot;
mod window;
pub mod worker;

use std::sync::Arc;
use std::time::Instant;

use controls::{GearSetFacts, LiveOptions};
use failure::ThreadFailure;
use gear_view::GearViewOptions;
use history::History;
use playback::Playback;
use plot_cache::PlotCache;
use settings::Settings;
use stats::FrameStats;
use worker::{Command, Halt, RunSetup, Worker};

use crate::dynamics::Validity;
use crate::gearset::{GearSet, Kinematics};
use crate::mesh::MeshModel;
use crate::render::{Frame, Scene};
use crate::signal::diagnose::DiagnosticsOptions;

pub use window::{AppError, AppOptions, flatten, run};

/// Where the *Export* menu writes unless told otherwise (`--export-dir`), relative to the
/// working directory.
pub const DEFAULT_EXPORT_DIR: &str = "gearscope-exports";

/// Wall seconds between sliding-window analyses.
const ANALYSIS_EVERY_S: f64 = 0.25;

/// The loaded run: gear set, its mesh model and tessellated scene.
struct Loaded {
    setup: RunSetup,
    mesh: MeshModel,
    scene: Arc<Scene>,
    faults: Vec<gear_view::FaultLabel>,
    sensor_mark: Option<gear_view::SensorMark>,
    /// What the orders and TSA views compute for this gear set (cursors in orders).
    diagnostics: DiagnosticsOptions,
}

impl Loaded {
    fn new(setup: RunSetup) -> Self {
        let mesh = MeshModel::new(&setup.gear_set, &setup.config.faults)
            .expect("faults checked by RunConfig::validate");
        let scene = Arc::new(Scene::build(&setup.gear_set, &mesh.faults));
        let faults = mesh
            .faults
            .iter()
            .map(|f| gear_view::FaultLabel::of(&setup.gear_set, f))
            .collect();
        let gs = &setup.gear_set;
        let sensor_mark = gs
            .sensor
            .model
            .has_transfer_path()
            .then(|| gear_view::SensorMark {
                sensor: gs.sensor,
                housing_radius_m: crate::gearset::geometry::GearShapes::of(gs).housing_radius_m(),
            });
        // At f_c = 1 Hz the kinematics' frequencies are carrier orders.
        let diagnostics = diagnostics::options(gs, &model_kinematics(gs, &mesh, 60.0));
        Self {
            setup,
            mesh,
            scene,
            faults,
            sensor_mark,
            diagnostics,
        }
    }

    fn gs(&self) -> &GearSet {
        &self.setup.gear_set
    }

    /// Kinematics at `rpm` with the model's mesh rate (as the CLI labels simulated runs).
    fn kinematics(&self, rpm: f64) -> Kinematics {
        model_kinematics(self.gs(), &self.mesh, rpm)
    }
}

/// Kinematics of `gs` at `rpm` with the model's mesh rate and the central gears' faults of
/// `mesh`.
fn model_kinematics(gs: &GearSet, mesh: &MeshModel, rpm: f64) -> Kinematics {
    crate::mesh::faults::model_kinematics(gs, &mesh.faults, rpm)
}

/// The explorer's state; [`Explorer::ui`] draws one frame.
pub struct Explorer {
    settings: Settings,
    applied: Settings,
    error: Option<String>,
    loaded: Loaded,
    worker: Worker,
    analysis: analysis::AnalysisWorker,
    latest_analysis: Option<analysis::Outcome>,
    spectrogram: spectrogram::Panel,
    /// A new analysis outcome has frames the spectrogram's texture does not show yet.
    spectrogram_stale: bool,
    last_analysis_at: Option<Instant>,
    history: History,
    /// The time plots' decimated series (see [`plot_cache`]).
    plot_cache: PlotCache,
    run: u64,
    /// The user wants the simulation running.
    running: bool,
    halt: Option<Halt>,
    /// The running simulation's validity verdict, newest.
    validity: Option<Validity>,
    /// The stage's largest Floquet multiplier at the applied speed.
    max_multiplier: Option<Result<f64, String>>,
    /// The planets' load shares from 1 s on (a gear set with errors or friction).
    load_share: Option<crate::dynamics::load_sharing::LoadShare>,
    /// The applied run's convergence check, once asked for (a new run drops it).
    convergence: Option<convergence_check::Check>,
    /// The Help window (first steps and keys) is open.
    help_open: bool,
    /// The lesson open and its step shown.
    lesson: Option<lesson::Progress>,
    /// Where the lesson's step puts the playhead once the run has reached it, s.
    pending_playhead_s: Option<f64>,
    /// The characteristic frequency the lesson's step highlights in the Hz spectra.
    highlight: Option<crate::signal::Cursor>,
    /// Where the *Export* menu writes, and its newest outcome.
    exports: export::Exports,
    /// Where each exportable plot was drawn last frame (points), in [`export::PlotId::ALL`]'s order.
    plot_rects: [Option<egui::Rect>; 4],
    playback: Playback,
    hover_s: Option<f64>,
    view: GearViewOptions,
    live: LiveOptions,
    stats: FrameStats,
    /// When the explorer was made: frame start times are counted from it.
    opened: Instant,
    last_frame: Option<Instant>,
    /// A measured record shown beside the run (`--input`, a dropped file).
    measured: Option<measured::Measured>,
    /// The pace the simulation thread was last told (None: not told yet).
    sent_pace: Option<Option<f64>>,
    /// Background threads that failed (their banners), until Reset restarts them.
    failures: Vec<ThreadFailure>,
    /// Makes the repaint callback a fresh thread gets.
    notify: Box<dyn Fn() -> Box<dyn Fn() + Send>>,
}

impl Explorer {
    /// Starts the simulation thread (paused unless `autorun`) on `settings`; falls back to
    /// the defaults, with the error shown, if they do not make a run. `repaint` is called
    /// whenever the background threads have something new.
    pub fn new(
        settings: Settings,
        autorun: bool,
        repaint: impl Fn() + Clone + Send + 'static,
    ) -> std::io::Result<Self> {
        let (setup, applied, error) = match settings.setup() {
            Ok(s) => (s, settings.clone(), None),
            Err(e) => {
                let d = Settings::default();
                (
                    d.setup().expect("the default settings make a run"),
                    d,
                    Some(e.to_string()),
                )
            }
        };
        let history = History::for_run(&applied, &setup);
        let worker = Worker::spawn(setup.clone(), repaint.clone())?;
        let analysis = analysis::AnalysisWorker::spawn(repaint.clone())?;
        let notify: Box<dyn Fn() -> Box<dyn Fn() + Send>> =
            Box::new(move || Box::new(repaint.clone()));
        if autorun {
            worker.send(Command::Run);
        }
        Ok(Self {
            settings: applied.clone(),
            applied,
            error,
            loaded: Loaded::new(setup),
            worker,
            analysis,
            latest_analysis: None,
            spectrogram: spectrogram::Panel::default(),
            spectrogram_stale: false,
            last_analysis_at: None,
            history,
            plot_cache: PlotCache::default(),
            run: 0,
            running: autorun,
            halt: None,
            validity: None,
            max_multiplier: None,
            load_share: None,
            convergence: None,
            help_open: false,
            lesson: None,
            pending_playhead_s: None,
            highlight: None,
            exports: export::Exports::new(DEFAULT_EXPORT_DIR.into()),
            plot_rects: [None; 4],
            playback: Playback::default(),
            hover_s: None,
            view: GearViewOptions::default(),
            live: LiveOptions::default(),
            stats: FrameStats::default(),
            opened: Instant::now(),
            last_frame: None,
            measured: None,
            sent_pace: None,
            failures: Vec::new(),
            notify,
        })
    }

    /// Applies the panel's settings: a new run from t = 0 (running if it was). Nothing
    /// changes if the simulation thread cannot take the reset now; false then, or when
    /// the settings do not make a run (the error shown).
    fn apply(&mut self) -> bool {
        let setup = match self.settings.setup() {
            Ok(setup) => setup,
            Err(e) => {
                self.error = Some(e.to_string());
                return false;
            }
        };
        self.restart_failed_threads(&setup);
        let reset = Command::Reset {
            run: self.run + 1,
            setup: Box::new(setup.clone()),
        };
        if !self.worker.send(reset) {
            self.error = Some("the simulation thread is busy: press Apply & reset again".into());
            return false;
        }
        self.error = None;
        self.run += 1;
        self.history = History::for_run(&self.settings, &setup);
        self.loaded = Loaded::new(setup);
        self.applied = self.settings.clone();
        // A run-up is watched in the Campbell view.
        self.live.spectrogram |= self.applied.run_up;
        self.latest_analysis = None;
        self.halt = None;
        self.validity = None;
        self.max_multiplier = None;
        self.load_share = None;
        self.convergence = None;
        self.playback.time_s = 0.0;
        self.pending_playhead_s = None;
        self.highlight = None;
        if self.running {
            self.worker.send(Command::Run);
        }
        true
    }

    /// Takes what the threads have sent, and notes a thread that failed.
    pub fn pump(&mut self) {
        self.note_failed_threads();
        let pace = self.live.pace_x;
        if self.sent_pace != Some(pace) && self.worker.send(Command::Pace(pace)) {
            self.sent_pace = Some(pace);
        }
        for b in self.worker.receive() {
            if b.run != self.run {
                continue;
            }
            let sensor = self.loaded.gs().sensor.model;
            self.history
                .extend(&b.samples, &b.healthy, &b.poses, sensor);
            self.stats.speed(b.speed_x_real_time);
            if b.validity.is_some() {
                self.validity = b.validity;
            }
            if b.max_multiplier.is_some() {
                self.max_multiplier = b.max_multiplier;
            }
            if b.load_share.is_some() {
                self.load_share = b.load_share;
            }
            if let Some(h) = b.halt {
                if h != Halt::Paused {
                    self.running = false;
                }
                self.halt = Some(h);
            } else if !b.samples.is_empty() {
                self.halt = None;
            }
        }
        if let Some(t) = self.pending_playhead_s
            && self.simulated_s() >= t
        {
            self.seek(t);
            self.pending_playhead_s = None;
        }
        if let Some(o) = self.analysis.poll() {
            self.spectrogram_stale = o.spectrogram.is_some();
            self.latest_analysis = Some(o);
        }
        self.submit_analysis();
    }

    /// Whether the running simulation is judged `invalid` (its forces are then no load
    /// shares: not shown, as `simulate` does not report them).
    fn run_is_invalid(&self) -> bool {
        self.validity
            .as_ref()
            .is_some_and(|v| v.verdict == crate::dynamics::Verdict::Invalid)
    }

    /// Shown instant: the hovered time in a plot, else the playhead.
    fn shown_time_s(&self) -> f64 {
        self.hover_s.unwrap_or(self.playback.time_s)
    }

    /// The scene frame at `t` (nearest pose in the history).
    fn frame_at(&self, t: f64) -> Option<Frame> {
        let pose = self.history.pose_at(t)?;
        Some(self.loaded.scene.frame(
            self.loaded.gs(),
            &self.loaded.mesh,
            pose,
            self.view.exaggeration,
        ))
    }

    /// One mesh period at the run's mean carrier speed (the set speed before there is
    /// one), s: what ← and → step the animation by.
    pub fn mesh_period_s(&self) -> f64 {
        let rpm = self
            .history
            .mean_carrier_rpm(4000)
            .unwrap_or(self.applied.set_speed_rpm);
        1.0 / self.loaded.kinematics(rpm.max(1e-3)).model_mesh_hz
    }

    /// The run's recorded history (tests and scripts).
    pub fn history(&self) -> &History {
        &self.history
    }

    /// The animation's playhead, s.
    pub fn playhead_s(&self) -> f64 {
        self.playback.time_s
    }

    /// Whether the user wants the simulation running.
    pub fn is_running(&self) -> bool {
        self.running
    }

    /// Runs or pauses the simulation (the toolbar's button).
    pub fn set_running(&mut self, on: bool) {
        if self
            .worker
            .send(if on { Command::Run } else { Command::Pause })
        {
            self.running = on;
        }
    }

    /// Shows `m` beside the run (None: closes the record). The settings are fitted to the
    /// record ([`measured::Measured::fit`]: its typical speed, its end as the stop time
    /// when there was none) and the run restarted if that changed them.
    pub fn set_measured(&mut self, m: Option<measured::Measured>) {
        if m.as_ref().is_some_and(|m| m.fit(&mut self.settings)) {
            self.apply();
        }
        self.measured = m;
        self.last_analysis_at = None;
    }

    /// Opens a dropped (or typed) file as the measured record: its own rate, its
    /// `carrier_speed_rpm` column or else the set speed; an error is shown in the panel.
    fn open_dropped(&mut self, path: std::path::PathBuf) {
        let spec = measured::MeasuredSpec::dropped(path, self.applied.set_speed_rpm);
        match measured::Measured::open(&spec) {
            Ok(m) => {
                self.error = None;
                self.set_measured(Some(m));
            }
            Err(e) => self.error = Some(format!("measured record: {e}")),
        }
    }

    /// The pace the simulation is held to, × real time (None: as fast as it goes).
    pub fn pace_x(&self) -> Option<f64> {
        self.live.pace_x
    }

    /// The measured record's name, when one is open.
    pub fn measured_name(&self) -> Option<&str> {
        self.measured.as_ref().map(|m| m.name.as_str())
    }

    /// The settings of the run shown (applied), as the panel last applied them.
    pub fn applied_settings(&self) -> &Settings {
        &self.applied
    }

    /// The error the control panel shows, if any (bad settings, a lesson that did not
    /// load, a busy simulation thread).
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// The options that apply at once (views, spans), as they are now.
    pub fn live_options(&self) -> LiveOptions {
        self.live
    }

    /// The applied set speed of the carrier, rpm.
    pub fn set_speed_rpm(&self) -> f64 {
        self.applied.set_speed_rpm
    }

    /// The newest analysis outcome (tests and scripts).
    pub fn latest_outcome(&self) -> Option<&analysis::Outcome> {
        self.latest_analysis.as_ref()
    }

    /// Lets a test or script move the playhead (paused) to `t`, s.
    pub fn seek(&mut self, t: f64) {
        let span = self.history.pose_span_s();
        self.playback.seek(t, span);
    }

    /// Waits (up to `timeout`) until the run halts, taking batches meanwhile, then for the
    /// analysis in flight; for tests and scripted screenshots.
    pub fn wait_for_halt(&mut self, timeout: std::time::Duration) -> Option<Halt> {
        let start = Instant::now();
        while start.elapsed() < timeout {
            self.pump();
            if matches!(self.halt, Some(Halt::Finished | Halt::Failed(_))) {
                // One fresh analysis of the final window.
                self.last_analysis_at = None;
                while start.elapsed() < timeout {
                    if let Some(o) = self.analysis.wait(std::time::Duration::from_millis(20)) {
                        self.latest_analysis = Some(o);
                    }
                    self.submit_analysis();
                    if self.latest_analysis.is_some() && !self.analysis.busy() {
                        break;
                    }
                }
                return self.halt.clone();
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        self.halt.clone()
    }

    /// The options that apply at once (analysis spans, overlay), e.g. for a script.
    pub fn live_options_mut(&mut self) -> &mut LiveOptions {
        &mut self.live
    }

    /// Draws only the four plots, `height` points tall (snapshot tests).
    pub fn plots_ui(&mut self, ui: &mut egui::Ui, height: f32) {
        self.plots(ui, height);
    }

    /// How many times a time-plot series was decimated (the rest came from the cache).
    pub fn plot_decimations(&self) -> u64 {
        self.plot_cache.decimations()
    }

    /// The session's frame statistics.
    pub fn stats(&self) -> &FrameStats {
        &self.stats
    }

    /// Newest simulated time, s.
    pub fn simulated_s(&self) -> f64 {
        self.history.span_s().map_or(0.0, |s| s.1)
    }

    /// Draws one frame into `ui`.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let start = Instant::now();
        let cpu0 = stats::thread_cpu_s();
        let wall_dt = self
            .last_frame
            .map_or(0.0, |t| t.elapsed().as_secs_f64())
            .min(0.1);
        self.last_frame = Some(start);
        self.pump();
        let dropped: Vec<std::path::PathBuf> = ui.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        if let Some(path) = dropped.into_iter().next() {
            self.open_dropped(path);
        }
        let span = self.history.pose_span_s();
        for s in keys::pressed(ui.ctx()) {
            self.shortcut(s, span);
        }
        self.playback.advance(wall_dt, span);
        self.toolbar(ui, span);
        if let Some(p) = &self.lesson
            && let Some(a) = lesson_panel::show(ui, p)
        {
            self.lesson_action(a);
        }
        if !self.failures.is_empty() {
            egui::Panel::top("thread failures").show(ui, |ui| {
                failure::banners(ui, &self.failures);
            });
        }
        facts::validity_banner(ui, self.validity.as_ref());
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(270.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui));
            });
        egui::CentralPanel::default().show(ui, |ui| self.central(ui, span));
        keys::help_window(ui.ctx(), &mut self.help_open);
        // Only a playhead that moves by itself needs the next frame at once; new batches
        // and analyses (and the threads' failures) ask for one through `notify`, input
        // through egui: live and paused, or following the newest sample, nothing is drawn
        // while nothing changes.
        if self.playback.playing && !self.playback.live {
            ui.ctx().request_repaint();
        }
        // Thread CPU time where the platform has it, else wall time.
        let cpu_ms = match (cpu0, stats::thread_cpu_s()) {
            (Some(a), Some(b)) => (b - a) * 1e3,
            _ => start.elapsed().as_secs_f64() * 1e3,
        };
        self.stats.frame(
            cpu_ms,
            start.elapsed().as_secs_f64() * 1e3,
            (start - self.opened).as_secs_f64(),
        );
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        if let Some(e) = &self.error {
            ui.colored_label(egui::Color32::from_rgb(255, 110, 110), e);
        }
        let gs = self.loaded.gs();
        let facts = GearSetFacts {
            planets: gs.planet_count(),
            planet_teeth: gs.teeth.planet,
            damping: (gs.damping.alpha_per_s, gs.damping.beta_s),
        };
        let dirty = run_settings_differ(&self.settings, &self.applied);
        let about = self.measured.as_ref().map(|m| {
            format!(
                "{}: {:.2} s at {:.0} Hz, carrier angle from {}, typical {:.2} rpm",
                m.name,
                m.duration_s(),
                m.fs_hz,
                m.angle_from,
                m.typical_rpm()
            )
        });
        let action = controls::show(
            ui,
            &mut self.settings,
            &mut self.live,
            &mut self.view,
            facts,
            dirty,
            about.as_deref(),
        );
        if action.apply {
            self.apply();
        }
        if action.close_measured {
            self.set_measured(None);
        }
        if let Some(path) = action.open_measured {
            self.open_dropped(path.into());
        }
        ui.separator();
        facts::frequency_help(ui, &self.loaded.kinematics(self.applied.set_speed_rpm));
        facts::stability_row(ui, self.max_multiplier.as_ref());
        let gs = self.loaded.gs();
        if gs.has_realism() {
            facts::load_share_row(ui, self.load_share.as_ref(), self.run_is_invalid());
        }
        let status = self
            .convergence
            .as_mut()
            .map(convergence_check::Check::status);
        if convergence_check::row(ui, status.as_ref()) {
            self.check_convergence();
        }
    }

    /// Starts the applied run's convergence check (the facts panel's button), or says
    /// why it could not start.
    pub fn check_convergence(&mut self) {
        match convergence_check::Check::spawn(&self.loaded.setup, (self.notify)()) {
            Ok(c) => self.convergence = Some(c),
            Err(e) => self.error = Some(format!("cannot start the convergence check: {e}")),
        }
    }

    /// Does what a key asked for (`span`: the history's poses, s).
    pub fn shortcut(&mut self, s: keys::Shortcut, span: (f64, f64)) {
        use keys::Shortcut;
        match s {
            Shortcut::RunPause => self.set_running(!self.running),
            Shortcut::MeshBack => self.playback.step(self.mesh_period_s(), -1.0, span),
            Shortcut::MeshForward => self.playback.step(self.mesh_period_s(), 1.0, span),
            Shortcut::Start => self.playback.seek(span.0, span),
            Shortcut::Fit => self.view.view = None,
            Shortcut::Help => self.help_open = !self.help_open,
            Shortcut::NextStep => {
                self.next_step();
            }
        }
    }

    /// Opens (or closes) the Help window: the first steps and the keys.
    pub fn set_help(&mut self, open: bool) {
        self.help_open = open;
    }

    /// Whether the Help window is open.
    pub fn help_is_open(&self) -> bool {
        self.help_open
    }

    /// The convergence check's status (None: not asked for since the run was applied).
    pub fn convergence_status(&mut self) -> Option<convergence_check::Status> {
        self.convergence
            .as_mut()
            .map(convergence_check::Check::status)
    }

    fn toolbar(&mut self, ui: &mut egui::Ui, span: (f64, f64)) {
        egui::Panel::top("toolbar").show(ui, |ui| {
            ui.horizontal_wrapped(|ui| {
                let label = if self.running {
                    "Pause simulation"
                } else {
                    "Run simulation"
                };
                if ui
                    .button(label)
                    .on_hover_text("Start or pause the Newmark stepper (background thread).")
                    .clicked()
                {
                    let on = !self.running;
                    self.set_running(on);
                }
                if ui
                    .button("Reset")
                    .on_hover_text("Apply the settings and start again from t = 0.")
                    .clicked()
                {
                    self.apply();
                }
                if ui
                    .button("Help")
                    .on_hover_text("The first steps and the keys (H).")
                    .clicked()
                {
                    self.help_open = !self.help_open;
                }
                if let Some(a) = lesson_panel::menu(ui) {
                    self.lesson_action(a);
                }
                if let Some(r) = export::menu(ui, self.exports.dir()) {
                    self.export(ui.ctx(), r);
                }
                ui.separator();
                let tm = self.mesh_period_s();
                if ui
                    .button("< mesh")
                    .on_hover_text("Back one mesh period (paused).")
                    .clicked()
                {
                    self.playback.step(tm, -1.0, span);
                }
                let play = if self.playback.playing {
                    "Pause animation"
                } else {
                    "Play animation"
                };
                if ui.button(play).clicked() {
                    self.playback.playing = !self.playback.playing;
                    self.playback.live = false;
                }
                if ui
                    .button("mesh >")
                    .on_hover_text("Forward one mesh period (paused).")
                    .clicked()
                {
                    self.playback.step(tm, 1.0, span);
                }
                ui.checkbox(&mut self.playback.live, "live")
                    .on_hover_text("Show the newest simulated instant.");
                ui.add(
                    egui::Slider::new(
                        &mut self.playback.speed,
                        playback::SLOWEST..=playback::FASTEST,
                    )
                    .logarithmic(true)
                    .text("× real time"),
                )
                .on_hover_text("Playback speed of the animation (slow motion).");
                ui.separator();
                let sim = self.simulated_s();
                let status = match &self.halt {
                    Some(Halt::Finished) => "finished".to_string(),
                    Some(Halt::Failed(e)) => format!("stopped: {e}"),
                    Some(Halt::Paused) | None if !self.running => "paused".to_string(),
                    _ => format!("{:.2}× real time", self.stats.sim_speed_x),
                };
                ui.monospace(format!(
                    "shown t = {:.6} s · simulated {sim:.3} s · {status}",
                    self.shown_time_s()
                ));
                match self.exports.last() {
                    Some(Ok(s)) => {
                        let note = s.note.as_ref().map_or(String::new(), |n| format!(" ({n})"));
                        ui.label(format!("saved {}{note}", s.path.display()));
                    }
                    Some(Err(e)) => {
                        ui.colored_label(
                            egui::Color32::from_rgb(255, 110, 110),
                            format!("export: {e}"),
                        );
                    }
                    None => {}
                }
            });
        });
    }

    fn central(&mut self, ui: &mut egui::Ui, span: (f64, f64)) {
        let avail = ui.available_size();
        let gear_side = (avail.x * 0.45).min(avail.y - 150.0).max(200.0);
        ui.horizontal_top(|ui| {
            ui.vertical(|ui| {
                ui.set_width(gear_side);
                self.gear_pane(ui, gear_side, span);
            });
            ui.vertical(|ui| {
                if self.live.tsa {
                    // Six plots do not fit a laptop's height at a readable size: scroll.
                    egui::ScrollArea::vertical()
                        .id_salt("plots")
                        .show(ui, |ui| self.plots(ui, avail.y));
                } else {
                    self.plots(ui, avail.y);
                }
            });
        });
        if self.live.debug_overlay {
            let r = self.stats.rolling();
            egui::Area::new(egui::Id::unique("frame overlay"))
                .anchor(egui::Align2::RIGHT_BOTTOM, [-8.0, -8.0])
                .show(ui.ctx(), |ui| {
                    egui::Frame::popup(ui.style()).show(ui, |ui| {
                        ui.monospace(format!(
                            "UI CPU/frame: {:.2} ms mean, {:.2} p95, {:.2} max ({} frames)\nframes/s: {:.1} mean, {:.1} p5\nanalysis: {}\nhistory: {} samples, {} poses, {} decimations",
                            r.cpu_ms_mean,
                            r.cpu_ms_p95,
                            r.cpu_ms_max,
                            r.frames,
                            r.fps_mean,
                            r.fps_p5,
                            self.latest_analysis.as_ref().map_or("—".into(), |o| format!("{:.1} ms per window", o.took_s * 1e3)),
                            self.history.times_s.len(),
                            self.history.poses.len(),
                            self.plot_cache.decimations(),
                        ));
                    });
                });
        }
    }

    fn gear_pane(&mut self, ui: &mut egui::Ui, side: f32, span: (f64, f64)) {
        let t = self.shown_time_s();
        match self.frame_at(t) {
            Some(frame) => {
                let input = gear_view::GearViewInput {
                    scene: &self.loaded.scene,
                    frame: &frame,
                    faults: self.loaded.faults.clone(),
                    caption: format!("t = {t:.6} s"),
                    sensor: self.loaded.sensor_mark,
                    load_share: self
                        .load_share
                        .as_ref()
                        .filter(|_| !self.run_is_invalid())
                        .map(|l| l.load_share.clone()),
                };
                gear_view::show(ui, &mut self.view, &input, egui::vec2(side, side));
            }
            None => {
                ui.allocate_ui(egui::vec2(side, side), |ui| ui.label("No state yet."));
            }
        }
        let (t0, t1) = span;
        let mut scrub = self.playback.time_s;
        let r = ui.add(
            // Shown in 5 decimals by a formatter: `fixed_decimals` rounds the value itself
            // every frame, which moved a playhead stepped by a mesh period to the
            // nearest 10 µs.
            egui::Slider::new(&mut scrub, t0..=t1.max(t0 + 1e-9))
                .text("t (s)")
                .custom_formatter(|v, _| format!("{v:.5}")),
        );
        if r.changed() {
            self.playback.seek(scrub, span);
        }
        r.on_hover_text("Scrub through the recorded history.");
        ui.label(
            "Teeth in contact are lit: bright amber carries the whole mesh, dark slate carries none (the lost arc of a broken tooth). Red: faulted teeth (a break truncated, a crack as a line from the root, a spall as a notch).",
        );
    }
}

/// Whether the settings that define a run differ (analysis-only changes apply live).
fn run_settings_differ(a: &Settings, b: &Settings) -> bool {
    let strip = |s: &Settings| Settings {
        band_hz: None,
        analysis_window_s: 0.0,
        ..s.clone()
    };
    strip(a) != strip(b)
}
