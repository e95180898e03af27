//! `gearscope stability`: Floquet multipliers of the linearised, mesh-periodic model at
//! constant speed, one speed or a stability map over a range.

use std::path::PathBuf;

use gearscope::dynamics::{Stability, crossings, natural_frequencies, stability};
use gearscope::report::draw_stability_map;
use rayon::prelude::*;

use super::args::{PresetArgs, check_output_dir, positive, speed, usage};

#[derive(Debug, clap::Args)]
#[command(
    long_about = "Parametric stability of the healthy stage at constant carrier speed: the \
    Floquet multipliers of the linearised, mesh-periodic model (no load, linear contact, \
    rigid-body mode excluded), computed by stepping the project's Newmark kernel over one \
    mesh period from 2D perturbed states. Stable when every |multiplier| <= 1: a run at that \
    speed settles; unstable means the time-varying mesh stiffness pumps energy into a mode \
    faster than the damping removes it, and a simulation grows until something nonlinear \
    (speed, contact) stops it."
)]
pub struct Args {
    #[command(flatten)]
    preset: PresetArgs,
    /// One carrier speed, rpm.
    #[arg(long, value_parser = speed, allow_negative_numbers = true, conflicts_with = "speeds", required_unless_present = "speeds")]
    speed: Option<f64>,
    /// A range LO:HI:STEP in rpm for a stability map (e.g. 50:350:5).
    #[arg(long)]
    speeds: Option<String>,
    /// The map as PNG (with --speeds): largest |multiplier| vs speed, unstable ranges
    /// shaded, mesh harmonics meeting natural frequencies marked.
    #[arg(long, requires = "speeds")]
    out: Option<PathBuf>,
    #[arg(long, value_name = "MU", help = super::args::FRICTION_HELP, allow_negative_numbers = true)]
    friction: Option<f64>,
    /// Newmark time step, s (at most; the period is split into whole steps).
    #[arg(long, default_value_t = 1e-6, value_parser = positive, allow_negative_numbers = true)]
    dt: f64,
    /// Threads for a map (default: one per core).
    #[arg(long)]
    jobs: Option<usize>,
    /// Print JSON: max_multiplier, stable, speed_rpm (and for a map: points,
    /// unstable_ranges_rpm, crossings).
    #[arg(long)]
    json: bool,
}

/// `LO:HI:STEP` in rpm, each > 0, LO <= HI, at most 10 000 speeds.
fn speed_range(s: &str) -> anyhow::Result<Vec<f64>> {
    let bad = |why: &str| usage(format!("invalid value `{s}` for --speeds: {why}"));
    let parts: Vec<&str> = s.split(':').collect();
    let [lo, hi, step] = parts[..] else {
        return Err(bad("expected LO:HI:STEP in rpm, e.g. 50:350:5"));
    };
    let num = |x: &str| -> anyhow::Result<f64> {
        let v: f64 = x.trim().parse().map_err(|_| bad("not three numbers"))?;
        if v.is_finite() && v > 0.0 && v <= 100_000.0 {
            Ok(v)
        } else {
            Err(bad("each of LO, HI, STEP must be in (0, 100000]"))
        }
    };
    let (lo, hi, step) = (num(lo)?, num(hi)?, num(step)?);
    if lo > hi {
        return Err(bad("LO must not exceed HI"));
    }
    let n = ((hi - lo) / step + 1e-9).floor() as usize + 1;
    if n > 10_000 {
        return Err(bad("more than 10000 speeds; use a larger STEP"));
    }
    Ok((0..n).map(|i| lo + i as f64 * step).collect())
}

/// Speed ranges (rpm) of consecutive unstable points, each widened to half the spacing.
fn unstable_ranges(points: &[Stability]) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    for (i, p) in points.iter().enumerate() {
        if p.stable {
            continue;
        }
        let prev_unstable = i > 0 && !points[i - 1].stable;
        match out.last_mut() {
            Some(r) if prev_unstable => r[1] = p.speed_rpm,
            _ => out.push([p.speed_rpm, p.speed_rpm]),
        }
    }
    out
}

fn describe(name: &str, s: &Stability) -> String {
    format!(
        "{name} at {} rpm: {}, largest |multiplier| {:.6} per mesh period ({:.3} ms, {} \
         steps): the least damped motion {} at {:.3} 1/s",
        s.speed_rpm,
        if s.stable { "stable" } else { "UNSTABLE" },
        s.max_multiplier,
        1e3 * s.mesh_period_s,
        s.steps,
        if s.growth_rate_per_s > 0.0 {
            "grows"
        } else {
            "decays"
        },
        s.growth_rate_per_s.abs()
    )
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let gs = super::args::with_friction(args.preset.load()?, args.friction)?;
    if let Some(rpm) = args.speed {
        let s = stability(&gs, rpm, args.dt).map_err(usage)?;
        if args.json {
            out!("{}", serde_json::to_string_pretty(&s)?);
        } else {
            out!("{}", describe(&gs.name, &s));
        }
        return Ok(());
    }
    let speeds = speed_range(args.speeds.as_deref().unwrap_or_default())?;
    if let Some(out) = &args.out {
        check_output_dir(out)?;
    }
    let jobs = args.jobs.unwrap_or_else(rayon::current_num_threads).max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("gearscope-stability-{i}"))
        .build()?;
    let bar = indicatif::ProgressBar::new(speeds.len() as u64);
    let points: Vec<Stability> = pool.install(|| {
        speeds
            .par_iter()
            .map(|&rpm| {
                let r = stability(&gs, rpm, args.dt);
                bar.inc(1);
                r
            })
            .collect::<Result<_, _>>()
    })?;
    bar.finish_and_clear();
    let modes = natural_frequencies(&gs, gs.mass_matrix, 0.0)?;
    let natural: Vec<f64> = modes.all.iter().map(|m| m.0).collect();
    let (lo, hi) = (speeds[0], speeds[speeds.len() - 1]);
    let cross = crossings(&gs, &natural, lo, hi, 4);
    let ranges = unstable_ranges(&points);
    if let Some(out) = &args.out {
        draw_stability_map(out, &gs.name, &points, &cross).map_err(anyhow::Error::msg)?;
    }
    if args.json {
        let j = serde_json::json!({
            "preset": gs.name,
            "points": points,
            "unstable_ranges_rpm": ranges,
            "crossings": cross,
        });
        out!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        for s in &points {
            out!("{}", describe(&gs.name, s));
        }
        if ranges.is_empty() {
            out!("stable at every speed from {lo} to {hi} rpm");
        } else {
            let list: Vec<String> = ranges
                .iter()
                .map(|r| format!("{}-{} rpm", r[0], r[1]))
                .collect();
            out!("UNSTABLE at {}", list.join(", "));
        }
    }
    if let Some(out) = &args.out {
        eprintln!("wrote the stability map to {}", out.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_parse_and_refuse() {
        assert_eq!(speed_range("50:60:5").unwrap(), vec![50.0, 55.0, 60.0]);
        assert_eq!(speed_range("237:237:1").unwrap(), vec![237.0]);
        for bad in ["50:40:5", "50:60", "a:b:c", "0:10:1", "1:100000:0.001"] {
            let e = speed_range(bad).unwrap_err().to_string();
            assert!(e.contains(bad), "{e}");
        }
    }
}
