//! The convergence check on demand (issue 42): the applied run from t = 0 to
//! [`JUDGE_FROM_S`] + [`WINDOW_S`] and the same at dt/2, compared over that last second
//! ([`crate::dynamics::convergence::check_case`], as `simulate --check-convergence` over
//! its window), on a named thread of its own so that the live run goes on. Dropping it
//! cancels the check and joins the thread.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{self, Receiver, TryRecvError};
use std::thread::{self, JoinHandle};

use super::settings::RunSetup;
use super::worker::JUDGE_FROM_S;
use crate::dynamics::convergence::{self, Convergence};

/// The compared window's length after [`JUDGE_FROM_S`], s (the CLI's default window for
/// a 2-s run).
pub const WINDOW_S: f64 = 1.0;

/// (run length, start of the compared window), s, as [`convergence::check_case`] takes
/// them.
pub const JUDGE_WINDOW: (f64, f64) = (JUDGE_FROM_S + WINDOW_S, JUDGE_FROM_S);

/// What the check says so far.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Running: the fraction of its samples done, 0..=1.
    Running(f64),
    /// Done, or why it could not be done.
    Done(Result<Convergence, String>),
}

/// A check in progress (or done).
pub struct Check {
    outcome: Receiver<Result<Convergence, String>>,
    /// Samples done, of `total`.
    done: Arc<AtomicU64>,
    total: u64,
    cancel: Arc<AtomicBool>,
    handle: Option<JoinHandle<()>>,
    result: Option<Result<Convergence, String>>,
}

impl Check {
    /// Starts checking `setup`'s run; `notify` is called when it is done (the app passes
    /// `request_repaint`).
    pub fn spawn(setup: &RunSetup, notify: impl Fn() + Send + 'static) -> std::io::Result<Self> {
        let (tx, outcome) = mpsc::sync_channel(1);
        let done = Arc::new(AtomicU64::new(0));
        let cancel = Arc::new(AtomicBool::new(false));
        let window = JUDGE_WINDOW;
        let total = 3 * setup.config.samples_over(window.0);
        let (gs, config) = (setup.gear_set.clone(), setup.config.clone());
        let (counter, stop) = (done.clone(), cancel.clone());
        let handle = thread::Builder::new()
            .name("gearscope-convergence".into())
            .spawn(move || {
                let mut progress = |k| {
                    counter.fetch_add(k, Ordering::Relaxed);
                    if stop.load(Ordering::Relaxed) {
                        Err("cancelled".to_string())
                    } else {
                        Ok(())
                    }
                };
                let r = convergence::check_case(&gs, &config, window, &mut progress);
                let _ = tx.send(r);
                notify();
            })?;
        Ok(Self {
            outcome,
            done,
            total,
            cancel,
            handle: Some(handle),
            result: None,
        })
    }

    /// Where the check stands (a thread that failed is a done check with its reason).
    pub fn status(&mut self) -> Status {
        if self.result.is_none() {
            match self.outcome.try_recv() {
                Ok(r) => self.result = Some(r),
                Err(TryRecvError::Disconnected) => {
                    let why = super::failure::take_finished(&mut self.handle)
                        .unwrap_or_else(|| "the thread ended".into());
                    self.result = Some(Err(format!("the check's thread failed: {why}")));
                }
                Err(TryRecvError::Empty) => {}
            }
        }
        match &self.result {
            Some(r) => Status::Done(r.clone()),
            None => {
                let done = self.done.load(Ordering::Relaxed) as f64;
                Status::Running((done / self.total.max(1) as f64).min(1.0))
            }
        }
    }
}

impl Drop for Check {
    fn drop(&mut self) {
        self.cancel.store(true, Ordering::Relaxed);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The check of the default setup ends with the numbers `check_case` gives for it
    /// (the same function: the thread adds nothing), and a cancelled check stops.
    #[test]
    fn the_thread_reports_what_check_case_computes() {
        let setup = super::super::settings::Settings::default().setup().unwrap();
        let mut check = Check::spawn(&setup, || {}).unwrap();
        let status = loop {
            match check.status() {
                Status::Running(f) => {
                    assert!((0.0..=1.0).contains(&f));
                    std::thread::sleep(std::time::Duration::from_millis(20));
                }
                done => break done,
            }
        };
        let direct = convergence::check_case(
            &setup.gear_set,
            &setup.config,
            JUDGE_WINDOW,
            &mut |_| Ok(()),
        );
        assert_eq!(status, Status::Done(direct));
        // Cancelled (as dropping it does), the check stops with that reason.
        let mut cancelled = Check::spawn(&setup, || {}).unwrap();
        cancelled.cancel.store(true, Ordering::Relaxed);
        let status = loop {
            match cancelled.status() {
                Status::Running(_) => std::thread::sleep(std::time::Duration::from_millis(5)),
                done => break done,
            }
        };
        match status {
            Status::Done(Err(e)) => assert!(e.contains("cancelled"), "{e}"),
            s => panic!("a cancelled check ended with {s:?}"),
        }
    }
}
