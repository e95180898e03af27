//! The simulation thread: the Newmark stepper on a named thread, driven by commands over a
//! bounded channel, streaming sample batches back over another. The UI never blocks on
//! it: commands are `try_send`, batches `try_recv`; when the UI falls behind the thread
//! holds on to (at most [`MAX_PENDING_S`] of) samples and waits instead of queueing more.

use std::sync::mpsc::{self, Receiver, RecvTimeoutError, SyncSender, TryRecvError, TrySendError};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

use super::pace::Pace;
use super::settings::RunSetup;
use crate::dynamics::load_sharing::{LoadShare, LoadShareMeter};
use crate::dynamics::{
    Pose, RunConfig, Sample, SimError, Simulation, Validity, resolve_snr, stability,
};

/// Seconds of simulated samples the thread holds back while the UI is behind.
pub const MAX_PENDING_S: f64 = 0.5;
/// Batches in flight to the UI.
const BATCHES_IN_FLIGHT: usize = 4;
/// Wall time between batches, s (about one per displayed frame).
const BATCH_WALL_S: f64 = 0.015;
/// Longest sleep of the pace at a time (commands are taken meanwhile).
const MAX_PACE_WAIT: Duration = Duration::from_millis(50);
/// The validity verdict judges the run from this time on, s (the CLI's default for runs
/// of 2 s or more).
pub const JUDGE_FROM_S: f64 = 1.0;
/// A preset's `snr_db` is measured on the clean run's signal over this long from
/// [`JUDGE_FROM_S`] on, s (the explorer's run has no fixed end).
pub const SNR_WINDOW_S: f64 = 1.0;

/// Commands to the thread.
#[derive(Debug)]
pub enum Command {
    /// Run (or go on running).
    Run,
    /// Pause (the state is kept).
    Pause,
    /// Start again from t = 0 with this setup, paused; its batches carry `run`, the id
    /// the UI chose, so the two sides cannot disagree on which run is current.
    Reset {
        /// The id the UI chose for the new run.
        run: u64,
        /// What the new run simulates.
        setup: Box<RunSetup>,
    },
    /// Hold the simulation to at most this many × real time (None: as fast as it goes).
    Pace(Option<f64>),
    /// End the thread.
    Shutdown,
    /// Makes the thread panic with this message: the failure path the explorer reports
    /// and recovers from (a test-only command; nothing in the window sends it).
    InjectPanic(String),
}

/// Why the simulation is not running.
#[derive(Debug, Clone, PartialEq)]
pub enum Halt {
    /// Paused by the UI.
    Paused,
    /// The run reached its duration.
    Finished,
    /// The stepper failed (e.g. diverged).
    Failed(String),
}

/// Samples and poses simulated since the last batch.
#[derive(Debug, Clone, Default)]
pub struct Batch {
    /// Counts resets: batches of an older run are stale.
    pub run: u64,
    /// The run's samples.
    pub samples: Vec<Sample>,
    /// The healthy (p = 0) twin's samples, same times, when enabled.
    pub healthy: Vec<Sample>,
    /// The bodies' poses (animation frames).
    pub poses: Vec<Pose>,
    /// Simulated seconds per wall second over the last batch.
    pub speed_x_real_time: f64,
    /// None while running.
    pub halt: Option<Halt>,
    /// The run's validity verdict so far (batches with samples).
    pub validity: Option<Validity>,
    /// The largest Floquet multiplier of the run's stage at its set speed (first batch
    /// of a run), or why it could not be computed.
    pub max_multiplier: Option<Result<f64, String>>,
    /// The planets' load shares of the mean mesh forces from [`JUDGE_FROM_S`] on (batches
    /// with samples of a gear set with manufacturing errors or friction, once past it).
    pub load_share: Option<LoadShare>,
}

/// Handle of the simulation thread; dropping it shuts the thread down and joins it.
pub struct Worker {
    commands: SyncSender<Command>,
    batches: Receiver<Batch>,
    handle: Option<JoinHandle<()>>,
}

impl Worker {
    /// Starts the thread, paused, on `setup`; `notify` is called after every batch (the
    /// app passes `request_repaint`).
    pub fn spawn(setup: RunSetup, notify: impl Fn() + Send + 'static) -> std::io::Result<Self> {
        let (commands, command_rx) = mpsc::sync_channel(16);
        let (batch_tx, batches) = mpsc::sync_channel(BATCHES_IN_FLIGHT);
        let handle = thread::Builder::new()
            .name("gearscope-sim".into())
            .spawn(move || Thread::new(setup, command_rx, batch_tx, Box::new(notify)).run())?;
        Ok(Self {
            commands,
            batches,
            handle: Some(handle),
        })
    }

    /// Sends a command without blocking; false if the queue is full or the thread gone.
    pub fn send(&self, command: Command) -> bool {
        self.commands.try_send(command).is_ok()
    }

    /// Every batch that has arrived, oldest first, without blocking.
    pub fn receive(&self) -> Vec<Batch> {
        self.batches.try_iter().collect()
    }

