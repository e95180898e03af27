//! Snapshot tests of the explorer, rendered by egui_kittest with wgpu's software adapter
//! (no display needed): the main window at a fixed simulated instant, the gear view with
//! a broken tooth, and the plots. `UPDATE_SNAPSHOTS=1 cargo test --test app_snapshots`
//! rewrites `tests/snapshots/*.png` after an intended change.
#![cfg(feature = "gui")]

mod common;

use std::sync::Arc;
use std::time::Duration;

use common::kit::{renderer, snap_options};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use gearscope::app::Explorer;
use gearscope::app::gear_view::{self, FaultLabel, GearViewInput, GearViewOptions, SensorMark};
use gearscope::app::settings::Settings;
use gearscope::dynamics::{Pose, RunConfig, Simulation};
use gearscope::gearset::geometry::GearShapes;
use gearscope::gearset::{GearSet, SensorModel};
use gearscope::mesh::{Fault, MeshModel};
use gearscope::render::{Scene, View};

/// An explorer on `settings` that has run to its stop time (and finished there).
fn run_to_its_end(settings: Settings) -> Explorer {
    run_configured_to_its_end(settings, |_| {})
}

/// The same, its live options set by `configure` before it starts.
fn run_configured_to_its_end(
    settings: Settings,
    configure: impl FnOnce(&mut Explorer),
) -> Explorer {
    let mut e = Explorer::new(settings, false, || {}).unwrap();
    configure(&mut e);
    e.set_running(true);
    common::finish_run(&mut e, Duration::from_secs(120));
    e
}

/// An explorer that has simulated exactly 0.1 s (p = 1 on planet 1, tooth 1, 237 rpm),
/// analysed it, and shows t = 0.08 s.
fn explorer_at_fixed_instant() -> Explorer {
    let settings = Settings {
        duration_s: 0.1,
        analysis_window_s: 0.1,
        compare_healthy: true,
        ..Settings::default()
    };
    let mut e = run_to_its_end(settings);
    e.live_options_mut().debug_overlay = false;
    e.seek(0.08);
    e
}

#[test]
fn main_window_at_a_fixed_instant() {
    let mut e = explorer_at_fixed_instant();
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .renderer(renderer())
        .build_ui(move |ui| e.ui(ui));
    h.run_steps(4);
    h.snapshot_options("main_window", &snap_options([1280.0, 800.0]));
}

#[test]
fn plots_at_a_fixed_instant() {
    let mut e = explorer_at_fixed_instant();
    let mut h = Harness::builder()
        .with_size([700.0, 760.0])
        .renderer(renderer())
        .build_ui(move |ui| e.plots_ui(ui, 760.0));
    h.run_steps(4);
    h.snapshot_options("plots", &snap_options([700.0, 760.0]));
}

/// The orders and TSA views: 1.2 s (4.7 carrier revolutions) with the housing sensor and
/// the healthy twin, the newest 3 revolutions order tracked; the order spectra, the TSA
/// and the three planets' separated averages.
#[test]
fn plots_with_orders_and_tsa() {
    let settings = Settings {
        duration_s: 1.2,
        analysis_window_s: 0.1,
        compare_healthy: true,
        sensor: Some(SensorModel::TransferPath),
        sampling: Some(gearscope::gearset::Sampling::Antialiased),
        ..Settings::default()
    };
    let mut e = run_configured_to_its_end(settings, |e| {
        let live = e.live_options_mut();
        live.orders = true;
        live.tsa = true;
        live.revolutions = 3.0;
        live.debug_overlay = false;
    });
    e.seek(1.0);
    let mut h = Harness::builder()
        .with_size([700.0, 1100.0])
        .renderer(renderer())
        .build_ui(move |ui| e.plots_ui(ui, 1100.0));
    h.run_steps(4);
    h.snapshot_options("plots_orders_tsa", &snap_options([700.0, 1100.0]));
}

#[test]
fn gear_view_with_a_broken_tooth() {
    // p = 0.6 on planet 1's tooth 3, 2 ms into the run, zoomed on planet 1.
    gear_view_snapshot(
        GearSet::load("yang2017").unwrap(),
        &[Fault::planet_break(0, 3, 0.6)],
        |f| [f.bodies[3][0], f.bodies[3][1]],
        2.5,
        "planet 1, tooth 3 broken (p = 0.6)",
        "gear_view_broken_tooth",
    );
}

#[test]
fn gear_view_draws_cracks_spalls_and_central_faults() {
    // energy-demo: a deep crack on planet 1's tooth 1 (it faces the sun at t = 0), a
    // spall and a break on the sun; zoomed between the sun and planet 1.
    let faults = [
        "crack@planet1#1,depth=0.75",
        "spall@sun#1,start=0.2,length=0.5,width=0.5,depth_mm=0.3",
        "break@sun#3,size=0.5",
    ]
    .map(|s| Fault::parse(s).unwrap());
    gear_view_snapshot(
        GearSet::load("energy-demo").unwrap(),
        &faults,
        |f| [0.55 * f.bodies[3][0], 0.55 * f.bodies[3][1]],
        3.0,
        "crack on planet 1, spall and break on the sun",
        "gear_view_faults",
    );
}

