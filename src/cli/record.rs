//! `gearscope record`: a run logged to a Rerun `.rrd` file (or a running viewer).

use std::path::PathBuf;

use anyhow::Context;
use gearscope::dynamics::load_sharing::LoadShareMeter;
use gearscope::dynamics::{Pose, RunConfig, Sample, Simulation};
use gearscope::gearset::GearSet;
use gearscope::mesh::{MeshKind, MeshModel};
use gearscope::record::{RecordOptions, Recorder};

use super::args::{PresetArgs, RunArgs, check_output_dir, positive, progress, usage};
use super::interrupt::{self, Interrupted};
use super::parse::band_choice;
use super::verdict::{ConvergenceArgs, VerdictArgs, analyze_from};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    preset: PresetArgs,
    #[command(flatten)]
    run: RunArgs,
    /// Output file (.rrd). Give this or --connect.
    #[arg(long, required_unless_present = "connect", conflicts_with = "connect")]
    out: Option<PathBuf>,
    /// Stream into a running viewer instead, e.g. rerun+http://127.0.0.1:9876/proxy.
    #[arg(long)]
    connect: Option<String>,
    /// Only the mesh stiffness at constant speed (rigid kinematics) and the animation;
    /// no dynamics, no sensor signal.
    #[arg(long, conflicts_with = "check_convergence")]
    stiffness_only: bool,
    /// Animation frames per second of simulated time.
    #[arg(long, default_value_t = 500.0, value_parser = positive, allow_negative_numbers = true)]
    animation_rate: f64,
    /// Start of the analysed window for the final spectra and the validity verdict, s
    /// (default: 1 s for runs of at least 2 s, else the first 20 % of the run skipped).
    #[arg(long, allow_negative_numbers = true)]
    analyze_from: Option<f64>,
    /// Demodulation band `LO:HI` in Hz, or `auto`.
    #[arg(long, default_value = "1700:2500")]
    band: String,
    /// The recording's id (default: derived from the run's settings, so the same run
    /// always gets the same id and the same file content).
    #[arg(long)]
    recording_id: Option<String>,
    #[command(flatten)]
    verdict: VerdictArgs,
    #[command(flatten)]
    convergence: ConvergenceArgs,
}

fn parameters(gs: &GearSet, a: &Args, config: &RunConfig, id: &str, from: f64) -> String {
    let from = gearscope::io::text::seconds(from);
    let mut md = format!(
        "# gearscope run\n\n**{}** — {}\n\n| setting | value |\n|---|---|\n| recording id | {id} |\n| set speed | {} rpm |\n| speed profile | {} |\n| contact law | {} |\n| sensor | {} |\n| sampling | {} |\n| animation rate | {} Hz |\n| analysed from | {from} s |\n| band | {} |\n| faults | {} |\n| stiffness model | {} |\n| duration | {} s |\n| dt | {} s |\n| sample rate | {} Hz |\n| mode | {} |\n| mass matrix | {:?} |\n| Rayleigh α, β | {} 1/s, {} s |\n| flank sign σ | {} |\n| gearscope | {} |\n",
        gs.name,
        gs.description,
        config.set_speed_rpm,
        config
            .speed_profile
            .as_ref()
            .map_or("constant".to_string(), |p| p.text()),
        gs.mesh.contact.model.name(),
        if gs.sensor.model.has_transfer_path() {
            format!(
                "{} (transfer path: {} mesh force)",
                gs.sensor.model.name(),
                gs.sensor.mesh_force.name()
            )
        } else {
            gs.sensor.model.name().to_string()
        },
        gs.sensor.sampling.name(),
        a.animation_rate,
        a.band,
        gearscope::mesh::faults::describe(&config.faults),
        gs.mesh.stiffness_model.name(),
        a.run.duration,
        config.dt_s,
        config.sample_rate_hz,
        if a.stiffness_only {
            "stiffness only (rigid kinematics)"
        } else {
            "dynamic simulation"
        },
        gs.mass_matrix,
        gs.damping.alpha_per_s,
        gs.damping.beta_s,
        gs.flank_sign,
        env!("CARGO_PKG_VERSION"),
    );
    if !gs.errors.is_empty() {
        md.push_str(&format!(
            "| manufacturing errors | {} |\n",
            gearscope::gearset::errors::describe(&gs.errors)
        ));
    }
    if gs.daq.is_on() {
        md.push_str(&format!("| measurement chain | {} |\n", daq_text(&gs.daq)));
    }
    if gs.friction.is_on() {
        md.push_str(&format!(
            "| tooth friction | μ {} (sign regularised over {} pitch) |\n",
            gs.friction.coeff, gs.friction.smoothing_pitch
        ));
    }
    md.push_str("\n## Errata of the preset (printed value → used)\n\n| field | printed | used | reason |\n|---|---|---|---|\n");
    for e in &gs.errata {
        md.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            e.field, e.printed, e.used, e.reason
        ));
    }
    md
}

