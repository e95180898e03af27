//! `gearscope load-sharing`: each planet's share of the load and K_γ, quasi-static and
//! over a run.

use gearscope::dynamics::load_sharing::{LoadShareMeter, quasi_static};
use gearscope::dynamics::{RunConfig, Simulation, Verdict};
use gearscope::gearset::Sampling;

use super::args::{PresetArgs, positive, speed, usage, with_errors, with_friction};
use super::verdict::InvalidRun;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    preset: PresetArgs,
    /// Carrier set speed, rpm (the loads of Eqs. 15-16 at it).
    #[arg(long, default_value_t = 237.0, value_parser = speed, allow_negative_numbers = true)]
    speed: f64,
    /// A manufacturing error, repeatable (as simulate's --error), added to the preset's.
    #[arg(long = "error", value_name = "SPEC")]
    errors: Vec<String>,
    /// Tooth friction coefficient of the --duration run (as simulate's --friction); the
    /// quasi-static shares are frictionless.
    #[arg(long, value_name = "MU", allow_negative_numbers = true)]
    friction: Option<f64>,
    /// Also simulate this long, s, and report the shares of the mean and the peak of each
    /// planet's sun-mesh force over the second half of the run (the start-up left out).
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Print JSON: {"load_share": [...], "k_gamma": K, "forces_n": [...],
    /// "unloaded_planets": [...]} and with
    /// --duration "run": {"verdict", "load_share_mean", "load_share_peak", "k_gamma_mean",
    /// "k_gamma_peak", "from_s", "to_s"} (an invalid run exits 3).
    #[arg(long)]
    json: bool,
}

#[derive(serde::Serialize)]
struct RunShares {
    /// The run's validity verdict over the window (an invalid run is an error, exit 3).
    verdict: String,
    load_share_mean: Vec<f64>,
    load_share_peak: Vec<f64>,
    k_gamma_mean: f64,
    k_gamma_peak: f64,
    from_s: f64,
    to_s: f64,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let gs = with_friction(
        with_errors(args.preset.load()?, &args.errors)?,
        args.friction,
    )?;
    let (forces, share) = quasi_static(&gs, args.speed).map_err(usage)?;
    let run = match args.duration {
        None => None,
        Some(d) => Some(simulated(&gs, args.speed, d)?),
    };
    // The linear solution holds while every mesh is pressed; a negative force is a planet
    // the errors unload (its teeth apart), where the shares stop being physical.
    let unloaded: Vec<usize> = (0..forces.len())
        .filter(|&n| forces[n] < 0.0)
        .map(|n| n + 1)
        .collect();
    if !unloaded.is_empty() {
        eprintln!(
            "warning: planet(s) {unloaded:?} unloaded: the quasi-static solution puts their sun mesh in tension (teeth apart); the shares past that are not physical (simulate with --contact separation)"
        );
    }
    if args.json {
        let mut v = serde_json::to_value(&share)?;
        v["forces_n"] = serde_json::to_value(&forces)?;
        v["unloaded_planets"] = serde_json::to_value(&unloaded)?;
        if let Some(r) = &run {
            v["run"] = serde_json::to_value(r)?;
        }
        out!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    out!(
        "{} at {} rpm, errors: {}",
        gs.name,
        args.speed,
        gearscope::gearset::errors::describe(&gs.errors)
    );
    out!(
        "  planet   sun-mesh force   L (quasi-static){}",
        if run.is_some() {
            "   L (run mean)   L (run peak)"
        } else {
            ""
        }
    );
    for (n, (f, l)) in forces.iter().zip(&share.load_share).enumerate() {
        let extra = run.as_ref().map_or(String::new(), |r| {
            format!(
                "   {:>12.4}   {:>12.4}",
                r.load_share_mean[n], r.load_share_peak[n]
            )
        });
        out!("  {:>6}   {:>12.3} N   {:>16.4}{extra}", n + 1, f, l);
    }
    out!("  K_gamma = max L = {:.4}", share.k_gamma);
    if let Some(r) = &run {
        out!(
            "  over the run ({:.3}-{:.3} s): K_gamma {:.4} (means), {:.4} (peaks)",
            r.from_s,
            r.to_s,
            r.k_gamma_mean,
            r.k_gamma_peak
        );
    }
    Ok(())
}

/// The shares of a run of `duration_s` s: each planet's mean and peak sun-mesh force over
/// its second half.
fn simulated(
    gs: &gearscope::gearset::GearSet,
    speed_rpm: f64,
    duration_s: f64,
) -> anyhow::Result<RunShares> {
    let mut gs = gs.clone();
    // The forces are read at the samples; the sensor is not.
    gs.sensor.sampling = Sampling::Point;
    let config = RunConfig::paper(speed_rpm);
    config.validate(&gs).map_err(usage)?;
    let samples = config.samples_over(duration_s);
    if samples < 2 {
        return Err(usage(format!(
            "invalid value {duration_s} for --duration: allowed at least two samples ({} s)",
            2.0 / config.sample_rate_hz
        )));
    }
    let n = gs.planet_count();
    let mut sim = Simulation::new(&gs, &config);
    sim.keep_mesh_forces();
    // Judged over the window the shares come from.
    sim.judge_from(duration_s / 2.0);
    let mut meter = LoadShareMeter::new(n);
    let mut from_s = f64::NAN;
    for i in 0..samples {
        sim.next_sample()?;
        if i >= samples / 2 {
            if from_s.is_nan() {
                from_s = sim.time_s();
            }
            meter.add(sim.mesh_forces_n());
        }
    }
    let validity = sim.validity();
    eprintln!("{}", validity.summary());
    if validity.verdict == Verdict::Invalid {
        return Err(InvalidRun(format!(
            "the run is invalid (see the reasons above): its load shares are not reported ({} s from {} rpm)",
            duration_s, speed_rpm
        ))
        .into());
    }
    let (m, pk) = meter
        .shares()
        .expect("at least one sample in the second half");
    Ok(RunShares {
        verdict: validity.verdict.name().to_string(),
        load_share_mean: m.load_share,
        load_share_peak: pk.load_share,
        k_gamma_mean: m.k_gamma,
        k_gamma_peak: pk.k_gamma,
        from_s,
        to_s: sim.time_s(),
    })
}
