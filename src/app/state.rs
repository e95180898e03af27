//! The explorer's state, owned in one place: the settings (the panel's draft and the
//! applied run), the loaded gear set, the history, the newest analysis, the lesson, the
//! live options and the playback. The views read it ([`super::panes`], the toolbar, the
//! control panel) and return what the user asked for ([`super::request::Request`]); only
//! [`super::Explorer`] changes it.

use std::sync::Arc;

use super::analysis::Outcome;
use super::convergence_check::Status;
use super::export::Exports;
use super::failure::ThreadFailure;
use super::gear_view::{self, GearViewOptions};
use super::history::History;
use super::lesson::Progress;
use super::live::LiveOptions;
use super::measured::Measured;
use super::playback::Playback;
use super::settings::{RunSetup, Settings};
use super::stats::FrameStats;
use super::worker::Halt;
use crate::dynamics::Validity;
use crate::dynamics::load_sharing::LoadShare;
use crate::gearset::{GearSet, Kinematics};
use crate::mesh::MeshModel;
use crate::render::{Frame, Scene};
use crate::signal::Cursor;
use crate::signal::diagnose::DiagnosticsOptions;

/// The loaded run: gear set, its mesh model and tessellated scene.
pub struct Loaded {
    /// What the simulation thread runs.
    pub setup: RunSetup,
    /// The gear set's mesh model (faults applied).
    pub mesh: MeshModel,
    /// The tessellated gears the gear pass draws.
    pub scene: Arc<Scene>,
    /// The faulted teeth's labels.
    pub faults: Vec<gear_view::FaultLabel>,
    /// The housing sensor, drawn where the transfer path has one.
    pub sensor_mark: Option<gear_view::SensorMark>,
    /// What the orders and TSA views compute for this gear set (cursors in orders).
    pub diagnostics: DiagnosticsOptions,
}

impl Loaded {
    /// Loads `setup` (its faults were checked by `RunConfig::validate`).
    pub fn new(setup: RunSetup) -> Self {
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
        let diagnostics = super::diagnostics::options(
            gs,
            &crate::mesh::faults::model_kinematics(gs, &mesh.faults, 60.0),
        );
        Self {
            setup,
            mesh,
            scene,
            faults,
            sensor_mark,
            diagnostics,
        }
    }

    /// The gear set.
    pub fn gs(&self) -> &GearSet {
        &self.setup.gear_set
    }

    /// Kinematics at `rpm` with the model's mesh rate and the central gears' faults (as
    /// the CLI labels simulated runs).
    pub fn kinematics(&self, rpm: f64) -> Kinematics {
        crate::mesh::faults::model_kinematics(self.gs(), &self.mesh.faults, rpm)
    }
}

/// Everything the views show.
pub struct State {
    /// The control panel's settings (not applied until *Apply & reset*).
    pub settings: Settings,
    /// The settings of the run shown.
    pub applied: Settings,
    /// The error the control panel shows.
    pub error: Option<String>,
    /// The applied run, loaded.
    pub loaded: Loaded,
    /// The run's recorded history.
    pub history: History,
    /// The newest analysis outcome.
    pub outcome: Option<Outcome>,
    /// The run's number (batches of older runs are dropped).
    pub run: u64,
    /// The user wants the simulation running.
    pub running: bool,
    /// Why the simulation stopped, if it did.
    pub halt: Option<Halt>,
    /// The running simulation's validity verdict, newest.
    pub validity: Option<Validity>,
    /// The stage's largest Floquet multiplier at the applied speed.
    pub max_multiplier: Option<Result<f64, String>>,
    /// The planets' load shares from 1 s on (a gear set with errors or friction).
    pub load_share: Option<LoadShare>,
    /// The applied run's convergence check, once asked for (a new run drops it).
    pub convergence: Option<Status>,
    /// The Help window (first steps and keys) is open.
    pub help_open: bool,
    /// The lesson open and its step shown.
    pub lesson: Option<Progress>,
    /// Where the lesson's step puts the playhead once the run has reached it, s.
    pub pending_playhead_s: Option<f64>,
    /// The characteristic frequency the lesson's step highlights in the Hz spectra.
    pub highlight: Option<Cursor>,
    /// Where the *Export* menu writes, and its newest outcome.
    pub exports: Exports,
    /// The animation's playhead.
    pub playback: Playback,
    /// The instant hovered in a time plot last frame, s.
    pub hover_s: Option<f64>,
    /// The gear view's pan, zoom and overlays.
    pub view: GearViewOptions,
    /// The options that apply at once.
    pub live: LiveOptions,
    /// The session's frame statistics.
    pub stats: FrameStats,
    /// A measured record shown beside the run (`--input`, a dropped file).
    pub measured: Option<Measured>,
    /// Background threads that failed (their banners), until Reset restarts them.
    pub failures: Vec<ThreadFailure>,
}

