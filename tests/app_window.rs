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

#[test]
fn the_window_runs_the_simulation_and_takes_a_screenshot() {
    let display = Display::get();
    let dir = tempfile::tempdir().unwrap();
    let shot = dir.path().join("window.png");
    let stats = dir.path().join("stats.json");
    let xdg = dir.path().join("xdg");
    std::fs::create_dir(&xdg).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(["app", "--run", "--exit-after", "4", "--size", "1024x700"])
        .arg("--screenshot")
        .arg(&shot)
        .arg("--stats-out")
        .arg(&stats)
        .env("DISPLAY", &display.name)
        .env("XDG_RUNTIME_DIR", &xdg)
        .output()
        .unwrap();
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