/// The measurement chain in words, for the parameters table.
fn daq_text(d: &gearscope::gearset::Daq) -> String {
    let mut parts = Vec::new();
    if let Some(a) = d.accelerometer {
        parts.push(format!(
            "accelerometer {} Hz, ζ {}",
            a.resonance_hz, a.damping_ratio
        ));
    }
    if d.noise_m_per_s2_rms > 0.0 {
        parts.push(format!(
            "noise {} m/s² RMS (seed {})",
            d.noise_m_per_s2_rms, d.seed
        ));
    }
    if let Some(a) = d.adc {
        parts.push(format!("ADC {} bits ±{} m/s²", a.bits, a.range_m_per_s2));
    }
    parts.join("; ")
}

/// What drives a recording: the dynamic run (with its own mesh model), or the mesh model
/// alone for `--stiffness-only`.
enum Source {
    Run(Box<Simulation>),
    Rigid(Box<MeshModel>),
}

impl Source {
    fn mesh(&self) -> &MeshModel {
        match self {
            Self::Run(sim) => sim.mesh_model(),
            Self::Rigid(mesh) => mesh,
        }
    }

    /// The run's verdict (none for rigid kinematics).
    fn validity(&self) -> Option<gearscope::dynamics::Validity> {
        match self {
            Self::Run(sim) => Some(sim.validity()),
            Self::Rigid(_) => None,
        }
    }
}