    /// Why the thread ended, once it has ended without being asked to (a panic: its
    /// message); None while it runs. Reported once: the handle is joined then, and the
    /// worker takes no more commands (spawn a fresh one).
    pub fn failure(&mut self) -> Option<String> {
        super::failure::take_finished(&mut self.handle)
    }

    /// Waits up to `timeout` for one batch (tests and headless use).
    pub fn receive_timeout(&self, timeout: Duration) -> Option<Batch> {
        self.batches.recv_timeout(timeout).ok()
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        // The thread may be waiting for room in the batch channel: drain while it stops.
        let _ = self.commands.try_send(Command::Shutdown);
        if let Some(handle) = self.handle.take() {
            while !handle.is_finished() {
                let _ = self.batches.recv_timeout(Duration::from_millis(5));
                let _ = self.commands.try_send(Command::Shutdown);
            }
            let _ = handle.join();
        }
    }
}

struct Run {
    setup: RunSetup,
    sim: Simulation,
    healthy: Option<Simulation>,
    samples: u64,
    /// Why the run cannot start (a noise level given as an SNR that could not be measured).
    refused: Option<String>,
    /// The planets' mesh forces summed from [`JUDGE_FROM_S`] on, where the gear set has
    /// manufacturing errors or friction (a perfect one's shares are 1).
    shares: Option<LoadShareMeter>,
}

impl Run {
    fn new(mut setup: RunSetup) -> Self {
        let window = (JUDGE_FROM_S, JUDGE_FROM_S + SNR_WINDOW_S);
        let refused = match resolve_snr(&setup.gear_set, &setup.config, window.0, window.1) {
            Ok((gs, _)) => {
                setup.gear_set = gs;
                None
            }
            Err(e) => {
                setup.gear_set.daq.snr_db = None;
                Some(e)
            }
        };
        let mut sim = Simulation::new(&setup.gear_set, &setup.config);
        sim.judge_from(JUDGE_FROM_S);
        let gs = &setup.gear_set;
        let shares = gs.has_realism().then(|| {
            sim.keep_mesh_forces();
            LoadShareMeter::new(gs.planet_count())
        });
        let healthy = (setup.with_healthy && !setup.config.faults.is_empty()).then(|| {
            let config = RunConfig {
                speed_profile: None,
                faults: Vec::new(),
                ..setup.config.clone()
            };
            Simulation::new(&setup.gear_set, &config)
        });
        Self {
            setup,
            sim,
            healthy,
            samples: 0,
            refused,
            shares,
        }
    }

    /// How a new run waits: paused, or failed where it cannot start.
    fn first_halt(&self) -> Halt {
        self.refused.clone().map_or(Halt::Paused, Halt::Failed)
    }

    fn step(&mut self, batch: &mut Batch) -> Result<(), SimError> {
        let s = self.sim.next_sample()?;
        if let Some(m) = &mut self.shares
            && s.time_s >= JUDGE_FROM_S
        {
            m.add(self.sim.mesh_forces_n());
        }
        batch.samples.push(s);
        if let Some(h) = &mut self.healthy {
            batch.healthy.push(h.next_sample()?);
        }
        self.samples += 1;
        if self
            .samples
            .is_multiple_of(u64::from(self.setup.pose_every.max(1)))
        {
            batch.poses.push(Pose::of(&self.sim, &self.setup.gear_set));
        }
        Ok(())
    }

    /// The largest Floquet multiplier of the stage at the set speed (healthy, linear).
    fn max_multiplier(&self) -> Result<f64, String> {
        let c = &self.setup.config;
        stability(&self.setup.gear_set, c.set_speed_rpm, c.dt_s)
            .map(|s| s.max_multiplier)
            .map_err(|e| e.to_string())
    }

    fn finished(&self) -> bool {
        self.refused.is_some()
            || self
                .setup
                .duration_s
                .is_some_and(|d| self.sim.time_s() >= d)
    }
}

struct Thread {
    run: Run,
    run_id: u64,
    running: bool,
    commands: Receiver<Command>,
    batches: SyncSender<Batch>,
    notify: Box<dyn Fn() + Send>,
    pending: Batch,
    pace: Pace,
    /// Wall instant and simulated time of the last batch sent while running: the speed
    /// a batch reports is over the wall time since (sleeps of the pace included).
    last_sent: Option<(Instant, f64)>,
}

impl Thread {
    fn new(
        setup: RunSetup,
        commands: Receiver<Command>,
        batches: SyncSender<Batch>,
        notify: Box<dyn Fn() + Send>,
    ) -> Self {
        let run = Run::new(setup);
        let pending = Batch {
            poses: vec![Pose::of(&run.sim, &run.setup.gear_set)],
            halt: Some(run.first_halt()),
            max_multiplier: Some(run.max_multiplier()),
            ..Batch::default()
        };
        Self {
            run,
            run_id: 0,
            running: false,
            commands,
            batches,
            notify,
            pending,
            pace: Pace::default(),
            last_sent: None,
        }
    }

