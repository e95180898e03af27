//! `gearscope lessons`: the explorer's guided lessons, or one lesson's steps.

use gearscope::app::lesson::{BUILTIN, Lesson};

use super::args::usage;

/// List the explorer's guided lessons, or print one lesson's steps.
///
/// A lesson is a title and steps; each step applies a run (preset, speed, faults,
/// sensor, analysis options), shows some views and says what to notice. Open one with
/// `gearscope app --lesson NAME [--step K]`, or from the explorer's *Lessons* menu; L goes
/// to the next step. A lesson file of your own (`.toml`, the schema of
/// `assets/lessons/`, the guide's "Lessons" page) is taken wherever a name is.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print this lesson's steps: a built-in name or a lesson `.toml` file.
    name: Option<String>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    if let Some(name) = args.name {
        let l = Lesson::load(&name).map_err(usage)?;
        out!("{} ({}): {}", l.title, l.name, l.summary);
        for (k, s) in l.steps.iter().enumerate() {
            out!("");
            out!("step {}: {}", k + 1, s.title);
            out!("  {}", s.text);
            out!("  open: gearscope app --lesson {name} --step {}", k + 1);
        }
        return Ok(());
    }
    for (name, _) in BUILTIN {
        // Loaded whole: a lesson listed here applies every step.
        let l = Lesson::load(name)?;
        out!("{name:<16} {} ({} steps)", l.title, l.steps.len());
        out!("{:<16} {}", "", l.summary);
    }
    Ok(())
}
