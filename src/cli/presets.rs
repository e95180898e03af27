//! `gearscope presets`: what is built in, and what each preset changed from the paper.

use gearscope::gearset::{BUILTIN, GearSet};

use super::args::usage;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print this preset's TOML (comments and errata included).
    #[arg(long)]
    show: Option<String>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    if let Some(name) = args.show {
        let (_, text) = BUILTIN
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| usage(format!("unknown preset `{name}`; built-in: {}", names())))?;
        crate::cli::output::write(format_args!("{text}"));
        return Ok(());
    }
    for (name, _) in BUILTIN {
        let gs = GearSet::load(name)?;
        out!("{name:<18} {}", gs.description);
        for e in &gs.errata {
            out!(
                "  erratum {}: printed {} -> used {} ({})",
                e.field,
                e.printed,
                e.used,
                e.reason
            );
        }
    }
    Ok(())
}

fn names() -> String {
    BUILTIN
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}
