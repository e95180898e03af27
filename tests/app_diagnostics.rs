//! The explorer's angle-domain views (issue 13): with *orders* and *TSA* on, the
//! analysis thread gives the run's order spectrum, TSA, indicators and (with the housing
//! sensor) each planet's average; a measured record opened beside the run is order
//! tracked and averaged alike, and the simulation follows its speed.
#![cfg(feature = "gui")]

mod common;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

use gearscope::app::Explorer;
use gearscope::app::measured::{Measured, MeasuredSpec};
use gearscope::app::settings::Settings;
use gearscope::gearset::{Sampling, SensorModel};
use gearscope::io::{AngleSource, Selection};

/// Runs `e` to its stop time and waits for the analysis of its final window.
fn finish(e: &mut Explorer) {
    common::finish_run(e, Duration::from_secs(300));
}

/// 1.6 s at 237 rpm (6.3 carrier revolutions) with p = 1 on planet 1 and the housing
/// sensor, orders and TSA over the newest 4 revolutions.
fn explorer_with_angle_views(duration_s: f64) -> Explorer {
    let settings = Settings {
        duration_s,
        sensor: Some(SensorModel::TransferPath),
        sampling: Some(Sampling::Antialiased),
        ..Settings::default()
    };
    let mut e = Explorer::new(settings, false, || {}).unwrap();
    let live = e.live_options_mut();
    live.orders = true;
    live.tsa = true;
    live.revolutions = 4.0;
    e
}

#[test]
fn orders_and_tsa_views_analyse_the_newest_revolutions() {
    let mut e = explorer_with_angle_views(1.6);
    e.set_running(true);
    finish(&mut e);
    let o = e
        .state()
        .outcome
        .as_ref()
        .expect("an analysis of the final window");
    let d = o
        .run
        .diagnostics
        .as_ref()
        .expect("diagnostics were asked for")
        .as_ref()
        .unwrap();
    // The order axis is the carrier's: the strongest line is the second mesh harmonic's
    // group (2 × 95.96, the model's mesh order, and its carrier sidebands, as Figure R3
    // shows for this sensor), labelled with a 2f_m cursor.
    let top = d
        .order_spectrum_peaks
        .iter()
        .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
        .unwrap();
    assert!(
        (top.order - 2.0 * 95.96).abs() <= 3.0,
        "strongest order {}",
        top.order
    );
    assert!(
        top.label.as_deref().is_some_and(|l| l.starts_with("2f_m")),
        "{top:?}"
    );
    assert!(d.order_envelope.is_some());
    let tsa = d.tsa.as_ref().unwrap();
    assert_eq!(tsa.tsa.len(), 768);
    assert!(d.tsa_indicators.unwrap().rms > 0.0);
    // The housing sensor separates the three planets, each passing the sensor once a
    // revolution: 4 or 5 passes, one a revolution, ±1 at the window's ends.
    assert_eq!(d.planets.len(), 3);
    for p in &d.planets {
        assert!(
            (3..=6).contains(&p.passes),
            "planet {}: {}",
            p.planet,
            p.passes
        );
        assert!(p.indicators.unwrap().fm4.is_finite());
    }
}

/// A record at 180 rpm: a unit sine at carrier order 96 plus 0.5 at order 3, 40 kHz, 3 s,
/// with a time column (so the rate comes from the file).
fn write_record(path: &std::path::Path) {
    let fs = 40_000.0;
    let rev_s = 180.0 / 60.0;
    let mut text = String::from("time_s,accel\n");
    for i in 0..120_000 {
        let t = i as f64 / fs;
        let theta = std::f64::consts::TAU * rev_s * t;
        let x = (96.0 * theta).sin() + 0.5 * (3.0 * theta).cos();
        text.push_str(&format!("{t:.9},{x:.12e}\n"));
    }
    std::fs::write(path, text).unwrap();
}

