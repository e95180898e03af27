//! The explorer's background threads — the simulation ([`Worker`]), the analysis and a
//! convergence check — and what passes between them and the [`State`]: commands out,
//! batches, outcomes and failures in.

use std::time::{Duration, Instant};

use super::analysis::{AnalysisWorker, Outcome};
use super::convergence_check::Check;
use super::failure::{Thread, ThreadFailure};
use super::history::History;
use super::settings::RunSetup;
use super::state::{Loaded, State};
use super::worker::{Command, Halt, Worker};

/// Wall seconds between sliding-window analyses.
const ANALYSIS_EVERY_S: f64 = 0.25;

/// The threads and what the explorer last told them.
pub struct Threads {
    worker: Worker,
    analysis: AnalysisWorker,
    /// The applied run's convergence check, once asked for (a new run drops it).
    convergence: Option<Check>,
    last_analysis_at: Option<Instant>,
    /// The pace the simulation thread was last told (None: not told yet).
    sent_pace: Option<Option<f64>>,
    /// Makes the repaint callback a fresh thread gets.
    notify: Box<dyn Fn() -> Box<dyn Fn() + Send>>,
}

impl Threads {
    /// Starts the simulation thread on `setup` (running if `run`) and the analysis
    /// thread; `repaint` is called whenever either has something new.
    pub fn spawn(
        setup: RunSetup,
        run: bool,
        repaint: impl Fn() + Clone + Send + 'static,
    ) -> std::io::Result<Self> {
        let worker = Worker::spawn(setup, repaint.clone())?;
        let analysis = AnalysisWorker::spawn(repaint.clone())?;
        if run {
            worker.send(Command::Run);
        }
        Ok(Self {
            worker,
            analysis,
            convergence: None,
            last_analysis_at: None,
            sent_pace: None,
            notify: Box::new(move || Box::new(repaint.clone())),
        })
    }

    /// Starts `s.settings`' run from t = 0 (running if `s.running`), on fresh threads
    /// where one failed. Nothing changes if the simulation thread cannot take the reset
    /// now; false then, or when the settings do not make a run (the error shown).
    pub fn apply(&mut self, s: &mut State) -> bool {
        let setup = match s.settings.setup() {
            Ok(setup) => setup,
            Err(e) => {
                s.error = Some(e.to_string());
                return false;
            }
        };
        self.restart_failed(s, &setup);
        let reset = Command::Reset {
            run: s.run + 1,
            setup: Box::new(setup.clone()),
        };
        if !self.worker.send(reset) {
            s.error = Some("the simulation thread is busy: press Apply & reset again".into());
            return false;
        }
        s.error = None;
        s.run += 1;
        s.history = History::for_run(&s.settings, &setup);
        s.loaded = Loaded::new(setup);
        s.applied = s.settings.clone();
        // A run-up is watched in the Campbell view.
        s.live.spectrogram |= s.applied.run_up;
        s.outcome = None;
        s.halt = None;
        s.validity = None;
        s.max_multiplier = None;
        s.load_share = None;
        s.convergence = None;
        self.convergence = None;
        s.playback.time_s = 0.0;
        s.pending_playhead_s = None;
        s.highlight = None;
        if s.running {
            self.worker.send(Command::Run);
        }
        true
    }

    /// Takes what the threads have sent into `s` and sends the next analysis when one
    /// is due; a new outcome is returned (the spectrogram's texture is then stale).
    pub fn pump(&mut self, s: &mut State) -> Option<bool> {
        self.note_failures(s);
        let pace = s.live.pace_x;
        if self.sent_pace != Some(pace) && self.worker.send(Command::Pace(pace)) {
            self.sent_pace = Some(pace);
        }
        for b in self.worker.receive() {
            if b.run != s.run {
                continue;
            }
            let sensor = s.loaded.gs().sensor.model;
            s.history.extend(&b.samples, &b.healthy, &b.poses, sensor);
            s.stats.speed(b.speed_x_real_time);
            if b.validity.is_some() {
                s.validity = b.validity;
            }
            if b.max_multiplier.is_some() {
                s.max_multiplier = b.max_multiplier;
            }
            if b.load_share.is_some() {
                s.load_share = b.load_share;
            }
            if let Some(h) = b.halt {
                if h != Halt::Paused {
                    s.running = false;
                }
                s.halt = Some(h);
            } else if !b.samples.is_empty() {
                s.halt = None;
            }
        }
        if let Some(t) = s.pending_playhead_s
            && s.simulated_s() >= t
        {
            s.seek(t);
            s.pending_playhead_s = None;
        }
        let stale = self.analysis.poll().map(|o| take(s, o));
        s.convergence = self.convergence.as_mut().map(Check::status);
        s.exports.poll();
        self.submit(s);
        stale
    }