/// The pose and sample of a rigid train at constant speed at time `t`.
fn rigid(gs: &GearSet, mesh: &MeshModel, rpm: f64, t: f64) -> (Sample, Pose) {
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let th_c = omega * t;
    let spin = gs.rigid_planet_spin_rad(rpm, t);
    let n = gs.planet_count();
    let mut k = Vec::with_capacity(2 * n);
    let mut pairs = Vec::with_capacity(2 * n);
    for kind in [MeshKind::Sun, MeshKind::Ring] {
        for p in 0..n {
            let m = mesh.mesh(kind, p, spin);
            k.push(m.stiffness_n_per_m);
            pairs.push(m.pairs_in_contact);
        }
    }
    let rc = gs.carrier_radius_m;
    let planets = gs
        .planet_angles_rad
        .iter()
        .map(|&psi| {
            [
                rc * (psi + th_c).cos(),
                rc * (psi + th_c).sin(),
                th_c + spin,
            ]
        })
        .collect();
    let sun_rpm = rpm * gs.model_ratio();
    let sample = Sample::new(t, 0.0, rpm, sun_rpm, &k);
    let pose = Pose {
        time_s: t,
        carrier: [0.0, 0.0, th_c],
        ring: [0.0; 3],
        sun: [0.0, 0.0, th_c * gs.model_ratio()],
        planets,
        planet_rpm: vec![rpm * (1.0 + gs.model_planet_ratio()); n],
        pairs,
    };
    (sample, pose)
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let gs = a.run.gear_set(a.preset.load()?)?;
    let (config, samples) = a.run.config(&gs)?;
    let band = band_choice(&a.band)?;
    let from = analyze_from(a.analyze_from, a.run.duration)?;
    a.verdict.check()?;
    let gs = if a.stiffness_only {
        gs
    } else {
        super::args::resolve_snr(gs, &config, from, a.run.duration)?
    };
    // Everything that determines the recording's content (the output path does not).
    // The manufacturing errors, the measurement chain and friction joined the gear set
    // after these ids were defined: a run without them keeps the id it had.
    let gs_text = format!("{gs:?}").replace(
        &format!(", friction: {:?}", gearscope::gearset::Friction::default()),
        "",
    );
    let added = format!(
        ", errors: [], daq: {:?}",
        gearscope::gearset::Daq::default()
    );
    let gs_text = gs_text.replace(&added, "");
    let id = a.recording_id.clone().unwrap_or_else(|| {
        gearscope::record::recording_id(&format!(
            "{gs_text}|{config:?}|{from}|{band:?}|{}|{}|{}",
            a.animation_rate,
            a.stiffness_only,
            env!("CARGO_PKG_VERSION")
        ))
    });
    if id.trim().is_empty() {
        return Err(usage(
            "invalid value `` for --recording-id: allowed a non-empty text",
        ));
    }
    // No wall-clock values in the file: the recording's properties (RecordingInfo, whose
    // start time is the wall clock) are replaced by its name, sent by the recorder.
    let builder = rerun::RecordingStreamBuilder::new("gearscope")
        .recording_id(id.clone())
        .send_properties(false)
        .with_blueprint(gearscope::record::blueprint(gs.planet_count()));
    let rec = match (&a.out, &a.connect) {
        (Some(out), _) => {
            if out.extension().and_then(|e| e.to_str()) != Some("rrd") {
                return Err(usage(format!(
                    "invalid value `{}` for --out: allowed a file ending in .rrd",
                    out.display()
                )));
            }
            check_output_dir(out)?;
            builder
                .save(out)
                .with_context(|| format!("cannot write `{}`", out.display()))?
        }
        (None, Some(addr)) => builder
            .connect_grpc_opts(addr.clone())
            .map_err(|e| usage(format!("invalid value `{addr}` for --connect: {e}")))?,
        (None, None) => return Err(usage("give --out FILE.rrd or --connect ADDR")),
    };
    let opts = RecordOptions {
        animation_hz: a.animation_rate,
        analyze_from_s: from,
        band,
    };
    let mut recorder = Recorder::new(
        rec,
        &gs,
        &parameters(&gs, &a, &config, &id, from),
        config.sample_rate_hz,
        opts,
        !a.stiffness_only,
    )?;
    let realistic = gs.has_realism();
    let mut source = if a.stiffness_only {
        Source::Rigid(Box::new(
            MeshModel::new(&gs, &config.faults).map_err(usage)?,
        ))
    } else {
        let mut sim = Simulation::new(&gs, &config);
        sim.judge_from(from);
        if realistic {
            sim.keep_mesh_forces();
        }
        Source::Run(Box::new(sim))
    };
    // The planets' load shares over the judged window, for a gear set with errors or
    // friction (a perfect one's are 1: its recordings stay as they were).
    let mut shares = LoadShareMeter::new(gs.planet_count());
    // The analysed window's signal, for the convergence check.
    let mut analysed = Vec::new();
    recorder.log_faults(&source.mesh().faults)?;
    interrupt::install();
    let bar = progress(samples, "record")?;
    for i in 0..samples {
        let due = recorder.frame_due();
        let step = match &mut source {
            Source::Run(sim) => sim
                .next_sample()
                .map(|s| (s, due.then(|| Pose::of(sim, &gs)))),
            Source::Rigid(mesh) => {
                let (s, p) = rigid(
                    &gs,
                    mesh,
                    config.set_speed_rpm,
                    (i + 1) as f64 / config.sample_rate_hz,
                );
                Ok((s, due.then_some(p)))
            }
        };
        match step {
            Ok((s, pose)) => {
                if let (true, Source::Run(sim)) = (realistic && s.time_s >= from, &source) {
                    shares.add(sim.mesh_forces_n());
                }
                if a.convergence.check_convergence && s.is_after(from) {
                    // The halved run keeps the samples with the same test.
                    analysed.push(s.analysed(gs.sensor.model));
                }
                recorder.push(&s, pose.as_ref())?
            }
            Err(e) => {
                bar.abandon();
                recorder.finish(&format!("incomplete: {e}"), None)?;
                anyhow::bail!(
                    "{e}; the {i} samples before it were recorded (run/status says incomplete)"
                );
            }
        }
        if i % 4096 == 0 {
            bar.set_position(i);
            if interrupt::requested() {
                bar.abandon();
                let why = format!(
                    "interrupted at t = {:.6} s",
                    (i + 1) as f64 / config.sample_rate_hz
                );
                let v = source.validity();
                recorder.finish(&format!("incomplete: {why}"), v.as_ref())?;
                return Err(Interrupted(format!(
                    "{why}; the recording so far is complete and valid"
                ))
                .into());
            }
        }
    }
    bar.finish_and_clear();
    let mut validity = source.validity();
    // Checked before the recording is finished, so that its verdict has the outcome.
    let convergence = match &mut validity {
        Some(v) => a
            .convergence
            .check(&gs, &config, (a.run.duration, from), &analysed, v)?,
        None => None,
    };
    // An invalid run's shares are not results: run/validity says why, none are logged.
    let valid = validity
        .as_ref()
        .is_some_and(|v| v.verdict != gearscope::dynamics::Verdict::Invalid);
    if let (true, Some((mean, peak))) = (valid, shares.shares()) {
        recorder.log_load_shares(&mean, &peak)?;
    }
    recorder.finish(&format!("complete: {samples} samples"), validity.as_ref())?;
    if let Some(out) = &a.out {
        let size = std::fs::metadata(out).map(|m| m.len()).unwrap_or(0);
        eprintln!(
            "recorded {samples} samples to {} ({:.1} MB)",
            out.display(),
            size as f64 / 1e6
        );
    }
    match &validity {
        Some(v) => {
            let what = a
                .out
                .as_deref()
                .unwrap_or(std::path::Path::new("the stream"));
            a.verdict.report(
                v,
                config.set_speed_rpm,
                what,
                realistic.then(|| shares.shares()).flatten(),
                convergence.as_ref(),
            )
        }
        None => Ok(()),
    }
}
