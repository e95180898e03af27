//! The explorer survives its threads: a panic in the simulation or the analysis thread
//! becomes a banner with the message and the run's settings, the window keeps drawing,
//! and Reset starts a fresh thread; a diverging run says where it stopped.
#![cfg(feature = "gui")]

mod common;

use std::time::{Duration, Instant};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use gearscope::app::Explorer;
use gearscope::app::failure::Thread;
use gearscope::app::settings::Settings;
use gearscope::app::worker::Halt;

/// Pumps `e` until `done` (or 30 s pass).
fn pump_until(e: &mut Explorer, mut done: impl FnMut(&Explorer) -> bool) {
    let start = Instant::now();
    while !done(e) {
        assert!(start.elapsed() < Duration::from_secs(30), "timed out");
        e.pump();
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn a_panicking_thread_is_reported_and_reset_restarts_it() {
    let settings = Settings {
        set_speed_rpm: 197.0,
        ..Settings::default()
    };
    let mut e = Explorer::new(settings, true, || {}).unwrap();
    pump_until(&mut e, |e| e.state().simulated_s() > 0.002);
    e.inject_panic(Thread::Simulation, "injected failure 42");
    pump_until(&mut e, |e| !e.state().failures.is_empty());
    let f = e.state().failures[0].clone();
    assert_eq!(f.thread, Thread::Simulation);
    assert_eq!(f.message, "injected failure 42");
    assert!(f.settings.contains("197 rpm"), "{}", f.settings);
    let stopped_at = e.state().simulated_s();

    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, e: &mut Explorer| e.ui(ui), e);
    h.run_steps(2);
    // The banner, with the message and the run; the rest of the window is there and
    // answers (the controls and the toolbar draw, the plots too).
    h.get_by_label_contains("The simulation thread failed: injected failure 42");
    h.get_by_label_contains("preset yang2017, 197 rpm");
    h.get_by_label("Reset");
    h.get_by_label_contains("shown t =");
    // Reset: a fresh simulation thread, which runs from t = 0 again.
    h.get_by_label("Reset").click();
    h.run_steps(1);
    let e = h.state_mut();
    assert!(e.state().failures.is_empty());
    assert!(
        e.state().simulated_s() < stopped_at,
        "the history starts again from t = 0"
    );
    e.set_running(true);
    pump_until(e, |e| e.state().simulated_s() > 0.002);

    // The analysis thread: the same.
    e.inject_panic(Thread::Analysis, "analysis broke");
    pump_until(e, |e| !e.state().failures.is_empty());
    assert_eq!(e.state().failures[0].thread, Thread::Analysis);
    h.run_steps(2);
    h.get_by_label_contains("The analysis thread failed: analysis broke");
    h.get_by_label("Reset").click();
    h.run_steps(1);
    assert!(h.state().state().failures.is_empty());
}

/// A run that overflows stops with the time and step, as the CLI says it.
#[test]
fn a_diverging_run_shows_where_it_stopped() {
    let dir = tempfile::tempdir().unwrap();
    let wild = common::diverging_preset(dir.path());
    let settings = Settings {
        preset: wild.to_str().unwrap().into(),
        ..Settings::default()
    };
    let mut e = Explorer::new(settings, true, || {}).unwrap();
    let halt = e.wait_for_halt(Duration::from_secs(30));
    let Some(Halt::Failed(why)) = halt else {
        panic!("expected a failed run, got {halt:?}");
    };
    assert!(
        why.contains("diverged (NaN/Inf) at t = ") && why.contains(", step "),
        "{why}"
    );
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, e: &mut Explorer| e.ui(ui), e);
    h.run_steps(2);
    h.get_by_label_contains("stopped: the simulation diverged (NaN/Inf) at t = ");
}

/// The convergence check on demand: the facts panel's button starts it on its own
/// thread while the window keeps drawing, and the row then says what halving the step
/// changed — the numbers of `convergence::check_case` on the applied run (the default:
/// yang2017, 237 rpm, p = 1, linear), which the CLI's check also computes.
#[test]
fn the_convergence_button_checks_the_applied_run() {
    use gearscope::app::convergence_check::{JUDGE_WINDOW, Status};
    let e = Explorer::new(Settings::default(), false, || {}).unwrap();
    let mut h = Harness::builder()
        .with_size([1280.0, 2000.0])
        .build_ui_state(|ui, e: &mut Explorer| e.ui(ui), e);
    h.run_steps(2);
    h.get_by_label("check (dt/2)").click();
    h.run_steps(1);
    let start = Instant::now();
    let status = loop {
        assert!(start.elapsed() < Duration::from_secs(120), "timed out");
        let e = h.state_mut();
        e.pump();
        match e.state().convergence.clone() {
            Some(Status::Done(r)) => break r,
            Some(Status::Running(_)) => std::thread::sleep(Duration::from_millis(20)),
            None => panic!("the button did not start a check"),
        }
    };
    let c = status.expect("the default run is checked");
    let setup = Settings::default().setup().unwrap();
    let direct = gearscope::dynamics::convergence::check_case(
        &setup.gear_set,
        &setup.config,
        JUDGE_WINDOW,
        &mut |_| Ok(()),
    )
    .unwrap();
    assert_eq!(c, direct);
    h.run_steps(2);
    let word = if c.converged {
        "converged:"
    } else {
        "NOT converged:"
    };
    h.get_by_label_contains(word);
}
