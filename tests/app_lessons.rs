//! Guided lessons (issue 40): every built-in lesson loads and every one of its steps is
//! applied in the explorer (its run, its views, its highlight); the lesson panel, the
//! L key and `gearscope lessons` / `app --lesson` do what the guide says.
#![cfg(feature = "gui")]

mod common;

use std::time::Duration;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use gearscope::app::Explorer;
use gearscope::app::lesson::{BUILTIN, Lesson};
use gearscope::app::settings::Settings;

/// Applies every step of every built-in lesson, in order and then back to the first:
/// each is taken by the simulation thread (a new run), with the step's settings, views
/// and highlight, and no error shown.
#[test]
fn every_step_of_every_lesson_applies() {
    assert!(BUILTIN.len() >= 8, "the issue's eight lessons");
    for (name, _) in BUILTIN {
        let lesson = Lesson::load(name).unwrap_or_else(|e| panic!("{e}"));
        let mut e = Explorer::new(Settings::default(), false, || {}).unwrap();
        e.open_lesson(lesson.clone(), 0);
        let n = lesson.steps.len();
        for k in (0..n).chain([0]) {
            if k > 0 {
                assert!(
                    e.go_to_step(k),
                    "{name} step {}: {:?}",
                    k + 1,
                    e.state().error.as_deref()
                );
            } else if e.state().lesson.as_ref().unwrap().step != 0 {
                assert!(e.go_to_step(0));
            }
            let step = &lesson.steps[k];
            assert_eq!(e.state().error.as_deref(), None, "{name} step {}", k + 1);
            assert_eq!(e.state().lesson.as_ref().unwrap().step, k);
            assert_eq!(&e.state().applied, &step.settings, "{name} step {}", k + 1);
            assert!(e.state().running, "a step runs its run");
            let live = e.state().live;
            let v = &step.view;
            assert_eq!(
                (live.orders, live.tsa, live.residual, live.time_span_s),
                (v.orders, v.tsa, v.residual, v.time_span_s),
                "{name} step {}",
                k + 1
            );
            assert_eq!(live.spectrogram, v.spectrogram || step.settings.run_up);
            assert_eq!(e.state().highlight.as_ref(), step.highlight.as_ref());
            // The step's enlarged view, or the tiles.
            assert_eq!(
                e.layout().enlarged(),
                step.view.enlarge,
                "{name} step {}",
                k + 1
            );
            // Let the thread take the reset before the next one (its channel is bounded).
            e.pump();
        }
        assert!(e.go_to_step(n - 1));
        e.pump();
        assert!(!e.next_step(), "no step after the last");
        assert_eq!(e.state().lesson.as_ref().unwrap().step, n - 1);
    }
}

/// A step's playhead is placed (paused) once the run reaches it: the stiffness lesson's
/// first step stops at 0.6 s with the playhead at 0.3 s.
#[test]
fn a_steps_playhead_is_placed_once_the_run_reaches_it() {
    let lesson = Lesson::load("stiffness").unwrap();
    let at = lesson.steps[0]
        .view
        .playhead_s
        .expect("the step has a playhead");
    assert_eq!(at, 0.3);
    let mut e = Explorer::new(Settings::default(), false, || {}).unwrap();
    e.open_lesson(lesson, 0);
    common::finish_run(&mut e, Duration::from_secs(120));
    e.pump();
    // The playhead is the pose nearest to 0.3 s within the history's poses (seek clamps
    // only to the span): exactly 0.3.
    assert!(
        (e.state().playback.time_s - at).abs() < 1e-12,
        "{}",
        e.state().playback.time_s
    );
}

