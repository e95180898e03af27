//! Exports (issue 40): the *Export* menu writes a plot's data as CSV (every trace, at
//! full resolution over what the plot spans), a plot or the whole window as PNG, and
//! the settings as a preset TOML that `--preset` loads into the same run.
#![cfg(feature = "gui")]

mod common;

use std::path::{Path, PathBuf};
use std::time::Duration;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use gearscope::app::Explorer;
use gearscope::app::settings::Settings;
use gearscope::gearset::{ContactModel, SensorModel};

/// Opens the Export menu and clicks `item`; returns the file written.
fn export(h: &mut Harness<'_, Explorer>, item: &str) -> PathBuf {
    h.get_by_label("Export").click();
    h.run_steps(2);
    h.get_by_label(item).click();
    // A PNG is written when the renderer takes the screenshot (the next frame).
    h.run_steps(3);
    match h.state_mut().export_outcome() {
        Some(Ok(s)) => s.path,
        other => panic!("{item}: {other:?}"),
    }
}

fn png_size(p: &Path) -> (u32, u32) {
    let img = image::open(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    (img.width(), img.height())
}

#[test]
fn plots_windows_and_data_leave_the_window() {
    let dir = tempfile::tempdir().unwrap();
    let settings = Settings {
        duration_s: 0.2,
        analysis_window_s: 0.1,
        compare_healthy: true,
        ..Settings::default()
    };
    let mut e = Explorer::new(settings, false, || {}).unwrap();
    e.set_export_dir(dir.path().join("out"));
    e.set_help(false);
    e.set_running(true);
    common::finish_run(&mut e, Duration::from_secs(120));
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .wgpu()
        .build_ui_state(|ui, e: &mut Explorer| e.ui(ui), e);
    h.run_steps(3);

    // The stiffness data: every sample of the 20-ms span (live: the newest), each mesh.
    let csv = export(&mut h, "stiffness data as CSV");
    assert_eq!(csv, dir.path().join("out/stiffness-1.csv"));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("time_s,k_sp1_n_per_m,k_sp2_n_per_m,k_sp3_n_per_m,k_rp1_n_per_m")
            && header.contains(",healthy_k_sp1_n_per_m"),
        "{header}"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // 20 ms at 40 kHz: 800 samples, give or take the window's two ends.
    assert!((799..=801).contains(&rows.len()), "{}", rows.len());
    let hist = &h.state().state().history;
    let last = hist.times_s.len() - 1;
    let row = rows.last().unwrap();
    assert_eq!(row[0], hist.times_s[last]);
    // Each value as the history holds it (f32, printed in full).
    assert_eq!(row[1], f64::from(hist.stiffness_n_per_m[0][last]));

    // The spectrum data: the bins up to the view's 5 kHz, the run's and the twin's.
    let csv = export(&mut h, "spectrum data as CSV");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        text.starts_with("frequency_hz,amplitude_m_per_s2,healthy_amplitude_m_per_s2\n"),
        "{}",
        &text[..80]
    );
    let last_hz: f64 = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    // 0.1 s of samples: 10-Hz bins (or finer, padded), the last at most 5 kHz.
    assert!(last_hz <= 5000.0 && last_hz > 4980.0, "{last_hz}");

    // The window, and one plot cut out of it (the column's width, the plot's height).
    let png = export(&mut h, "Window as PNG");
    assert_eq!(png_size(&png), (1280, 800));
    let png = export(&mut h, "spectrum plot as PNG");
    let (w, hgt) = png_size(&png);
    assert!(w > 300 && w < 1000 && hgt > 60 && hgt < 400, "{w} x {hgt}");
    // Nothing is overwritten: a second window PNG is numbered 2.
    assert!(export(&mut h, "Window as PNG").ends_with("window-2.png"));
}

/// *Save preset* writes the gear set with every override, its faults and errors; the
/// file loaded with `--preset` (and `--breakage 0`, as its header says) makes the same
/// run: the same gear set (but for its name) and the same faults.
#[test]
fn a_saved_preset_loads_into_the_same_run() {
    let dir = tempfile::tempdir().unwrap();
    let settings = Settings {
        preset: "energy-demo".into(),
        breakage_size: 0.5,
        faulty_planet: 2,
        faulty_tooth: 3,
        faults: vec!["crack@planet1#1,depth=0.5".into()],
        errors: vec![
            "pin@planet1,tangential_um=10".into(),
            "pitch@sun,rms_um=3,seed=4".into(),
        ],
        friction_coeff: Some(0.03),
        noise_m_per_s2_rms: Some(0.2),
        adc_bits: Some(12),
        contact: Some(ContactModel::Separation),
        sensor: Some(SensorModel::Both),
        sensor_angle_deg: Some(45.0),
        beta_s: Some(5e-6),
        set_speed_rpm: 300.0,
        duration_s: 0.05,
        ..Settings::default()
    };
    let original = settings.setup().unwrap();
    let mut e = Explorer::new(settings.clone(), false, || {}).unwrap();
    e.set_export_dir(dir.path().to_path_buf());
    e.set_help(false);
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, e: &mut Explorer| e.ui(ui), e);
    h.run_steps(2);
    let path = export(&mut h, "Save preset (TOML)");
    assert_eq!(path, dir.path().join("energy-demo-saved-1.toml"));
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.contains("# The same run: gearscope app --preset THIS_FILE --breakage 0 --speed 300"),
        "{text}"
    );
    let again = Settings {
        preset: path.display().to_string(),
        breakage_size: 0.0,
        faults: Vec::new(),
        errors: Vec::new(),
        friction_coeff: None,
        noise_m_per_s2_rms: None,
        adc_bits: None,
        contact: None,
        sensor: None,
        sensor_angle_deg: None,
        beta_s: None,
        ..settings
    }
    .setup()
    .unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(again.config, original.config, "the faults and the run");
    let mut gs = again.gear_set.clone();
    assert_eq!(gs.name, "energy-demo-saved");
    // The name and the description say where it came from; the faults it carries are
    // the run's (compared in the config above).
    gs.name = original.gear_set.name.clone();
    gs.description = original.gear_set.description.clone();
    gs.fault_specs = original.gear_set.fault_specs.clone();
    assert_eq!(gs, original.gear_set);
}
