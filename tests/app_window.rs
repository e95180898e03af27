//! The explorer as a user starts it: `gearscope app` opens a real window (under Xvfb when
//! there is no display), simulates, saves a screenshot and its frame statistics, and
//! closes; bad settings are refused before any window opens.
#![cfg(feature = "gui")]

mod common;

use std::process::Command;

use common::display::Display;
use common::{gearscope, stderr};

/// Width and height from a PNG's IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

/// `gearscope app --run --size 1024x700 ARGS PATHS…` on `display`, to its end, with its
/// runtime folder in `dir`.
fn run_app(
    display: &Display,
    dir: &std::path::Path,
    args: &[&str],
    paths: &[(&str, &std::path::Path)],
) -> std::process::Output {
    let xdg = dir.join("xdg");
    std::fs::create_dir(&xdg).unwrap();
    let mut c = Command::new(env!("CARGO_BIN_EXE_gearscope"));
    c.args(["app", "--run", "--size", "1024x700"]).args(args);
    for (option, path) in paths {
        c.arg(option).arg(path);
    }
    c.env("DISPLAY", &display.name)
        .env("XDG_RUNTIME_DIR", &xdg)
        .output()
        .unwrap()
}

#[test]
fn the_window_runs_the_simulation_and_takes_a_screenshot() {
    let display = Display::get();
    let dir = tempfile::tempdir().unwrap();
    let shot = dir.path().join("window.png");
    let stats = dir.path().join("stats.json");
    let out = run_app(
        &display,
        dir.path(),
        &["--exit-after", "4"],
        &[("--screenshot", &shot), ("--stats-out", &stats)],
    );
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status,
        stderr(&out)
    );
    // The screenshot is the whole window, in physical pixels (scale 1 under Xvfb).
    assert_eq!(png_size(&std::fs::read(&shot).unwrap()), (1024, 700));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    // Frames were drawn and the simulation advanced while the window ran (how fast is a
    // benchmark's business; the closing note reports it).
    assert!(s["frames"].as_u64().unwrap() >= 2, "{s}");
    assert!(s["simulated_s"].as_f64().unwrap() > 0.0, "{s}");
    assert!(
        s["ui_cpu_ms_per_frame"]["mean"].as_f64().unwrap() > 0.0,
        "{s}"
    );
    // Freed heap memory is kept between frames on glibc (docs/performance.md; "Freed memory kept for
    // the next frame"), unless the environment sets glibc's own threshold.
    let heap = if !cfg!(all(target_os = "linux", target_env = "gnu")) {
        "unsupported"
    } else if std::env::var_os(gearscope::app::heap::TRIM_THRESHOLD_ENV).is_some() {
        "from_environment"
    } else {
        "kept"
    };
    assert_eq!(s["heap"], heap, "{s}");
}