/// The panel shows the lesson and its step; Next (and L), Previous and Close do what
/// they say; the toolbar's Lessons menu lists every lesson.
#[test]
fn the_panel_and_the_l_key_move_through_the_steps() {
    let lesson = Lesson::load("sidebands").unwrap();
    let title = lesson.title.clone();
    let mut e = Explorer::new(Settings::default(), false, || {}).unwrap();
    e.set_help(false);
    e.open_lesson(lesson.clone(), 0);
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, e: &mut Explorer| e.ui(ui), e);
    h.run_steps(2);
    h.get_by_label(&format!("Lesson: {title}"));
    h.get_by_label(&format!("step 1 of 3: {}", lesson.steps[0].title));
    // The step's highlighted frequency is named under its text.
    let f_m = lesson.steps[0].highlight.as_ref().unwrap();
    h.get_by_label(&format!(
        "Highlighted in the spectra (green): f_m = {:.2} Hz at the set speed.",
        f_m.hz
    ));
    h.get_by_label("Next").click();
    h.run_steps(2);
    assert_eq!(h.state().state().lesson.as_ref().unwrap().step, 1);
    assert_eq!(
        h.state().state().applied.sampling,
        Some(gearscope::gearset::Sampling::Antialiased)
    );
    h.key_press(egui::Key::L);
    h.run_steps(2);
    assert_eq!(h.state().state().lesson.as_ref().unwrap().step, 2);
    assert_eq!(h.state().state().applied.breakage_size, 1.0);
    // At the last step L does nothing.
    h.key_press(egui::Key::L);
    h.run_steps(2);
    assert_eq!(h.state().state().lesson.as_ref().unwrap().step, 2);
    h.get_by_label("Previous").click();
    h.run_steps(2);
    assert_eq!(h.state().state().lesson.as_ref().unwrap().step, 1);
    h.get_by_label("Close lesson").click();
    h.run_steps(2);
    assert!(
        h.state().state().lesson.as_ref().is_none()
            && h.state().state().highlight.as_ref().is_none()
    );
    h.get_by_label("Lessons").click();
    h.run_steps(2);
    for (name, _) in BUILTIN {
        let l = Lesson::load(name).unwrap();
        h.get_by_label(&format!("{} ({name})", l.title));
    }
    h.get_by_label(&format!("{} (crack)", Lesson::load("crack").unwrap().title))
        .click();
    h.run_steps(2);
    let p = h
        .state()
        .state()
        .lesson
        .as_ref()
        .expect("opened from the menu");
    assert_eq!((p.lesson.name.as_str(), p.step), ("crack", 0));
}

#[test]
fn gearscope_lessons_lists_them_and_app_refuses_an_unknown_one() {
    let o = common::gearscope(&["lessons"]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for (name, _) in BUILTIN {
        assert!(text.contains(name), "{name} missing from:\n{text}");
    }
    let o = common::gearscope(&["lessons", "sun-planet-ring"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success()
            && text.contains("step 3: a ring tooth: f_rf")
            && text.contains("gearscope app --lesson sun-planet-ring --step 3"),
        "{text}"
    );
    // Exit 2, naming the bad value and what there is, before any window opens.
    let o = common::gearscope(&["app", "--lesson", "gears"]);
    let err = common::stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("no lesson `gears`") && err.contains("stiffness, broken-tooth, sidebands"),
        "{err}"
    );
    let o = common::gearscope(&["app", "--lesson", "crack", "--step", "9"]);
    let err = common::stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--step 9") && err.contains("1..=3"), "{err}");
    let o = common::gearscope(&["lessons", "gears"]);
    assert_eq!(o.status.code(), Some(2));
}

/// Every lesson's first step renders in the window (1280×800, the tiles, the lesson's
/// panel over them): the step's run simulated to its stop time, its playhead placed, its
/// views drawn; one snapshot a lesson (`tests/snapshots/lesson_NAME.png`).
#[test]
fn every_lessons_first_step_renders() {
    use common::kit::{renderer, snap_options};
    // One result for all (kittest: snapshots updated together, failures reported at once).
    let mut results = egui_kittest::SnapshotResults::new();
    for (name, _) in BUILTIN {
        let lesson = Lesson::load(name).unwrap_or_else(|e| panic!("{e}"));
        let mut e = Explorer::new(lesson.steps[0].settings.clone(), false, || {}).unwrap();
        e.open_lesson(lesson.clone(), 0);
        e.live_options_mut().debug_overlay = false;
        common::finish_run(&mut e, Duration::from_secs(300));
        // The step's playhead, once the run is past it.
        e.pump();
        if let Some(t) = lesson.steps[0].view.playhead_s {
            assert_eq!(e.state().playback.time_s, t, "{name}");
        }
        let mut h = Harness::builder()
            .with_size([1280.0, 800.0])
            .renderer(renderer())
            .build_ui(move |ui| e.ui(ui));
        h.run_steps(4);
        h.get_by_label_contains(&lesson.title);
        results
            .add(h.try_snapshot_options(format!("lesson_{name}"), &snap_options([1280.0, 800.0])));
    }
}