    /// Applies a command; false on shutdown.
    fn apply(&mut self, command: Command) -> bool {
        match command {
            Command::Run => {
                if !self.run.finished() {
                    self.running = true;
                    self.pending.halt = None;
                    self.pace.restart();
                    self.last_sent = None;
                }
            }
            Command::Pace(limit_x) => self.pace.set(limit_x),
            Command::Pause => {
                self.running = false;
                self.pending.halt = Some(self.run.first_halt());
            }
            Command::Reset { run, setup } => {
                self.run = Run::new(*setup);
                self.run_id = run;
                self.running = false;
                self.pending = Batch {
                    poses: vec![Pose::of(&self.run.sim, &self.run.setup.gear_set)],
                    halt: Some(self.run.first_halt()),
                    max_multiplier: Some(self.run.max_multiplier()),
                    ..Batch::default()
                };
            }
            Command::Shutdown => return false,
            Command::InjectPanic(message) => panic!("{message}"),
        }
        true
    }

    /// Sends the pending batch if there is room; true if sent (or nothing to send).
    fn flush(&mut self, speed: f64) -> bool {
        if self.pending.samples.is_empty()
            && self.pending.poses.is_empty()
            && self.pending.halt.is_none()
        {
            return true;
        }
        let mut batch = std::mem::take(&mut self.pending);
        batch.run = self.run_id;
        if !batch.samples.is_empty() {
            batch.validity = Some(self.run.sim.validity());
            batch.load_share = self
                .run
                .shares
                .as_ref()
                .and_then(LoadShareMeter::shares)
                .map(|(mean, _)| mean);
        }
        batch.speed_x_real_time = speed;
        match self.batches.try_send(batch) {
            Ok(()) => {
                (self.notify)();
                true
            }
            Err(TrySendError::Full(batch)) | Err(TrySendError::Disconnected(batch)) => {
                self.pending = batch;
                false
            }
        }
    }

    fn run(mut self) {
        loop {
            // Commands first; block on them while paused with nothing left to send.
            let idle = !self.running && self.flush(0.0);
            let command = if idle {
                match self.commands.recv() {
                    Ok(c) => Some(c),
                    Err(_) => return,
                }
            } else {
                match self.commands.try_recv() {
                    Ok(c) => Some(c),
                    Err(TryRecvError::Empty) => None,
                    Err(TryRecvError::Disconnected) => return,
                }
            };
            if let Some(c) = command {
                if !self.apply(c) {
                    return;
                }
                continue;
            }
            if !self.running {
                // Paused with a batch the UI has no room for yet.
                if let Err(RecvTimeoutError::Disconnected) = self.wait(Duration::from_millis(2)) {
                    return;
                }
                continue;
            }
            // Simulate for about one batch of wall time, unless the UI is far behind.
            // The current run's rate: a reset may have changed it.
            let held_s = self.pending.samples.len() as f64 / self.run.setup.config.sample_rate_hz;
            if held_s >= MAX_PENDING_S {
                if !self.flush(0.0)
                    && let Err(RecvTimeoutError::Disconnected) = self.wait(Duration::from_millis(2))
                {
                    return;
                }
                continue;
            }
            // Ahead of the pace: wait (taking commands) before stepping on.
            let ahead = self.pace.wait_at(Instant::now(), self.run.sim.time_s());
            if !ahead.is_zero() {
                if let Err(RecvTimeoutError::Disconnected) = self.wait(ahead.min(MAX_PACE_WAIT)) {
                    return;
                }
                continue;
            }
            let start = Instant::now();
            let (since, t0) = *self.last_sent.get_or_insert((start, self.run.sim.time_s()));
            while start.elapsed().as_secs_f64() < BATCH_WALL_S {
                for _ in 0..40 {
                    if let Err(e) = self.run.step(&mut self.pending) {
                        self.running = false;
                        self.pending.halt = Some(Halt::Failed(e.to_string()));
                        break;
                    }
                    if self.run.finished() {
                        self.running = false;
                        self.pending.halt = Some(Halt::Finished);
                        break;
                    }
                }
                // Ahead of the pace within the batch: stop here, not a batch later (a whole
                // batch past the limit was 0.056 s simulated at 0.25× real time once the
                // stepper ran at 3.7×; `tests/app_worker.rs`).
                if !self.running
                    || !self
                        .pace
                        .wait_at(Instant::now(), self.run.sim.time_s())
                        .is_zero()
                {
                    break;
                }
            }
            let now = Instant::now();
            let sim_s = self.run.sim.time_s();
            let speed = (sim_s - t0) / now.duration_since(since).as_secs_f64().max(1e-9);
            if self.flush(speed) {
                self.last_sent = Some((now, sim_s));
            }
        }
    }

    /// Waits for a command for up to `timeout`, applying it; Disconnected when the UI is gone.
    fn wait(&mut self, timeout: Duration) -> Result<(), RecvTimeoutError> {
        match self.commands.recv_timeout(timeout) {
            Ok(c) => {
                if !self.apply(c) {
                    return Err(RecvTimeoutError::Disconnected);
                }
                Ok(())
            }
            Err(RecvTimeoutError::Timeout) => Ok(()),
            Err(e) => Err(e),
        }
    }
}
