//! The explorer's keys (issue 40): Space runs and pauses the simulation, ← and → step
//! the animation one mesh period, Home goes to the start, H opens the Help window with
//! the first steps and the keys.
#![cfg(feature = "gui")]

mod common;

use std::time::Duration;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use gearscope::app::Explorer;
use gearscope::app::settings::Settings;

#[test]
fn the_keys_do_what_help_lists() {
    let settings = Settings {
        duration_s: 0.1,
        ..Settings::default()
    };
    let mut e = Explorer::new(settings, false, || {}).unwrap();
    e.set_running(true);
    common::finish_run(&mut e, Duration::from_secs(120));
    e.seek(0.05);
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, e: &mut Explorer| e.ui(ui), e);
    h.run_steps(2);
    let tm = h.state().state().mesh_period_s();
    // One mesh period at the run's mean speed (a 0.1-s run is start-up, slower than the
    // set speed: longer than the 2.66 ms at 237 rpm).
    assert!(tm > 2.6e-3 && tm < 0.05, "{tm}");
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(1);
    // 1e-12: the playhead is moved by one addition (and not rounded by the scrub bar).
    assert!(
        (h.state().state().playback.time_s - (0.05 + tm)).abs() < 1e-12,
        "{} {tm}",
        h.state().state().playback.time_s
    );
    h.key_press(egui::Key::ArrowLeft);
    h.key_press(egui::Key::ArrowLeft);
    h.run_steps(1);
    assert!((h.state().state().playback.time_s - (0.05 - tm)).abs() < 1e-12);
    h.key_press(egui::Key::Home);
    h.run_steps(1);
    let start = h.state().state().playback.time_s;
    assert!(start < 0.01, "Home: the history's first pose, got {start}");
    // Space runs the (finished) simulation's thread again, and pauses it.
    let running = h.state().state().running;
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert_eq!(h.state().state().running, !running);
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert_eq!(h.state().state().running, running);
    // H: the Help window with the first steps and every key.
    assert!(!h.state().state().help_open);
    h.key_press(egui::Key::H);
    h.run_steps(2);
    assert!(h.state().state().help_open);
    h.get_by_label("First steps");
    for (_, _, key, what) in gearscope::app::keys::KEYS {
        h.get_by_label(key);
        h.get_by_label(what);
    }
    h.key_press(egui::Key::H);
    h.run_steps(1);
    assert!(!h.state().state().help_open);
}
