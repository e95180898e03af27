//! Ctrl-C (SIGINT), SIGTERM and SIGHUP: long commands stop at the next check, flush what
//! they wrote and mark it incomplete, instead of dying with a half-written file.

use std::sync::atomic::{AtomicBool, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// The command was stopped by a signal: the binary exits with status 130.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Interrupted(pub String);

/// Installs the handler (once per process; a second call is a no-op).
pub fn install() {
    // An error here means a handler is already installed, which is what we want.
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
}

/// Whether a signal has arrived since [`install`].
pub fn requested() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}
