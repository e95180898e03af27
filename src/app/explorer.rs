//! The explorer: it owns the [`State`] the views show, the tiles they sit in and the
//! threads that compute, and each frame takes the threads' news, draws the views and
//! does what they asked for ([`Request`]s).

use std::time::Instant;

use super::{
    control_panel, export, export_preset, facts, failure, keys, lesson, lesson_panel, measured,
    panes, plot_data, stats, toolbar,
};

use super::failure::Thread;
use super::layout::Layout;
use super::live::LiveOptions;
use super::pane::{LayoutChange, Pane};
use super::panes::Caches;
use super::playback::Playback;
use super::request::{Request, Requests};
use super::settings::Settings;
use super::state::State;
use super::threads::Threads;
use super::worker::Halt;

/// The explorer: the [`State`] the views show, the tiles they sit in, the threads that
/// compute; [`Explorer::ui`] draws one frame.
pub struct Explorer {
    state: State,
    layout: Layout,
    caches: Caches,
    threads: Threads,
    /// When the explorer was made: frame start times are counted from it.
    opened: Instant,
    last_frame: Option<Instant>,
    /// Where each exportable plot was drawn last frame (points), in
    /// [`export::PlotId::ALL`]'s order.
    plot_rects: [Option<egui::Rect>; 4],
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
            Ok(s) => (s, settings, None),
            Err(e) => {
                let d = Settings::default();
                (
                    d.setup().expect("the default settings make a run"),
                    d,
                    Some(e.to_string()),
                )
            }
        };
        Ok(Self {
            threads: Threads::spawn(setup.clone(), autorun, repaint)?,
            state: State::new(applied, setup, error, autorun),
            layout: Layout::default(),
            caches: Caches::default(),
            opened: Instant::now(),
            last_frame: None,
            plot_rects: [None; 4],
        })
    }

    /// What the views show: settings, history, outcomes, lesson, options (read-only;
    /// tests and scripts).
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Applies the panel's settings: a new run from t = 0 (running if it was); false,
    /// with the error shown, when it could not.
    fn apply(&mut self) -> bool {
        self.threads.apply(&mut self.state)
    }

    /// Takes what the threads have sent, and notes a thread that failed.
    pub fn pump(&mut self) {
        if let Some(stale) = self.threads.pump(&mut self.state) {
            self.caches.spectrogram.stale = stale;
        }
    }

    /// Draws one frame into `ui`: the threads' news taken, the views drawn, then what
    /// they asked for done.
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
        for k in keys::pressed(ui.ctx(), self.layout.enlarged().is_some()) {
            self.shortcut(k);
        }
        let span = self.state.history.pose_span_s();
        self.state.playback.advance(wall_dt, span);
        self.layout.sync(&self.state.live);
        let asked = self.views(ui);
        self.state.hover_s = None;
        // Exports asked for this frame cut out where the plots were drawn last frame.
        let mut drawn = [None; 4];
        for r in asked {
            self.handle(ui.ctx(), r, &mut drawn);
        }
        self.plot_rects = drawn;
        // Only a playhead that moves by itself needs the next frame at once; new batches
        // and analyses (and the threads' failures) ask for one through `notify`, input
        // through egui: live and paused, or following the newest sample, nothing is drawn
        // while nothing changes.
        if self.state.playback.playing && !self.state.playback.live {
            ui.ctx().request_repaint();
        }
        // Thread CPU time where the platform has it, else wall time.
        let cpu_ms = match (cpu0, stats::thread_cpu_s()) {
            (Some(a), Some(b)) => (b - a) * 1e3,
            _ => start.elapsed().as_secs_f64() * 1e3,
        };
        self.state.stats.frame(
            cpu_ms,
            start.elapsed().as_secs_f64() * 1e3,
            (start - self.opened).as_secs_f64(),
        );
    }

    /// Every view of the frame, in drawing order, and what they asked for.
    fn views(&mut self, ui: &mut egui::Ui) -> Requests {
        let state = &self.state;
        let mut asked = toolbar::show(ui, state, &self.layout);
        if let Some(p) = &state.lesson
            && let Some(a) = lesson_panel::show(ui, p)
        {
            asked.push(Request::Lesson(a));
        }
        if !state.failures.is_empty() {
            egui::Panel::top("thread failures").show(ui, |ui| {
                failure::banners(ui, &state.failures);
            });
        }
        facts::validity_banner(ui, state.validity.as_ref());
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(270.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .show(ui, |ui| asked.extend(control_panel::show(ui, state)));
            });
        egui::CentralPanel::default().show(ui, |ui| {
            asked.extend(self.layout.show(ui, state, &mut self.caches));
        });
        if state.live.debug_overlay {
            control_panel::frame_overlay(ui.ctx(), state, self.caches.plots.decimations());
        }
        let mut help = state.help_open;
        keys::help_window(ui.ctx(), &mut help);
        if help != state.help_open {
            asked.push(Request::Help(help));
        }
        asked
    }

    /// Does what a view asked for; where a plot was drawn goes into `drawn` (this
    /// frame's, for the next frame's exports).
    fn handle(&mut self, ctx: &egui::Context, r: Request, drawn: &mut [Option<egui::Rect>; 4]) {
        let span = self.state.history.pose_span_s();
        let s = &mut self.state;
        match r {
            Request::Settings(new) => s.settings = *new,
            Request::Live(live) => s.live = live,
            Request::GearView(v) => s.view = v,
            Request::Playback(p) => s.playback = p,
            Request::Apply => {
                self.apply();
            }
            Request::Running(on) => self.set_running(on),
            Request::Seek(t) => s.playback.seek(t, span),
            Request::Hover(t) => s.hover_s = Some(t),
            Request::OpenMeasured(path) => self.open_dropped(path),
            Request::CloseMeasured => self.set_measured(None),
            Request::CheckConvergence => self.check_convergence(),
            Request::Help(open) => s.help_open = open,
            Request::Lesson(a) => self.lesson_action(a),
            Request::Export(e) => self.export(ctx, e),
            Request::PlotDrawn(p, rect) => drawn[p as usize] = Some(rect),
            Request::Layout(change) => self.change_layout(ctx, change),
        }
    }

    /// Does a change of the tiles (and of the flags of the views computed only while
    /// shown); *Reset layout* also forgets the control panel's sections and width.
    pub fn change_layout(&mut self, ctx: &egui::Context, change: LayoutChange) {
        match change.live_flag() {
            Some((Pane::Spectrogram, on)) => self.state.live.spectrogram = on,
            Some((Pane::Tsa, on)) => self.state.live.tsa = on,
            _ => {}
        }
        if change == LayoutChange::Reset {
            let live = LiveOptions::default();
            (self.state.live.spectrogram, self.state.live.tsa) = (live.spectrogram, live.tsa);
            // The window's choice of plot backgrounds is kept there too.
            let backgrounds = super::plots::backgrounds(ctx);
            ctx.memory_mut(|m| {
                m.data.clear();
                m.reset_areas();
            });
            super::plots::set_backgrounds(ctx, backgrounds);
        }
        self.layout.apply(change);
        self.layout.sync(&self.state.live);
    }

    /// The tiles as they are now.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Replaces the tiles (a layout saved by an earlier session).
    pub fn set_layout(&mut self, layout: Layout) {
        self.layout = layout;
        self.layout.sync(&self.state.live);
    }

    /// Does what a key asked for.
    pub fn shortcut(&mut self, k: keys::Shortcut) {
        use keys::Shortcut;
        let span = self.state.history.pose_span_s();
        let tm = self.state.mesh_period_s();
        let p = &mut self.state.playback;
        match k {
            Shortcut::RunPause => self.set_running(!self.state.running),
            Shortcut::MeshBack => p.step(tm, -1.0, span),
            Shortcut::MeshForward => p.step(tm, 1.0, span),
            Shortcut::Start => p.seek(span.0, span),
            Shortcut::Fit => self.state.view.view = None,
            Shortcut::Help => self.state.help_open = !self.state.help_open,
            Shortcut::NextStep => {
                self.next_step();
            }
            Shortcut::Restore => self.layout.apply(LayoutChange::Restore),
        }
    }

    /// Opens a dropped (or typed) file as the measured record: its own rate, its
    /// `carrier_speed_rpm` column or else the set speed; an error is shown in the panel.
    fn open_dropped(&mut self, path: std::path::PathBuf) {
        let spec = measured::MeasuredSpec::dropped(path, self.state.applied.set_speed_rpm);
        match measured::Measured::open(&spec) {
            Ok(m) => {
                self.state.error = None;
                self.set_measured(Some(m));
            }
            Err(e) => self.state.error = Some(format!("measured record: {e}")),
        }
    }

    /// Shows `m` beside the run (None: closes the record). The settings are fitted to the
    /// record ([`measured::Measured::fit`]: its typical speed, its end as the stop time
    /// when there was none) and the run restarted if that changed them.
    pub fn set_measured(&mut self, m: Option<measured::Measured>) {
        if m.as_ref().is_some_and(|m| m.fit(&mut self.state.settings)) {
            self.apply();
        }
        self.state.measured = m;
        self.threads.analyse_soon();
    }

    /// Runs or pauses the simulation (the toolbar's button).
    pub fn set_running(&mut self, on: bool) {
        self.threads.set_running(&mut self.state, on);
    }

    /// Starts the applied run's convergence check (the facts panel's button), or says
    /// why it could not start.
    pub fn check_convergence(&mut self) {
        self.threads.check_convergence(&mut self.state);
    }

    /// Lets a test or script move the playhead (paused) to `t`, s.
    pub fn seek(&mut self, t: f64) {
        self.state.seek(t);
    }

    /// Waits (up to `timeout`) until the run halts, taking batches meanwhile, then for the
    /// analysis in flight; for tests and scripted screenshots.
    pub fn wait_for_halt(&mut self, timeout: std::time::Duration) -> Option<Halt> {
        if self.threads.wait_for_halt(&mut self.state, timeout) {
            self.caches.spectrogram.stale = true;
        }
        self.state.halt.clone()
    }

    /// Draws only the plots of the default layout's stack, `height` points tall, one
    /// under another (snapshot tests).
    pub fn plots_ui(&mut self, ui: &mut egui::Ui, height: f32) {
        self.layout.sync(&self.state.live);
        let shown: Vec<Pane> = Pane::ALL
            .into_iter()
            .filter(|&p| p != Pane::Gear && self.layout.is_open(p))
            .collect();
        // As the default layout's column: the TSA's two plots get twice the height.
        let weight = |p: Pane| if p == Pane::Tsa { 2.0 } else { 1.0 };
        let total: f32 = shown.iter().map(|&p| weight(p)).sum();
        for p in shown {
            let size = egui::vec2(ui.available_width(), height * weight(p) / total.max(1.0));
            let asked = ui
                .allocate_ui(size, |ui| {
                    ui.set_min_size(size);
                    panes::show(p, ui, &self.state, &mut self.caches)
                })
                .inner;
            for r in asked {
                if let Request::PlotDrawn(id, rect) = r {
                    self.plot_rects[id as usize] = Some(rect);
                }
            }
        }
    }

    /// Opens (or closes) the Help window: the first steps and the keys.
    pub fn set_help(&mut self, open: bool) {
        self.state.help_open = open;
    }

    /// Makes a background thread panic with `message`: the failure path (a test-only
    /// command; nothing in the window calls it).
    pub fn inject_panic(&mut self, thread: Thread, message: &str) {
        self.threads.inject_panic(thread, message);
    }

    /// Reset: the panel's settings applied, from t = 0, on fresh threads where one failed.
    pub fn reset(&mut self) {
        self.apply();
    }

    /// The options that apply at once (analysis spans, overlay), e.g. for a script.
    pub fn live_options_mut(&mut self) -> &mut LiveOptions {
        &mut self.state.live
    }

    /// Writes the *Export* menu's files into `dir` from now on.
    pub fn set_export_dir(&mut self, dir: std::path::PathBuf) {
        self.state.exports = export::Exports::new(dir);
    }

    /// The newest export's outcome: the path written, or why nothing was.
    pub fn export_outcome(&mut self) -> Option<export::Outcome> {
        self.state.exports.last().cloned()
    }

    /// Does what the *Export* menu asked for (a PNG is written once the renderer has
    /// taken the window's screenshot, a frame later).
    pub fn export(&mut self, ctx: &egui::Context, r: export::Request) {
        use export::Request;
        let exports = &mut self.state.exports;
        match r {
            Request::WindowPng => exports.png(ctx, "window", None),
            Request::PlotPng(p) => match self.plot_rects[p as usize] {
                Some(rect) => exports.png(ctx, p.name(), Some(rect)),
                None => exports.failed(format!("the {} plot is not shown", p.name())),
            },
            Request::PlotCsv(p) => match plot_data::table(&self.state, p) {
                Ok((t, note)) => self.state.exports.csv(p.name(), &t, note),
                Err(e) => self.state.exports.failed(e),
            },
            Request::Preset => match export_preset::preset_toml(&self.state.applied) {
                Ok((name, text)) => exports.text(&name, "toml", &text),
                Err(e) => exports.failed(e),
            },
        }
    }

    /// How many times a time-plot series was decimated (the rest came from the cache).
    pub fn plot_decimations(&self) -> u64 {
        self.caches.plots.decimations()
    }

    /// Opens `lesson` at `step` (0-based, clamped to its steps) and applies that step.
    pub fn open_lesson(&mut self, lesson: lesson::Lesson, step: usize) {
        let step = step.min(lesson.steps.len() - 1);
        self.state.lesson = Some(lesson::Progress { lesson, step: 0 });
        self.go_to_step(step);
    }

    /// Applies the open lesson's step `k` (0-based): its settings as a new run (running),
    /// its views, its playhead once reached and its highlight. False, with the error
    /// shown, when there is no such step or the run could not be reset now.
    pub fn go_to_step(&mut self, k: usize) -> bool {
        let s = &mut self.state;
        let Some(step) = s
            .lesson
            .as_ref()
            .and_then(|p| p.lesson.steps.get(k))
            .cloned()
        else {
            return false;
        };
        let before = (
            std::mem::replace(&mut s.settings, step.settings.clone()),
            s.running,
        );
        s.running = true;
        if !self.apply() {
            (self.state.settings, self.state.running) = before;
            return false;
        }
        let s = &mut self.state;
        s.live = step.view.live(s.live);
        s.live.spectrogram |= s.applied.run_up;
        s.playback = Playback {
            speed: s.playback.speed,
            ..Playback::default()
        };
        s.pending_playhead_s = step.view.playhead_s;
        s.highlight = step.highlight;
        // The step's enlarged view, or the tiles (a step looks the same whatever came
        // before it).
        self.layout.apply(match step.view.enlarge {
            Some(p) => LayoutChange::Enlarge(p),
            None => LayoutChange::Restore,
        });
        let s = &mut self.state;
        if let Some(p) = s.lesson.as_mut() {
            p.step = k;
        }
        self.layout.sync(&self.state.live);
        true
    }

    /// Closes the lesson (the run and the views stay as they are).
    pub fn close_lesson(&mut self) {
        let s = &mut self.state;
        s.lesson = None;
        s.highlight = None;
        s.pending_playhead_s = None;
    }

    /// Does what the lesson panel or the toolbar's menu asked for.
    fn lesson_action(&mut self, a: lesson_panel::Action) {
        let step = self.state.lesson.as_ref().map_or(0, |p| p.step);
        match a {
            lesson_panel::Action::Previous => {
                self.go_to_step(step.saturating_sub(1));
            }
            lesson_panel::Action::Next => {
                self.next_step();
            }
            lesson_panel::Action::Restart => {
                self.go_to_step(0);
            }
            lesson_panel::Action::Close => self.close_lesson(),
            lesson_panel::Action::Open(name) => match lesson::Lesson::load(&name) {
                Ok(l) => self.open_lesson(l, 0),
                Err(e) => self.state.error = Some(e.to_string()),
            },
        }
    }

    /// The open lesson's next step (the L key, the panel's Next); false at the last.
    pub fn next_step(&mut self) -> bool {
        match &self.state.lesson {
            Some(p) if p.has_next() => self.go_to_step(p.step + 1),
            _ => false,
        }
    }
}
