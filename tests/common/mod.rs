//! Helpers shared by the end-to-end CLI tests.

// Each test crate that includes this module uses only some of the helpers.
#![allow(dead_code)]

use std::process::{Command, Output};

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