#[test]
fn bad_settings_are_refused_before_a_window_opens() {
    // No display is needed: validation comes first (exit 2, the value and range named).
    let o = gearscope(&["app", "--breakage", "1.5"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("1.5"), "{}", stderr(&o));
    let o = gearscope(&["app", "--tooth", "99"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("99"), "{}", stderr(&o));
    let o = gearscope(&["app", "--size", "10x10"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("200..=8000"), "{}", stderr(&o));
    let o = gearscope(&["app", "--screenshot", "x.png"]);
    assert_eq!(o.status.code(), Some(2), "--screenshot needs --exit-after");
    let o = gearscope(&["app", "--run", "--paused"]);
    assert_eq!(o.status.code(), Some(2), "--run and --paused conflict");
    // Sensor settings the explorer has no control for name the preset key instead.
    for (option, value, key) in [
        ("--sensor-width", "30", "[sensor] width_deg"),
        ("--mesh-force", "elastic", "[sensor] mesh_force"),
    ] {
        let o = gearscope(&["app", option, value]);
        assert_eq!(o.status.code(), Some(2), "{option}");
        assert!(stderr(&o).contains(key), "{option}: {}", stderr(&o));
    }
    // A measured record is read before the window opens too.
    let o = gearscope(&["app", "--fs", "1000"]);
    assert_eq!(o.status.code(), Some(2), "--fs needs --input");
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.csv");
    let o = gearscope(&["app", "--input", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--input"), "{}", stderr(&o));
    let no_time = dir.path().join("x.csv");
    std::fs::write(&no_time, "x\n1\n2\n").unwrap();
    let o = gearscope(&[
        "app",
        "--input",
        no_time.to_str().unwrap(),
        "--speed",
        "100",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--fs"), "{}", stderr(&o));
    let o = gearscope(&["app", "--input", no_time.to_str().unwrap(), "--fs", "100"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--speed RPM"), "{}", stderr(&o));
}

/// `app --input F` opens the window with the record beside a simulation at the record's
/// speed (a 2-s CSV at 150 rpm with a speed column, as `simulate` writes one).
#[test]
fn a_measured_record_opens_beside_a_run_at_its_speed() {
    let display = Display::get();
    let dir = tempfile::tempdir().unwrap();
    let record = dir.path().join("record.csv");
    let mut text = String::from("time_s,signal_m_per_s2,carrier_speed_rpm\n");
    for i in 0..20_000 {
        let t = f64::from(i) / 10_000.0;
        text += &format!("{t},{},150\n", (std::f64::consts::TAU * 240.0 * t).sin());
    }
    std::fs::write(&record, text).unwrap();
    let stats = dir.path().join("stats.json");
    let out = run_app(
        &display,
        dir.path(),
        &["--exit-after", "3"],
        &[("--input", &record), ("--stats-out", &stats)],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    // The speed column's 150 rpm, integrated and averaged: to rounding.
    assert!(
        (s["set_speed_rpm"].as_f64().unwrap() - 150.0).abs() < 1e-6,
        "{s}"
    );
    assert_eq!(
        s["measured"], "record.csv (column `signal_m_per_s2`)",
        "{s}"
    );
    assert!(s["simulated_s"].as_f64().unwrap() > 0.0, "{s}");
}

#[test]
fn a_screenshot_that_cannot_be_written_fails_the_run() {
    let display = Display::get();
    let dir = tempfile::tempdir().unwrap();
    let xdg = dir.path().join("xdg");
    std::fs::create_dir(&xdg).unwrap();
    // The screenshot path is a folder: the PNG cannot be written there.
    let out = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(["app", "--exit-after", "1", "--size", "640x480"])
        .arg("--screenshot")
        .arg(dir.path())
        .env("DISPLAY", &display.name)
        .env("XDG_RUNTIME_DIR", &xdg)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(
        stderr(&out).contains(&dir.path().display().to_string()),
        "{}",
        stderr(&out)
    );
}

/// `--paused` holds a lesson's step too: the step's run (the stiffness lesson's, 0.6 s)
/// is set up and not run. Paused a frame after the step starts it, the thread may have
/// stepped one batch (15 ms of wall time, about 25 ms simulated at 1.6× real time); a
/// step left running would reach its 0.6 s within the 3-s window (1.5× real time).
#[test]
fn paused_holds_a_lessons_step() {
    let display = Display::get();
    let dir = tempfile::tempdir().unwrap();
    let stats = dir.path().join("stats.json");
    let xdg = dir.path().join("xdg");
    std::fs::create_dir(&xdg).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args([
            "app",
            "--lesson",
            "stiffness",
            "--paused",
            "--size",
            "1024x700",
        ])
        .args(["--exit-after", "3", "--stats-out"])
        .arg(&stats)
        .env("DISPLAY", &display.name)
        .env("XDG_RUNTIME_DIR", &xdg)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    let simulated = s["simulated_s"].as_f64().unwrap();
    assert!(simulated < 0.2, "simulated {simulated} s while paused: {s}");
}