    /// Sends the newest window to the analysis thread when one is due.
    fn submit(&mut self, s: &State) {
        let due = self
            .last_analysis_at
            .is_none_or(|t| t.elapsed().as_secs_f64() >= ANALYSIS_EVERY_S);
        if !due || self.analysis.busy() {
            return;
        }
        if let Some(r) = s.analysis_request()
            && self.analysis.submit(r)
        {
            self.last_analysis_at = Some(Instant::now());
        }
    }

    /// Analyse at the next chance, not at the next due time (a new record, the run's end).
    pub fn analyse_soon(&mut self) {
        self.last_analysis_at = None;
    }

    /// Waits (up to `timeout`) until the run halts, taking batches meanwhile, then for
    /// the analysis in flight; true when a new outcome came (tests and scripted
    /// screenshots).
    pub fn wait_for_halt(&mut self, s: &mut State, timeout: Duration) -> bool {
        let start = Instant::now();
        let mut stale = false;
        while start.elapsed() < timeout {
            stale |= self.pump(s).unwrap_or(false);
            if matches!(s.halt, Some(Halt::Finished | Halt::Failed(_))) {
                // One fresh analysis of the final window.
                self.analyse_soon();
                while start.elapsed() < timeout {
                    if let Some(o) = self.analysis.wait(Duration::from_millis(20)) {
                        stale |= take(s, o);
                    }
                    self.submit(s);
                    if s.outcome.is_some() && !self.analysis.busy() {
                        break;
                    }
                }
                return stale;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        stale
    }

    /// Runs or pauses the simulation.
    pub fn set_running(&mut self, s: &mut State, on: bool) {
        if self
            .worker
            .send(if on { Command::Run } else { Command::Pause })
        {
            s.running = on;
        }
    }

    /// Starts the applied run's convergence check, or says why it could not start.
    pub fn check_convergence(&mut self, s: &mut State) {
        match Check::spawn(&s.loaded.setup, (self.notify)()) {
            Ok(c) => self.convergence = Some(c),
            Err(e) => s.error = Some(format!("cannot start the convergence check: {e}")),
        }
    }

    /// Makes a background thread panic with `message` (the failure path's tests).
    pub fn inject_panic(&mut self, thread: Thread, message: &str) {
        match thread {
            Thread::Simulation => {
                self.worker.send(Command::InjectPanic(message.to_string()));
            }
            Thread::Analysis => self.analysis.inject_panic(message),
        }
    }

    /// Notes the threads that have failed since the last frame (their banners).
    fn note_failures(&mut self, s: &mut State) {
        if let Some(why) = self.worker.failure() {
            s.running = false;
            let f = ThreadFailure::new(Thread::Simulation, why, &s.applied);
            s.failures.push(f);
        }
        if let Some(why) = self.analysis.failure() {
            let f = ThreadFailure::new(Thread::Analysis, why, &s.applied);
            s.failures.push(f);
        }
    }

    /// Starts fresh threads in place of failed ones (Reset does this); the error, if a
    /// thread cannot be started, is shown.
    fn restart_failed(&mut self, s: &mut State, setup: &RunSetup) {
        let failed = |t| s.failures.iter().any(|f| f.thread == t);
        let (sim, analysis) = (failed(Thread::Simulation), failed(Thread::Analysis));
        // Only the failed ones: a fresh simulation thread computes the stage's stability
        // before anything else, and a spare one would be joined (waited for) on drop.
        if sim {
            match Worker::spawn(setup.clone(), (self.notify)()) {
                Ok(w) => {
                    self.worker = w;
                    // The fresh thread runs unpaced until told.
                    self.sent_pace = None;
                }
                Err(e) => {
                    s.error = Some(format!("cannot start a fresh simulation thread: {e}"));
                    return;
                }
            }
            s.failures.retain(|f| f.thread != Thread::Simulation);
        }
        if analysis {
            match AnalysisWorker::spawn((self.notify)()) {
                Ok(a) => self.analysis = a,
                Err(e) => {
                    s.error = Some(format!("cannot start a fresh analysis thread: {e}"));
                    return;
                }
            }
            s.failures.retain(|f| f.thread != Thread::Analysis);
        }
    }
}

/// Stores a new outcome; true when it has spectrogram frames (the texture is stale).
fn take(s: &mut State, o: Outcome) -> bool {
    let stale = o.spectrogram.is_some();
    s.outcome = Some(o);
    stale
}