#[test]
fn gear_view_draws_the_transfer_path_sensor_and_its_window() {
    // The housing sensor at 90° (the preset's), its Hann window of ±60° shaded; planet 2
    // (at 120° + the carrier's 2 ms of rotation) is inside the window, ringed by its gain.
    let mut gs = GearSet::load("yang2017").unwrap();
    gs.sensor.model = SensorModel::TransferPath;
    gear_view_snapshot(
        gs,
        &[],
        |_| [0.0, 0.0],
        1.0,
        "transfer-path sensor at 90°, window ±60°",
        "gear_view_sensor",
    );
}

/// A 480 × 480 gear view of `gs` with `faults`, 2 ms into the run, centred by `centre`
/// on the frame and zoomed `zoom` × the fit scale; with the transfer-path sensor drawn
/// when `gs` has one.
fn gear_view_snapshot(
    gs: GearSet,
    faults: &[Fault],
    centre: impl Fn(&gearscope::render::Frame) -> [f64; 2],
    zoom: f64,
    caption: &str,
    name: &str,
) {
    let config = RunConfig {
        speed_profile: None,
        faults: faults.to_vec(),
        ..RunConfig::paper(237.0)
    };
    let mut sim = Simulation::new(&gs, &config);
    for _ in 0..80 {
        sim.next_sample().unwrap();
    }
    let pose = Pose::of(&sim, &gs);
    let scene = Arc::new(Scene::build(&gs, faults));
    let mesh = MeshModel::new(&gs, faults).unwrap();
    let frame = scene.frame(&gs, &mesh, &pose, 1.0);
    let fit = View::fit(scene.extent_m, [480.0, 480.0]);
    let mut options = GearViewOptions {
        view: Some(View {
            centre_m: centre(&frame).into(),
            points_per_m: fit.points_per_m * zoom,
        }),
        ..GearViewOptions::default()
    };
    let labels: Vec<FaultLabel> = faults.iter().map(|f| FaultLabel::of(&gs, f)).collect();
    let caption = caption.to_string();
    let sensor = gs.sensor.model.has_transfer_path().then(|| SensorMark {
        sensor: gs.sensor,
        housing_radius_m: GearShapes::of(&gs).housing_radius_m(),
    });
    let mut h = Harness::builder()
        .with_size([480.0, 480.0])
        .renderer(renderer())
        .build_ui(move |ui| {
            let input = GearViewInput {
                scene: &scene,
                frame: &frame,
                faults: labels.clone(),
                caption: caption.clone(),
                sensor,
                load_share: None,
            };
            gear_view::show(ui, &mut options, &input, egui::vec2(480.0, 480.0));
        });
    h.run_steps(2);
    h.snapshot_options(name, &snap_options([480.0, 480.0]));
}

#[test]
fn hovering_or_clicking_a_time_plot_moves_the_gear_view() {
    let mut e = explorer_at_fixed_instant();
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui(move |ui| e.ui(ui));
    h.run_steps(3);
    h.get_by_label_contains("shown t = 0.080000 s");
    // The stiffness plot spans t = 0.07 … 0.09 s (20 ms around the playhead); a point a
    // fifth of the way in is an instant in [0.07, 0.08).
    let plot = h.get_by_label_contains("Mesh stiffness (Fig. 3)").rect();
    let at = egui::pos2(plot.left() + 90.0 + 0.2 * 470.0, plot.bottom() + 60.0);
    h.hover_at(at);
    h.run_steps(2);
    assert!(h.query_by_label_contains("shown t = 0.080000 s").is_none());
    h.get_by_label_contains("shown t = 0.07");
    // Moving away restores the playhead; a click moves it for good.
    h.hover_at(egui::pos2(5.0, 790.0));
    h.run_steps(2);
    h.get_by_label_contains("shown t = 0.080000 s");
    common::kit::click_at(&mut h, at);
    h.hover_at(egui::pos2(5.0, 790.0));
    h.run_steps(2);
    h.get_by_label_contains("shown t = 0.07");
}

/// The rig with yang2017's light damping flutters: once the run is judged (past 1 s) the
/// banner names the speed swing, and the frequency table calls the stage unstable.
#[test]
fn validity_banner_and_multiplier_name_an_invalid_run() {
    let settings = Settings {
        preset: "rig2017".into(),
        alpha_per_s: Some(0.1256),
        beta_s: Some(2.12e-7),
        // Healthy: with the default p = 1 the fluttering rig diverges (NaN) at 1.24 s.
        breakage_size: 0.0,
        duration_s: 1.5,
        ..Settings::default()
    };
    let mut e = run_to_its_end(settings);
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui(move |ui| e.ui(ui));
    h.run_steps(2);
    h.get_by_label_contains("INVALID");
    h.get_by_label_contains("carrier speed swings");
    h.get_by_label_contains("(UNSTABLE)");
}