impl State {
    /// The state of a fresh explorer on `applied` (its `setup`), with `error` shown.
    pub fn new(applied: Settings, setup: RunSetup, error: Option<String>, running: bool) -> Self {
        Self {
            settings: applied.clone(),
            history: History::for_run(&applied, &setup),
            applied,
            error,
            loaded: Loaded::new(setup),
            outcome: None,
            run: 0,
            running,
            halt: None,
            validity: None,
            max_multiplier: None,
            load_share: None,
            convergence: None,
            help_open: false,
            lesson: None,
            pending_playhead_s: None,
            highlight: None,
            exports: Exports::new(super::export::DEFAULT_EXPORT_DIR.into()),
            playback: Playback::default(),
            hover_s: None,
            view: GearViewOptions::default(),
            live: LiveOptions::default(),
            stats: FrameStats::default(),
            measured: None,
            failures: Vec::new(),
        }
    }

    /// Moves the playhead (paused) to `t`, s, within the history's poses.
    pub fn seek(&mut self, t: f64) {
        let span = self.history.pose_span_s();
        self.playback.seek(t, span);
    }

    /// The measured record's name, when one is open.
    pub fn measured_name(&self) -> Option<&str> {
        self.measured.as_ref().map(|m| m.name.as_str())
    }

    /// Newest simulated time, s.
    pub fn simulated_s(&self) -> f64 {
        self.history.span_s().map_or(0.0, |s| s.1)
    }

    /// Shown instant: the hovered time in a plot, else the playhead.
    pub fn shown_time_s(&self) -> f64 {
        self.hover_s.unwrap_or(self.playback.time_s)
    }

    /// The time plots' window, s: the newest span while live, else centred on the playhead.
    pub fn time_window(&self) -> (f64, f64) {
        let span = self.live.time_span_s;
        if self.playback.live {
            let newest = self.simulated_s();
            (newest - span, newest)
        } else {
            let centre = self.playback.time_s;
            (centre - span / 2.0, centre + span / 2.0)
        }
    }

    /// The run's mean carrier speed over the newest 4000 samples (the set speed before
    /// there are any), rpm.
    pub fn carrier_rpm(&self) -> f64 {
        self.history
            .mean_carrier_rpm(4000)
            .unwrap_or(self.applied.set_speed_rpm)
    }

    /// One mesh period at the run's mean carrier speed, s: what ← and → step by.
    pub fn mesh_period_s(&self) -> f64 {
        1.0 / self
            .loaded
            .kinematics(self.carrier_rpm().max(1e-3))
            .model_mesh_hz
    }

    /// Whether the running simulation is judged `invalid` (its forces are then no load
    /// shares: not shown, as `simulate` does not report them).
    pub fn run_is_invalid(&self) -> bool {
        self.validity
            .as_ref()
            .is_some_and(|v| v.verdict == crate::dynamics::Verdict::Invalid)
    }

    /// Whether the healthy twin is compared (asked for, and a fault to compare).
    pub fn compares_healthy(&self) -> bool {
        self.applied.compare_healthy && !self.loaded.mesh.faults.is_empty()
    }

    /// The run's name in the spectra's captions.
    pub fn run_label(&self) -> &'static str {
        if self.loaded.mesh.faults.is_empty() {
            "run"
        } else {
            "faulty run"
        }
    }

    /// The scene frame at `t` (nearest pose in the history).
    pub fn frame_at(&self, t: f64) -> Option<Frame> {
        let pose = self.history.pose_at(t)?;
        Some(self.loaded.scene.frame(
            self.loaded.gs(),
            &self.loaded.mesh,
            pose,
            self.view.exaggeration,
        ))
    }

    /// Whether the settings that define a run differ from the applied ones
    /// (analysis-only changes apply live).
    pub fn run_settings_dirty(&self) -> bool {
        let strip = |s: &Settings| Settings {
            band_hz: None,
            analysis_window_s: 0.0,
            ..s.clone()
        };
        strip(&self.settings) != strip(&self.applied)
    }
}
