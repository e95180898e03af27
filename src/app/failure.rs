//! A background thread that failed: its panic message, and the banner that reports it
//! with the run's settings while the rest of the window keeps working (Reset starts a
//! fresh thread).

use std::thread::JoinHandle;

use super::settings::Settings;

/// The text of a panic payload (`panic!` with a literal or a formatted message).
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".to_string())
}

/// Joins `handle` once its thread has ended and says why it ended: a panic's message,
/// or that it ended. None while it runs (or when already joined).
pub fn take_finished(handle: &mut Option<JoinHandle<()>>) -> Option<String> {
    if !handle.as_ref()?.is_finished() {
        return None;
    }
    Some(match handle.take()?.join() {
        Ok(()) => "the thread ended".to_string(),
        Err(payload) => panic_message(payload.as_ref()),
    })
}

/// Which background thread failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Thread {
    /// The simulation thread (`gearscope-sim`).
    Simulation,
    /// The analysis thread (`gearscope-analysis`).
    Analysis,
}

/// A failed thread as the banner shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ThreadFailure {
    /// The thread that failed.
    pub thread: Thread,
    /// The panic's message.
    pub message: String,
    /// The run's settings when it failed, in one line.
    pub settings: String,
}

impl ThreadFailure {
    /// The failure of `thread` with the panic's `message`, during a run of `settings`.
    pub fn new(thread: Thread, message: String, settings: &Settings) -> Self {
        Self {
            thread,
            message,
            settings: describe(settings),
        }
    }

    /// The banner's text.
    pub fn text(&self) -> String {
        let name = match self.thread {
            Thread::Simulation => "simulation",
            Thread::Analysis => "analysis",
        };
        format!(
            "The {name} thread failed: {}. Run: {}. The rest of the window keeps working; Reset starts a fresh thread.",
            self.message, self.settings
        )
    }
}

/// The run settings that identify a run, in one line.
pub fn describe(s: &Settings) -> String {
    let mut faults = vec![format!(
        "break p = {} on planet {} tooth {}",
        s.breakage_size, s.faulty_planet, s.faulty_tooth
    )];
    faults.extend(s.faults.iter().cloned());
    format!(
        "preset {}, {} rpm{}, {}, dt {} µs, {} Hz",
        s.preset,
        s.set_speed_rpm,
        if s.run_up { " (run-up)" } else { "" },
        faults.join(" + "),
        s.dt_us,
        s.sample_rate_hz
    )
}

/// One red banner per failed thread.
pub fn banners(ui: &mut egui::Ui, failures: &[ThreadFailure]) {
    for f in failures {
        egui::Frame::new()
            .fill(egui::Color32::from_rgb(90, 20, 20))
            .inner_margin(6.0)
            .show(ui, |ui| {
                ui.colored_label(egui::Color32::from_rgb(255, 200, 200), f.text());
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panic_messages_of_both_kinds_are_read() {
        let a = std::panic::catch_unwind(|| panic!("plain")).unwrap_err();
        assert_eq!(panic_message(a.as_ref()), "plain");
        let n = 3;
        let b = std::panic::catch_unwind(|| panic!("formatted {n}")).unwrap_err();
        assert_eq!(panic_message(b.as_ref()), "formatted 3");
    }

    #[test]
    fn the_banner_names_the_thread_the_message_and_the_run() {
        let f = ThreadFailure::new(Thread::Analysis, "boom".into(), &Settings::default());
        let t = f.text();
        assert!(t.starts_with("The analysis thread failed: boom."), "{t}");
        assert!(t.contains("preset yang2017") && t.contains("rpm"), "{t}");
    }
}
