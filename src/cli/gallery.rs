//! `gearscope gallery`: one figure per tooth fault (energy-demo at 237 rpm) and a table.

use std::path::PathBuf;

use anyhow::Context;
use gearscope::report::gallery::{
    CASES, CaseRun, GalleryLine, analyse_case, durations, healthy_case, markdown, simulate_case,
    spectra_figure,
};

use super::args::{jobs, out_folder};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder (created): one PNG per case and gallery.md.
    #[arg(long)]
    out: PathBuf,
    /// Shorter runs (1.2 s, analysed from 0.4 s, instead of 5 s from 1 s as the paper): coarser
    /// envelope spectra, the same cases.
    #[arg(long)]
    quick: bool,
    /// Parallel simulations (default: one per core).
    #[arg(long)]
    jobs: Option<usize>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let jobs = jobs(args.jobs)?;
    out_folder(&args.out)?;
    let (duration, _) = durations(args.quick);
    let per_case = (duration * 40_000.0).round() as u64;
    let bar = indicatif::ProgressBar::new(CASES.len() as u64 * per_case);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "gallery: {} cases [{{bar:40}}] {{percent:>3}}% ETA {{eta}}",
            CASES.len()
        ))?
        .progress_chars("=> "),
    );
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("gearscope-gallery-{i}"))
        .build()?;
    // First every run; then each case's analysis, which takes its preset's healthy run.
    let runs: Vec<Result<CaseRun, String>> = pool.install(|| {
        CASES
            .par_iter()
            .map(|&c| simulate_case(c, args.quick, |k| bar.inc(k)))
            .collect()
    });
    bar.finish_and_clear();
    let mut done = Vec::with_capacity(runs.len());
    for (r, c) in runs.into_iter().zip(CASES) {
        done.push(r.map_err(|e| anyhow::anyhow!("gallery case `{}`: {e}", c.0))?);
    }
    let results: Vec<Result<GalleryLine, String>> = pool.install(|| {
        CASES
            .par_iter()
            .zip(&done)
            .map(|(&c, r)| {
                let healthy = healthy_case(c.2).map(|i| &done[i]);
                analyse_case(&args.out, c, r, healthy)
            })
            .collect()
    });
    let mut lines = Vec::new();
    for (r, c) in results.into_iter().zip(CASES) {
        lines.push(r.map_err(|e| anyhow::anyhow!("gallery case `{}`: {e}", c.0))?);
    }
    let spectra = spectra_figure(&args.out, &lines).map_err(|e| anyhow::anyhow!(e))?;
    let md = args.out.join("gallery.md");
    std::fs::write(&md, markdown(&lines, args.quick))
        .with_context(|| format!("cannot write `{}`", md.display()))?;
    for l in &lines {
        out!("{}", l.file.display());
    }
    if let Some(p) = spectra {
        out!("{}", p.display());
    }
    out!("{}", md.display());
    Ok(())
}