#[test]
fn a_measured_record_is_analysed_beside_a_run_at_its_speed() {
    let dir = std::env::temp_dir().join(format!("gearscope-app-measured-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("record.csv");
    write_record(&path);
    let m = Measured::open(&MeasuredSpec {
        path: path.clone(),
        selection: Selection {
            channel: None,
            column: Some("accel".into()),
        },
        fs_hz: None,
        angle: AngleSource::Constant(180.0),
    })
    .unwrap();
    assert_eq!(m.fs_hz, 40_000.0);
    let mut e = explorer_with_angle_views(1.8);
    e.set_measured(Some(m));
    // The simulation was set to the record's mean speed and restarted.
    assert!(
        (e.state().applied.set_speed_rpm - 180.0).abs() < 1e-6,
        "{}",
        e.state().applied.set_speed_rpm
    );
    e.set_running(true);
    finish(&mut e);
    let o = e.state().outcome.as_ref().unwrap();
    let measured = o.measured.as_ref().expect("the record was analysed");
    let an = measured.analysis.as_ref().unwrap();
    // The record's window ends at the run's final instant, 1.8 s: 0.5 s of it.
    assert_eq!(an.n_samples, 20_000);
    let d = measured.diagnostics.as_ref().unwrap().as_ref().unwrap();
    // Order 96 of a constant-speed sine: at 96.00 to 0.05 order, amplitude 1 to 2 % (the
    // issue's accuracy on a run-up, here on the explorer's path), order 3 at 0.5.
    let top = d
        .order_spectrum_peaks
        .iter()
        .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
        .unwrap();
    assert!((top.order - 96.0).abs() < 0.05, "{}", top.order);
    assert!((top.amplitude - 1.0).abs() < 0.02, "{}", top.amplitude);
    println!(
        "measured record: order {:.4} amplitude {:.5}",
        top.order, top.amplitude
    );
    let third = d
        .order_spectrum_peaks
        .iter()
        .find(|p| (p.order - 3.0).abs() < 0.05)
        .expect("order 3");
    println!("order 3 amplitude {:.5}", third.amplitude);
    assert!((third.amplitude - 0.5).abs() < 0.01, "{}", third.amplitude);
    // Its TSA: one revolution holding 96 periods of the unit sine; RMS √(1/2 + 1/8).
    let rms = d.tsa_indicators.unwrap().rms;
    assert!((rms - (0.625f64).sqrt()).abs() < 0.01, "{rms}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A file dropped on the window (what winit hands eframe).
#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

/// Runs `h` frame by frame (the analysis thread answers in its own time) until a label
/// containing `text` is shown, for at most 60 s.
fn until_shown(h: &mut Harness<'_>, text: &str) {
    let start = Instant::now();
    while h.query_all_by_label_contains(text).next().is_none() {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "`{text}` never appeared"
        );
        std::thread::sleep(Duration::from_millis(20));
        h.run_steps(1);
    }
}

/// Through the window as a user works it: a finished run, then the *orders* and *TSA*
/// checkboxes clicked in the controls (the spectra become order spectra, the TSA plot
/// appears), then a record dropped on the window (named in the controls, analysed
/// beside the run).
#[test]
fn the_checkboxes_and_a_dropped_record_reach_the_plots() {
    let mut e = explorer_with_angle_views(1.2);
    let live = e.live_options_mut();
    live.orders = false;
    live.tsa = false;
    live.debug_overlay = false;
    e.set_running(true);
    finish(&mut e);
    let dir = std::env::temp_dir().join(format!("gearscope-app-drop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("dropped.csv");
    write_record(&path);
    // Tall enough that the controls need no scrolling.
    let mut h = Harness::builder()
        .with_size([1280.0, 1600.0])
        .build_ui(move |ui| e.ui(ui));
    h.run_steps(2);
    h.get_by_label_contains("Spectrum (Fig. 8)");
    assert!(h.query_by_label_contains("Order spectrum").is_none());
    h.get_by_label("orders").click();
    h.get_by_label("TSA").click();
    until_shown(&mut h, "Order spectrum of the newest");
    until_shown(&mut h, "TSA of the newest");
    until_shown(&mut h, "Planet separation");
    h.input_mut().dropped_files.push(Arc::new(Dropped(path)));
    h.run_steps(1);
    until_shown(&mut h, "dropped.csv (column `accel`)");
    std::fs::remove_dir_all(&dir).unwrap();
}
