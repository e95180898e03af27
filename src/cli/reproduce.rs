//! `gearscope reproduce`: the paper's study, figures and claim-by-claim report.

use std::path::PathBuf;

use gearscope::report::{Study, reproduce};

use super::args::{jobs, out_folder};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder (created): PNG figures, sweep.csv, report.md.
    #[arg(long)]
    out: PathBuf,
    /// Shorter runs on a smaller grid (for CI): every figure and verdict, not the paper's settings.
    #[arg(long)]
    quick: bool,
    /// Parallel simulations (default: one per core).
    #[arg(long)]
    jobs: Option<usize>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let jobs = jobs(args.jobs)?;
    out_folder(&args.out)?;
    let study = if args.quick {
        Study::quick(jobs)
    } else {
        Study::paper(jobs)
    };
    let points = study.grid.breakages.len() * study.grid.speeds_rpm.len();
    let per_point = (study.sweep.duration_s * study.sweep.sample_rate_hz).round() as u64;
    let bar = indicatif::ProgressBar::new(points as u64 * per_point);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "reproduce: sweep of {points} runs [{{bar:40}}] {{percent:>3}}% ETA {{eta}}"
        ))?
        .progress_chars("=> "),
    );
    let summary = reproduce(&args.out, study, &|k| bar.inc(k))?;
    bar.finish_and_clear();
    for f in &summary.files {
        out!("{}", f.display());
    }
    eprintln!(
        "sweep {:.1} s; report: {} reproduced, {} differ, {} unresolved -> {}",
        summary.sweep_seconds,
        summary.reproduced,
        summary.differs,
        summary.unresolved,
        args.out.join("report.md").display()
    );
    Ok(())
}
