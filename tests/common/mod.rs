//! Helpers shared by the end-to-end CLI tests.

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
