//! Command-line interface: one module per command, each `run(args) -> anyhow::Result<()>`.

#[macro_use]
mod output;

mod analyze;
#[cfg(feature = "gui")]
mod app;
mod args;
mod campbell;
mod compare;
mod diagnostics;
mod frequencies;
mod gallery;
mod interrupt;
#[cfg(feature = "gui")]
mod lessons;
mod load_sharing;
mod modes;
mod parse;
mod presets;
#[cfg(feature = "record")]
mod record;
mod reproduce;
mod simulate;
mod stability;
mod stiffness;
mod sweep;
mod verdict;

use clap::{Parser, Subcommand};

pub use args::UsageError;
pub use interrupt::Interrupted;
pub use verdict::InvalidRun;

/// gearscope: see how a broken planet tooth shakes a planetary gearbox.
///
/// Reproduces Yang, Jiang & Han (2017): an 18-DOF lumped-parameter planetary stage with
/// time-varying mesh stiffness and a broken planet tooth of size p, integrated by implicit
/// Newmark at 1 µs and sampled by a virtual ring sensor at 40 kHz.
#[derive(Debug, Parser)]
#[command(name = "gearscope", version, about, long_about = None)]
pub struct Cli {
    /// With no command: the desktop explorer (`app`), when built with the `gui` feature.
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Open the desktop explorer: animated gears, live simulation, linked plots (the default).
    #[cfg(feature = "gui")]
    App(Box<app::Args>),
    /// Characteristic frequencies (f_c, f_s, f_p, f_m) at a carrier speed (Tables 3, 4).
    Frequencies(frequencies::Args),
    /// Natural frequencies at mean mesh stiffness (Table 2) and the rigid-mode inertia.
    Modes(modes::Args),
    /// Each planet's share of the load L_n = N F_n / sum F and K_gamma = max L_n,
    /// quasi-static (mean mesh stiffness) and, with --duration, over a run.
    LoadSharing(load_sharing::Args),
    /// Mesh stiffness of every mesh at constant speed, rigid kinematics (Figs. 3–5), to CSV.
    Stiffness(stiffness::Args),
    /// Run the dynamic simulation and write the ring sensor signal (CSV or WAV).
    Simulate(simulate::Args),
    /// Run the simulation and log it to a Rerun recording (.rrd) or a running viewer.
    #[cfg(feature = "record")]
    Record(record::Args),
    /// RMS, spectrum and envelope spectrum of a simulated or measured signal (WAV/CSV).
    Analyze(analyze::Args),
    /// Run a breakage × speed grid in parallel (the paper's 56 runs by default), or merge shards.
    Sweep(sweep::Args),
    /// The Campbell diagram of a run-up: spectrogram against carrier speed with the mesh
    /// orders and natural frequencies over it (PNG).
    Campbell(campbell::Args),
    /// Compare two recordings (.rrd) or two CSV outputs within a tolerance: what differs,
    /// by how much and where; exit 0 when all match, 1 when something differs, 2 when a
    /// file is unreadable or the two are incompatible.
    Compare(compare::Args),
    /// Parametric stability: Floquet multipliers at a speed, or a stability map over a range.
    Stability(stability::Args),
    /// Rerun the paper's study: figures (PNG), Tables 2-3 and a claim-by-claim report.md.
    Reproduce(reproduce::Args),
    /// A fault gallery for teaching: crack, spall and breakage on a planet, sun and ring
    /// tooth (energy-demo, 237 rpm): one PNG per case and gallery.md.
    Gallery(gallery::Args),
    /// List the built-in presets, or print one (with its errata).
    Presets(presets::Args),
    /// List the explorer's guided lessons, or print one lesson's steps.
    #[cfg(feature = "gui")]
    Lessons(lessons::Args),
}

/// Runs the parsed command.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    let Some(command) = cli.command else {
        return no_command();
    };
    match command {
        #[cfg(feature = "gui")]
        Command::App(a) => app::run(*a),
        Command::Frequencies(a) => frequencies::run(a),
        Command::Modes(a) => modes::run(a),
        Command::LoadSharing(a) => load_sharing::run(a),
        Command::Stiffness(a) => stiffness::run(a),
        Command::Simulate(a) => simulate::run(a),
        #[cfg(feature = "record")]
        Command::Record(a) => record::run(a),
        Command::Analyze(a) => analyze::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Campbell(a) => campbell::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Stability(a) => stability::run(a),
        Command::Reproduce(a) => reproduce::run(a),
        Command::Gallery(a) => gallery::run(a),
        #[cfg(feature = "gui")]
        Command::Lessons(a) => lessons::run(a),
        Command::Presets(a) => presets::run(a),
    }
}

#[cfg(feature = "gui")]
fn no_command() -> anyhow::Result<()> {
    app::run(app::Args::default())
}

#[cfg(not(feature = "gui"))]
fn no_command() -> anyhow::Result<()> {
    without_explorer(&mut std::io::stdout())
}

/// Without the explorer there is nothing to do by default: the help on `out`, and a usage
/// error (exit 2) that says why. Compiled in the headless build, and in the tests of
/// every build (the default build's CI tests it here; the headless build is checked by
/// clippy, not tested).
#[cfg(any(test, not(feature = "gui")))]
fn without_explorer(out: &mut impl std::io::Write) -> anyhow::Result<()> {
    use clap::CommandFactory;
    write!(out, "{}", Cli::command().render_help())?;
    Err(args::usage(
        "no command given (this build has no desktop explorer: the `gui` feature is off)",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The headless build's answer to no command: the help (naming the commands), then a
    /// usage error, exit status 2, that names the missing feature.
    #[test]
    fn without_the_explorer_no_command_prints_help_and_a_usage_error() {
        let mut out = Vec::new();
        let e = without_explorer(&mut out).unwrap_err();
        let help = String::from_utf8(out).unwrap();
        assert!(
            help.contains("simulate") && help.contains("analyze"),
            "{help}"
        );
        assert!(e.is::<UsageError>(), "{e}");
        assert!(e.to_string().contains("`gui` feature is off"), "{e}");
    }
}
