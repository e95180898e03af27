//! Helpers shared by the end-to-end CLI tests.

// Each test crate that includes this module uses only some of the helpers.
#![allow(dead_code)]

pub mod display;
#[cfg(feature = "gui")]
pub mod kit;

use std::process::{Command, Output};

/// Waits until the running explorer `e` halts other than paused (each wait up to
/// `timeout`) and asserts that it reached its stop time (a failed run fails the test
/// instead of being waited on again).
#[cfg(feature = "gui")]
pub fn finish_run(e: &mut gearscope::app::Explorer, timeout: std::time::Duration) {
    use gearscope::app::worker::Halt;
    let halt = loop {
        match e.wait_for_halt(timeout) {
            Some(Halt::Paused) | None => continue,
            h => break h,
        }
    };
    assert_eq!(halt, Some(Halt::Finished));
}

/// Runs the `gearscope` binary with `args`.
pub fn gearscope(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .output()
        .expect("runs")
}

/// The command's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A preset whose drive torque (1e300 N m/rpm) makes every run overflow at once.
pub fn diverging_preset(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("wild.toml");
    let text = gearscope::gearset::BUILTIN[0].1.replace(
        "drive_torque_n_m_per_rpm = 0.1",
        "drive_torque_n_m_per_rpm = 1e300",
    );
    std::fs::write(&path, text).unwrap();
    path
}

/// Starts `gearscope args`, sends it SIGINT after `ms` milliseconds, and waits for it.
pub fn interrupt_after(args: &[&str], ms: u64) -> Output {
    let child = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("runs");
    std::thread::sleep(std::time::Duration::from_millis(ms));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    child.wait_with_output().expect("exits")
}

/// Deterministic Gaussian noise (xorshift + Box–Muller), so tests are repeatable.
pub fn noise(n: usize, sigma: f64, mut seed: u64) -> Vec<f64> {
    let mut uni = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            sigma * (-2.0 * uni().max(1e-300).ln()).sqrt() * (std::f64::consts::TAU * uni()).cos()
        })
        .collect()
}

/// `gearscope analyze --input PATH --json EXTRA…`, which must succeed, as JSON.
pub fn analyze_json(path: &std::path::Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["analyze", "--input", path.to_str().unwrap(), "--json"];
    args.extend_from_slice(extra);
    let o = gearscope(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// `secs` s of `gs` at 237 rpm, anti-aliased, the samples after 1 s (past the start-up).
pub fn run_237(gs: &gearscope::gearset::GearSet, secs: f64) -> Vec<gearscope::dynamics::Sample> {
    let mut gs = gs.clone();
    gs.sensor.sampling = gearscope::gearset::Sampling::Antialiased;
    let config = gearscope::dynamics::RunConfig::paper(237.0);
    config.validate(&gs).unwrap();
    let mut sim = gearscope::dynamics::Simulation::new(&gs, &config);
    (0..(secs * 40_000.0) as usize)
        .map(|_| sim.next_sample().unwrap())
        .filter(|s| s.time_s > 1.0)
        .collect()
}
