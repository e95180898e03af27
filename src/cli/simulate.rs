//! `gearscope simulate`: the dynamic run, streamed to CSV or WAV.

use std::path::PathBuf;

use gearscope::dynamics::Simulation;
use gearscope::io::{Format, SampleWriter};

use super::args::{PresetArgs, RunArgs, check_output_dir, progress, usage};
use super::interrupt::{self, Interrupted};
use super::verdict::{ConvergenceArgs, VerdictArgs, analyze_from};
use gearscope::dynamics::load_sharing::LoadShareMeter;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    preset: PresetArgs,
    #[command(flatten)]
    run: RunArgs,
    /// Output file: `.csv` (time_s, the sensor columns signal_m_per_s2 and/or
    /// transfer_path_m_per_s2 as --sensor asks, carrier_speed_rpm, then the 2N mesh
    /// stiffness columns) or `.wav` (32-bit float, one channel per sensor, same order).
    #[arg(long)]
    out: PathBuf,
    /// Start of the window the validity verdict judges, s (default: 1 s for runs of at
    /// least 2 s, else the first 20 % of the run skipped).
    #[arg(long, allow_negative_numbers = true)]
    analyze_from: Option<f64>,
    #[command(flatten)]
    verdict: VerdictArgs,
    #[command(flatten)]
    convergence: ConvergenceArgs,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let gs = args.run.gear_set(args.preset.load()?)?;
    let (config, samples) = args.run.config(&gs)?;
    let format = Format::from_path(&args.out).ok_or_else(|| {
        usage(format!(
            "invalid value `{}` for --out: allowed a file ending in .csv or .wav",
            args.out.display()
        ))
    })?;
    check_output_dir(&args.out)?;
    args.verdict.check()?;
    let from = analyze_from(args.analyze_from, args.run.duration)?;
    let gs = super::args::resolve_snr(gs, &config, from, args.run.duration)?;
    let mut writer = SampleWriter::create(
        &args.out,
        format,
        gs.planet_count(),
        config.sample_rate_hz,
        gs.sensor.model,
    )?;
    let mut sim = Simulation::new(&gs, &config);
    sim.judge_from(from);
    // The planets' load shares over the judged window, from the mesh forces at the samples.
    sim.keep_mesh_forces();
    let mut shares = LoadShareMeter::new(gs.planet_count());
    // The analysed window's signal, for the convergence check.
    let mut analysed = Vec::new();
    interrupt::install();
    let bar = progress(samples, "simulate")?;
    for i in 0..samples {
        match sim.next_sample() {
            Ok(s) => {
                writer.write(&s)?;
                if s.time_s >= from {
                    shares.add(sim.mesh_forces_n());
                }
                if args.convergence.check_convergence && s.is_after(from) {
                    // The halved run keeps the samples with the same test.
                    analysed.push(s.analysed(gs.sensor.model));
                }
            }
            Err(e) => {
                bar.abandon();
                writer.finish_incomplete(&e.to_string())?;
                anyhow::bail!(
                    "{e}; the {i} samples before it were written to {} (marked incomplete)",
                    args.out.display()
                );
            }
        }
        if i % 4096 == 0 {
            bar.set_position(i);
            if interrupt::requested() {
                bar.abandon();
                let why = format!("interrupted at t = {:.6} s", sim.time_s());
                writer.finish_incomplete(&why)?;
                return Err(Interrupted(format!(
                    "{why}; the {i} samples before it were written to {} (marked incomplete)",
                    args.out.display()
                ))
                .into());
            }
        }
    }
    bar.finish_and_clear();
    let mut validity = sim.validity();
    // A halved run that cannot run (or diverges) is the verdict's warning, not an error:
    // the run's own output is still finished below.
    let convergence = args.convergence.check(
        &gs,
        &config,
        (args.run.duration, from),
        &analysed,
        &mut validity,
    )?;
    // Only an invalid run is marked in the file (a warning is on stderr and in the JSON),
    // so a warned-about CSV still parses as a plain table.
    if validity.verdict != gearscope::dynamics::Verdict::Invalid {
        writer.finish()?;
    } else {
        writer.finish_marked(&format!(
            "{}: {}",
            validity.verdict.name(),
            validity.reasons.join("; ")
        ))?;
    }
    let t0 = sim
        .state()
        .load_on_since_s
        .map_or("not reached".into(), |t| format!("{t:.4} s"));
    eprintln!(
        "wrote {samples} samples to {} (load on at t0 = {t0})",
        args.out.display()
    );
    if let Some(n) = sim.clipped_values() {
        let adc = gs.daq.adc.expect("an ADC counts clipping");
        eprintln!(
            "measurement chain: the {}-bit ADC (±{} m/s²) clipped {n} of the sensor values{}",
            adc.bits,
            adc.range_m_per_s2,
            if n > 0 { " (raise --adc-range)" } else { "" }
        );
    }
    match shares.shares() {
        Some(_) if validity.verdict == gearscope::dynamics::Verdict::Invalid => {
            eprintln!("load sharing: not reported (the run is invalid, see below)");
        }
        Some((mean, peak)) => eprintln!(
            "load sharing from {} s: L = {:.4?} of the mean sun-mesh forces (K_gamma {:.4}), K_gamma of the peaks {:.4}",
            gearscope::io::text::seconds(from),
            mean.load_share,
            mean.k_gamma,
            peak.k_gamma
        ),
        None => {}
    }
    let delay = sim.sensor_delay_s();
    if delay > 0.0 {
        eprintln!(
            "sensor: {} sampling; its anti-alias filter delays the sensor columns by {:.4} ms against the time stamps and the other columns",
            gs.sensor.sampling.name(),
            delay * 1e3
        );
    }
    let realistic = gs.has_realism();
    args.verdict.report(
        &validity,
        config.set_speed_rpm,
        &args.out,
        realistic.then(|| shares.shares()).flatten(),
        convergence.as_ref(),
    )
}
