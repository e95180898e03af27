//! The sliding-window analysis off the UI thread: spectrum, band and envelope spectrum
//! of the newest window (and of the healthy twin's), and the spectrogram panel's STFT,
//! on a named thread with one request
//! in flight at a time.

use std::sync::mpsc::{self, Receiver, SyncSender};
use std::thread::{self, JoinHandle};

use super::spectrogram;
use crate::signal::{Analysis, AnalysisOptions, Analyzer};

/// One window to analyse.
#[derive(Debug, Clone)]
pub struct Request {
    pub signal_m_per_s2: Vec<f64>,
    pub healthy_m_per_s2: Option<Vec<f64>>,
    pub fs_hz: f64,
    pub options: AnalysisOptions,
    /// The newest seconds for the spectrogram panel, when it is shown.
    pub spectrogram: Option<spectrogram::Input>,
}

/// Its result.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub analysis: Result<Analysis, String>,
    pub healthy: Option<Analysis>,
    /// The spectrogram panel's frames, when asked for.
    pub spectrogram: Option<spectrogram::Frames>,
    /// Wall time the analysis took, s.
    pub took_s: f64,
}

/// What the thread is asked to do.
enum Job {
    Analyse(Box<Request>),
    /// Panic with this message (a test-only command: the failure path).
    Panic(String),
}

/// Handle of the analysis thread; dropping it stops and joins the thread.
pub struct AnalysisWorker {
    requests: Option<SyncSender<Job>>,
    outcomes: Receiver<Outcome>,
    in_flight: bool,
    handle: Option<JoinHandle<()>>,
}

impl AnalysisWorker {
    /// Starts the thread; `notify` is called after every outcome.
    pub fn spawn(notify: impl Fn() + Send + 'static) -> std::io::Result<Self> {
        let (requests, request_rx) = mpsc::sync_channel::<Job>(1);
        let (outcome_tx, outcomes) = mpsc::sync_channel(1);
        let handle = thread::Builder::new()
            .name("gearscope-analysis".into())
            .spawn(move || {
                let mut analyzer = Analyzer::default();
                for job in request_rx {
                    let r = match job {
                        Job::Analyse(r) => r,
                        Job::Panic(message) => panic!("{message}"),
                    };
                    let start = std::time::Instant::now();
                    let analysis = analyzer
                        .analyze(&r.signal_m_per_s2, r.fs_hz, &r.options)
                        .map_err(|e| e.to_string());
                    let healthy = r
                        .healthy_m_per_s2
                        .and_then(|h| analyzer.analyze(&h, r.fs_hz, &r.options).ok());
                    let frames = r
                        .spectrogram
                        .as_ref()
                        .and_then(|input| spectrogram::compute(input, r.fs_hz));
                    let took_s = start.elapsed().as_secs_f64();
                    if outcome_tx
                        .send(Outcome {
                            analysis,
                            healthy,
                            spectrogram: frames,
                            took_s,
                        })
                        .is_err()
                    {
                        return;
                    }
                    notify();
                }
            })?;
        Ok(Self {
            requests: Some(requests),
            outcomes,
            in_flight: false,
            handle: Some(handle),
        })
    }

    /// Whether a request is being analysed.
    pub fn busy(&self) -> bool {
        self.in_flight
    }

    /// Submits a window unless one is in flight; true if taken.
    pub fn submit(&mut self, request: Request) -> bool {
        if self.in_flight {
            return false;
        }
        let taken = self
            .requests
            .as_ref()
            .is_some_and(|tx| tx.try_send(Job::Analyse(Box::new(request))).is_ok());
        self.in_flight = taken;
        taken
    }

    /// Makes the thread panic with `message` (a test-only command).
    pub fn inject_panic(&mut self, message: &str) {
        if let Some(tx) = &self.requests {
            let _ = tx.try_send(Job::Panic(message.to_string()));
        }
    }

    /// Why the thread ended, once it has (a panic: its message); None while it runs.
    /// Reported once; the worker takes no more requests then (spawn a fresh one).
    pub fn failure(&mut self) -> Option<String> {
        let why = super::failure::take_finished(&mut self.handle)?;
        self.requests = None;
        self.in_flight = false;
        Some(why)
    }

    /// The finished outcome, if one has arrived.
    pub fn poll(&mut self) -> Option<Outcome> {
        let o = self.outcomes.try_recv().ok()?;
        self.in_flight = false;
        Some(o)
    }

    /// Waits for the outcome in flight (tests).
    pub fn wait(&mut self, timeout: std::time::Duration) -> Option<Outcome> {
        let o = self.outcomes.recv_timeout(timeout).ok()?;
        self.in_flight = false;
        Some(o)
    }
}

impl Drop for AnalysisWorker {
    fn drop(&mut self) {
        // Closing the request channel ends the thread's loop; drain a pending outcome.
        self.requests = None;
        if let Some(h) = self.handle.take() {
            while !h.is_finished() {
                let _ = self
                    .outcomes
                    .recv_timeout(std::time::Duration::from_millis(5));
            }
            let _ = h.join();
        }
    }
}
