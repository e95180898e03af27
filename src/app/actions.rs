//! What the menus, the lesson panel and the keys ask of the explorer beyond a run's
//! controls: a lesson's steps (each a new run with its views) and the *Export* menu's
//! files. Methods of [`Explorer`], which owns the state they change.

use super::{Explorer, Playback, export, export_preset, lesson, lesson_panel, plot_data};

impl Explorer {
    /// Opens `lesson` at `step` (0-based, clamped to its steps) and applies that step.
    pub fn open_lesson(&mut self, lesson: lesson::Lesson, step: usize) {
        let step = step.min(lesson.steps.len() - 1);
        self.lesson = Some(lesson::Progress { lesson, step: 0 });
        self.go_to_step(step);
    }

    /// Applies the open lesson's step `k` (0-based): its settings as a new run (running),
    /// its views, its playhead once reached and its highlight. False, with the error
    /// shown, when there is no such step or the run could not be reset now.
    pub fn go_to_step(&mut self, k: usize) -> bool {
        let Some(step) = self
            .lesson
            .as_ref()
            .and_then(|p| p.lesson.steps.get(k))
            .cloned()
        else {
            return false;
        };
        let before = (
            std::mem::replace(&mut self.settings, step.settings.clone()),
            self.running,
        );
        self.running = true;
        if !self.apply() {
            (self.settings, self.running) = before;
            return false;
        }
        self.live = step.view.live(self.live);
        self.live.spectrogram |= self.applied.run_up;
        self.playback = Playback {
            speed: self.playback.speed,
            ..Playback::default()
        };
        self.pending_playhead_s = step.view.playhead_s;
        self.highlight = step.highlight;
        if let Some(p) = self.lesson.as_mut() {
            p.step = k;
        }
        true
    }

    /// The lesson open and its step (tests and the panel).
    pub fn lesson(&self) -> Option<&lesson::Progress> {
        self.lesson.as_ref()
    }

    /// Closes the lesson (the run and the views stay as they are).
    pub fn close_lesson(&mut self) {
        self.lesson = None;
        self.highlight = None;
        self.pending_playhead_s = None;
    }

    /// The highlighted frequency of the lesson's step, when it has one.
    pub fn highlight(&self) -> Option<&crate::signal::Cursor> {
        self.highlight.as_ref()
    }

    /// Does what the lesson panel or the toolbar's menu asked for.
    pub(super) fn lesson_action(&mut self, a: lesson_panel::Action) {
        let step = self.lesson.as_ref().map_or(0, |p| p.step);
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
                Err(e) => self.error = Some(e.to_string()),
            },
        }
    }

    /// Writes the *Export* menu's files into `dir` from now on.
    pub fn set_export_dir(&mut self, dir: std::path::PathBuf) {
        self.exports = export::Exports::new(dir);
    }

    /// The newest export's outcome: the path written, or why nothing was.
    pub fn export_outcome(&mut self) -> Option<export::Outcome> {
        self.exports.last().cloned()
    }

    /// Does what the *Export* menu asked for (a PNG is written once the renderer has
    /// taken the window's screenshot, a frame later).
    pub fn export(&mut self, ctx: &egui::Context, r: export::Request) {
        use export::Request;
        match r {
            Request::WindowPng => self.exports.png(ctx, "window", None),
            Request::PlotPng(p) => match self.plot_rects[p as usize] {
                Some(rect) => self.exports.png(ctx, p.name(), Some(rect)),
                None => self
                    .exports
                    .failed(format!("the {} plot is not shown", p.name())),
            },
            Request::PlotCsv(p) => match self.plot_table(p) {
                Ok((t, note)) => self.exports.csv(p.name(), &t, note),
                Err(e) => self.exports.failed(e),
            },
            Request::Preset => match export_preset::preset_toml(&self.applied) {
                Ok((name, text)) => self.exports.text(&name, "toml", &text),
                Err(e) => self.exports.failed(e),
            },
        }
    }

    /// The time plots' window, s: the newest span while live, else centred on the playhead.
    pub(super) fn time_window(&self) -> (f64, f64) {
        let span = self.live.time_span_s;
        if self.playback.live {
            let newest = self.simulated_s();
            (newest - span, newest)
        } else {
            let centre = self.playback.time_s;
            (centre - span / 2.0, centre + span / 2.0)
        }
    }

    /// What plot `p` shows, as a table, and what it leaves out.
    fn plot_table(&self, p: export::PlotId) -> Result<(export::Table, Option<String>), String> {
        use export::PlotId;
        let window = self.time_window();
        let (pick, span): (fn(&crate::signal::Analysis) -> &crate::signal::Spectrum, _) = match p {
            PlotId::Stiffness => return Ok((plot_data::stiffness(&self.history, window), None)),
            PlotId::Waveform => return Ok((plot_data::waveform(&self.history, window), None)),
            PlotId::Spectrum => (
                |a| &a.spectrum,
                (self.live.spectrum_min_hz, self.live.spectrum_max_hz),
            ),
            PlotId::Envelope => (|a| &a.envelope, (0.0, self.live.envelope_max_hz)),
        };
        let o = self.latest_analysis.as_ref().ok_or(
            "no spectrum yet: the analysis starts once a tenth of its window is simulated",
        )?;
        let shown = o
            .hz_traces(self.live.residual)
            .map_err(|e| format!("analysis: {e}"))?;
        let main = if shown.residual {
            "residual_amplitude_m_per_s2"
        } else {
            "amplitude_m_per_s2"
        };
        let mut traces = vec![(main, pick(shown.main))];
        traces.extend(
            shown
                .healthy
                .map(|a| ("healthy_amplitude_m_per_s2", pick(a))),
        );
        traces.extend(
            shown
                .measured
                .map(|a| ("measured_amplitude_m_per_s2", pick(a))),
        );
        let (table, left) = plot_data::spectra(&traces, span);
        let note = (!left.is_empty()).then(|| {
            format!(
                "{} left out: its bins differ from the run's (another rate or window)",
                left.join(", ")
            )
        });
        Ok((table, note))
    }

    /// The open lesson's next step (the L key, the panel's Next); false at the last.
    pub fn next_step(&mut self) -> bool {
        match &self.lesson {
            Some(p) if p.has_next() => self.go_to_step(p.step + 1),
            _ => false,
        }
    }
}
