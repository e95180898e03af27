//! The explorer's tiles (issue 40 item 2), as a user works them in the window: a view
//! enlarged to the whole area and restored (the button, Esc), closed and reopened from
//! the *View* menu, a tab dragged to another place, *Reset layout*; the legends are off
//! the curves in the default layout; the control panel's sections fold.

mod common;

use std::time::Duration;

use common::kit::click_at;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use gearscope::app::Explorer;
use gearscope::app::pane::Pane;
use gearscope::app::settings::Settings;

/// A short finished run with the healthy twin (every plot has two traces), at 1280×800.
fn window() -> Harness<'static, Explorer> {
    let settings = Settings {
        duration_s: 0.1,
        analysis_window_s: 0.1,
        compare_healthy: true,
        ..Settings::default()
    };
    let mut e = Explorer::new(settings, true, || {}).unwrap();
    common::finish_run(&mut e, Duration::from_secs(120));
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, e: &mut Explorer| e.ui(ui), e);
    h.run_steps(3);
    h
}

/// The tab bar's button `label` ("enlarge", "close") of the tile whose tab reads `tab`:
/// the one on the tab's row, right of it.
fn tab_button(h: &Harness<'_, Explorer>, tab: &str, label: &str) -> egui::Pos2 {
    let t = h.get_by_label(tab).rect();
    h.get_all_by_label(label)
        .map(|n| n.rect())
        .filter(|r| (r.center().y - t.center().y).abs() < 8.0 && r.left() > t.right())
        .min_by(|a, b| a.left().total_cmp(&b.left()))
        .unwrap_or_else(|| panic!("no {label} button beside the {tab} tab"))
        .center()
}

const STIFFNESS: &str = "Mesh stiffness (Fig. 3)";
const SPECTRUM: &str = "Spectrum (Fig. 8)";

/// Enlarged, the spectrum fills the central area (its caption starts at the panel's left
/// edge, the other plots are not drawn); *restore* and Esc bring the tiles back.
#[test]
fn a_view_is_enlarged_and_restored() {
    let mut h = window();
    let tiled = h.get_by_label_contains(SPECTRUM).rect();
    let gears = h.get_by_label("Gears").rect();
    // Tiled, the spectrum sits right of the gears.
    assert!(tiled.left() > gears.right(), "{tiled:?} {gears:?}");
    let at = tab_button(&h, "Spectrum", "enlarge");
    click_at(&mut h, at);
    assert_eq!(h.state().layout().enlarged(), Some(Pane::Spectrum));
    let big = h.get_by_label_contains(SPECTRUM).rect();
    assert!(big.left() < gears.left() + 20.0, "{big:?}");
    assert!(h.query_by_label_contains(STIFFNESS).is_none());
    h.get_by_label("restore").click();
    h.run_steps(2);
    assert_eq!(h.state().layout().enlarged(), None);
    h.get_by_label_contains(STIFFNESS);
    // Esc restores too.
    let at = tab_button(&h, "Envelope spectrum", "enlarge");
    click_at(&mut h, at);
    assert_eq!(h.state().layout().enlarged(), Some(Pane::Envelope));
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert_eq!(h.state().layout().enlarged(), None);
    h.get_by_label_contains(SPECTRUM);
}

/// *close* hides a view, the *View* menu's checkbox brings it back; a view with a flag
/// (the TSA) follows it; *Reset layout* brings every view back.
#[test]
fn views_close_and_reopen_from_the_view_menu() {
    let mut h = window();
    let at = tab_button(&h, "Waveform", "close");
    click_at(&mut h, at);
    assert!(!h.state().layout().is_open(Pane::Waveform));
    assert!(h.query_by_label_contains("Ring sensor (Fig. 7)").is_none());
    h.get_by_label("View").click();
    h.run_steps(3);
    h.get_by_label("Waveform").click();
    h.run_steps(2);
    assert!(h.state().layout().is_open(Pane::Waveform));
    h.get_by_label_contains("Ring sensor (Fig. 7)");
    // The TSA's tile opens with its flag: the analysis computes it from then on.
    assert!(!h.state().state().live.tsa);
    h.get_by_label("TSA").click();
    h.run_steps(2);
    assert!(h.state().state().live.tsa);
    assert!(h.state().layout().is_open(Pane::Tsa));
    // Closed again and reset.
    let at = tab_button(&h, "Mesh stiffness", "close");
    click_at(&mut h, at);
    assert!(!h.state().layout().is_open(Pane::Stiffness));
    h.get_by_label("View").click();
    h.run_steps(3);
    h.get_by_label("Reset layout").click();
    h.run_steps(2);
    let l = h.state().layout();
    assert!(l.is_open(Pane::Stiffness) && !l.is_open(Pane::Tsa));
    assert!(!h.state().state().live.tsa);
}

/// A tab dragged onto the gears' tile lands there: the envelope spectrum moves from
/// the right-hand column to the left half of the window.
#[test]
fn a_tab_is_dragged_to_another_tile() {
    let mut h = window();
    let from = h.get_by_label("Envelope spectrum").rect().center();
    // The middle of the gears' tile, under its tab.
    let gears = h.get_by_label("Gears").rect();
    let to = egui::pos2(gears.left() + 190.0, gears.bottom() + 250.0);
    h.hover_at(from);
    h.event(egui::Event::PointerButton {
        pos: from,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    h.run_steps(1);
    // In steps, as a hand moves it.
    for k in 1..=10 {
        h.hover_at(from + (to - from) * (k as f32 / 10.0));
        h.run_steps(1);
    }
    h.run_steps(3);
    h.event(egui::Event::PointerButton {
        pos: to,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    h.run_steps(3);
    let moved = h.get_by_label_contains("Envelope spectrum (Fig. 9)").rect();
    assert!(
        moved.center().x < 640.0,
        "the envelope spectrum is still at {moved:?}"
    );
}

/// The legends are off in the default layout: no legend entry is drawn in any plot
/// (egui_plot draws them over the right of the curves); the checkbox draws them.
#[test]
fn no_legend_is_drawn_over_the_curves_by_default() {
    let mut h = window();
    // The traces' names, as a legend would list them.
    for name in ["healthy twin", "planet 1 sun", "faulty run"] {
        assert!(
            h.query_by_label(name).is_none(),
            "a legend entry `{name}` is drawn"
        );
    }
    h.state_mut().live_options_mut().legends = true;
    h.run_steps(2);
    let entry = h.get_all_by_label("healthy twin").next().map(|n| n.rect());
    assert!(entry.is_some(), "with legends on, the entries are drawn");
}

/// The control panel's sections fold: *Model* is closed at the start (its dt field is
/// not drawn) and opens with a click.
#[test]
fn the_control_sections_fold() {
    let mut h = window();
    h.get_by_label("Run");
    assert!(h.query_by_label_contains("mass matrix").is_none());
    h.get_by_label("Model").click();
    h.run_steps(2);
    h.get_by_label_contains("mass matrix");
}
