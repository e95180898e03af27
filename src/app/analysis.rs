//! The sliding-window analysis off the UI thread: spectrum, band and envelope spectrum
//! of the newest window of the run (and of the healthy twin's and of a measured record's,
//! when shown), their angle-domain diagnostics when the orders or TSA views are on, and
//! the spectrogram panel's STFT, on a named thread with one request in flight at a time.

use std::sync::mpsc::{self, Receiver, SyncSender};
use std::thread::{self, JoinHandle};

use super::spectrogram;
use crate::signal::angle::CarrierAngle;
use crate::signal::diagnose::{Diagnostics, DiagnosticsOptions, diagnose};
use crate::signal::orders::OrderResampler;
use crate::signal::{Analysis, AnalysisOptions, Analyzer};

/// One signal to analyse.
#[derive(Debug, Clone)]
pub struct Trace {
    /// The newest analysis window (Hz spectra).
    pub signal_m_per_s2: Vec<f64>,
    /// Its sample rate, Hz.
    pub fs_hz: f64,
    /// The newest carrier revolutions and their angle, for the diagnostics.
    pub revolutions: Option<(Vec<f64>, CarrierAngle)>,
}

/// One request: the run, and what is shown beside it.
#[derive(Debug, Clone)]
pub struct Request {
    /// The running simulation's signal.
    pub run: Trace,
    /// The healthy twin's signal, when it is compared.
    pub healthy: Option<Trace>,
    /// The run minus the healthy twin, when the residual view is on.
    pub residual: Option<Trace>,
    /// The measured record's window, when one is open.
    pub measured: Option<Trace>,
    /// The window, band and spectrum settings of the analysis.
    pub options: AnalysisOptions,
    /// Order spectra, TSA (and planet separation) of each trace's revolutions.
    pub diagnostics: Option<DiagnosticsOptions>,
    /// The newest seconds for the spectrogram panel, when it is shown.
    pub spectrogram: Option<spectrogram::Input>,
}

/// What one trace gave.
#[derive(Debug, Clone)]
pub struct TraceOutcome {
    /// The trace's statistics and spectra, or why they could not be computed.
    pub analysis: Result<Analysis, String>,
    /// When asked for (and the trace had revolutions to give).
    pub diagnostics: Option<Result<Diagnostics, String>>,
}

/// A request's result.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// What the running simulation's trace gave.
    pub run: TraceOutcome,
    /// What the healthy twin's trace gave, when it was sent.
    pub healthy: Option<TraceOutcome>,
    /// What the residual's trace gave, when it was sent.
    pub residual: Option<TraceOutcome>,
    /// What the measured record's trace gave, when it was sent.
    pub measured: Option<TraceOutcome>,
    /// The spectrogram panel's frames, when asked for.
    pub spectrogram: Option<spectrogram::Frames>,
    /// Wall time the analysis took, s.
    pub took_s: f64,
}

/// What the Hz spectra show of an [`Outcome`]: in the residual view the residual's
/// analysis alone (the twin's and a record's are not comparable with it), else the run's
/// with the twin's and the record's beside it where theirs succeeded. The plots draw it
/// and the *Export* menu writes it.
pub struct HzTraces<'a> {
    /// The run's analysis, or the residual's.
    pub main: &'a Analysis,
    /// Whether `main` is the residual's.
    pub residual: bool,
    /// The healthy twin's (not in the residual view).
    pub healthy: Option<&'a Analysis>,
    /// The measured record's (not in the residual view).
    pub measured: Option<&'a Analysis>,
}

impl Outcome {
    /// The traces the Hz spectra show (`residual_view`: the residual view is on), or the
    /// main trace's analysis error.
    pub fn hz_traces(&self, residual_view: bool) -> Result<HzTraces<'_>, &str> {
        let residual = self.residual.as_ref().filter(|_| residual_view);
        let main = residual
            .map_or(&self.run.analysis, |r| &r.analysis)
            .as_ref()
            .map_err(String::as_str)?;
        fn ok(t: Option<&TraceOutcome>) -> Option<&Analysis> {
            t.and_then(|t| t.analysis.as_ref().ok())
        }
        let alone = residual.is_some();
        Ok(HzTraces {
            main,
            residual: alone,
            healthy: ok(self.healthy.as_ref()).filter(|_| !alone),
            measured: ok(self.measured.as_ref()).filter(|_| !alone),
        })
    }
}

/// The analysis thread's tools, kept between requests (FFT plans, the sinc table).
#[derive(Default)]
struct Tools {
    analyzer: Analyzer,
    resampler: OrderResampler,
}

impl Tools {
    fn trace(&mut self, t: &Trace, r: &Request) -> TraceOutcome {
        let analysis = self
            .analyzer
            .analyze(&t.signal_m_per_s2, t.fs_hz, &r.options)
            .map_err(|e| e.to_string());
        let diagnostics =
            r.diagnostics
                .as_ref()
                .zip(t.revolutions.as_ref())
                .map(|(o, (x, angle))| {
                    diagnose(&mut self.analyzer, &self.resampler, x, angle, o)
                        .map_err(|e| e.to_string())
                });
        TraceOutcome {
            analysis,
            diagnostics,
        }
    }

    fn outcome(&mut self, r: &Request) -> Outcome {
        let start = std::time::Instant::now();
        let run = self.trace(&r.run, r);
        let healthy = r.healthy.as_ref().map(|t| self.trace(t, r));
        let residual = r.residual.as_ref().map(|t| self.trace(t, r));
        let measured = r.measured.as_ref().map(|t| self.trace(t, r));
        let frames = r
            .spectrogram
            .as_ref()
            .and_then(|input| spectrogram::compute(input, r.run.fs_hz));
        Outcome {
            run,
            healthy,
            residual,
            measured,
            spectrogram: frames,
            took_s: start.elapsed().as_secs_f64(),
        }
    }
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
                let mut tools = Tools::default();
                for job in request_rx {
                    let r = match job {
                        Job::Analyse(r) => r,
                        Job::Panic(message) => panic!("{message}"),
                    };
                    if outcome_tx.send(tools.outcome(&r)).is_err() {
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
