//! Options shared by several commands, their range checks, and the usage error (exit 2).

use std::path::Path;

use anyhow::Context;
use gearscope::dynamics::{RunConfig, SpeedProfile};
use gearscope::gearset::StiffnessModel;
use gearscope::gearset::{
    ContactModel, GearSet, MassMatrixVariant, MeshForce, Sampling, SensorModel,
};
use gearscope::mesh::{Fault, faults};

/// A bad command-line value or input file: the binary exits with status 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// Wraps any displayable error as a usage error.
pub fn usage(e: impl std::fmt::Display) -> anyhow::Error {
    UsageError(e.to_string()).into()
}

fn parse_f64(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{s}` is not finite"))
    }
}

/// A number > 0.
pub fn positive(s: &str) -> Result<f64, String> {
    let v = parse_f64(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("must be > 0, got {v}"))
    }
}

/// A number >= 0.
pub fn non_negative(s: &str) -> Result<f64, String> {
    let v = parse_f64(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("must be >= 0, got {v}"))
    }
}

/// A number in [0, 1].
pub fn unit_interval(s: &str) -> Result<f64, String> {
    let v = parse_f64(s)?;
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("must be in [0, 1], got {v}"))
    }
}

/// A set speed in (0, 100000] rpm.
pub fn speed(s: &str) -> Result<f64, String> {
    let v = parse_f64(s)?;
    if v > 0.0 && v <= 100_000.0 {
        Ok(v)
    } else {
        Err(format!("must be in (0, 100000] rpm, got {v}"))
    }
}

/// A set-speed profile `T0:RPM0,...`.
pub fn profile(s: &str) -> Result<SpeedProfile, String> {
    SpeedProfile::parse(s).map_err(|e| e.reason)
}

/// The gear set and the model readings a user can override.
#[derive(Debug, clap::Args)]
pub struct PresetArgs {
    /// Built-in preset (yang2017, yang2017-printed, rig2017, energy-demo, rig-realistic) or
    /// path to a TOML file.
    #[arg(long, default_value = "yang2017")]
    pub preset: String,
    /// Mass matrix: the paper's diagonal one, or consistent (Lin–Parker cross terms kept).
    #[arg(long, value_enum)]
    pub mass_matrix: Option<MassMatrixVariant>,
    /// Rayleigh α in 1/s (overrides the preset; the paper prints 0.01256, yang2017 uses 0.1256).
    #[arg(long, value_parser = non_negative, allow_negative_numbers = true)]
    pub alpha: Option<f64>,
    /// Rayleigh β in s (overrides the preset; the paper: 2.12e-7).
    #[arg(long, value_parser = non_negative, allow_negative_numbers = true)]
    pub beta: Option<f64>,
    /// Mesh contact law (overrides the preset's `[mesh] contact`): linear (the paper: the
    /// springs also pull), separation (no force while the teeth are apart) or backlash (a
    /// dead zone, then back-flank contact; needs --backlash-um or the preset's widths).
    #[arg(long, value_enum)]
    pub contact: Option<ContactModel>,
    /// Backlash along the line of action, µm: one value for both mesh types, or SUN,RING.
    #[arg(long, value_name = "UM[,UM]")]
    pub backlash_um: Option<String>,
    /// Mesh-stiffness model (overrides the preset's `[mesh] stiffness_model`): paper
    /// (Eqs. 2-4, a parabola per pair scaled to the preset's mean) or energy (potential-
    /// energy method from the preset's [tooth] geometry, e.g. --preset energy-demo).
    #[arg(long, value_enum)]
    pub stiffness_model: Option<StiffnessModel>,
    /// Sensor model (overrides the preset's `[sensor] model`): paper (Eq. 18, the ring's
    /// acceleration), transfer-path (a housing accelerometer hearing each planet's
    /// ring-mesh force through a Hann window of its distance from the sensor, the sun
    /// meshes through a constant path) or both (side by side; the paper's is analysed).
    #[arg(long, value_enum)]
    pub sensor: Option<SensorModel>,
    /// Sampling of the sensor (overrides `[sensor] sampling`): point (every (1/fs)/dt-th
    /// step, no anti-alias filter: the paper's) or antialiased (FIR low-pass to 0.4 fs,
    /// >= 80 dB from 0.5 fs, then decimation).
    #[arg(long, value_enum)]
    pub sampling: Option<Sampling>,
    /// Housing angle of the transfer-path sensor, degrees in [0, 360) (overrides
    /// `[sensor] angle_deg`; the planets' frame, counter-clockwise from +x).
    #[arg(long, allow_negative_numbers = true)]
    pub sensor_angle: Option<f64>,
    /// Half-width of the transfer path's Hann window, degrees in (0, 180/N] (overrides
    /// `[sensor] width_deg`; default 180/N: a window as wide as the planet spacing).
    #[arg(long, allow_negative_numbers = true)]
    pub sensor_width: Option<f64>,
    /// Mesh force the transfer path hears (overrides `[sensor] mesh_force`): total (the
    /// spring's and the mesh damping's, k (δ + β δ̇): the force of the equation of motion)
    /// or elastic (the spring's alone, k δ).
    #[arg(long, value_enum)]
    pub mesh_force: Option<MeshForce>,
}

impl PresetArgs {
    /// `--backlash-um` as (sun, ring) µm: one width for both mesh types, or SUN,RING.
    pub fn backlash_pair_um(&self) -> anyhow::Result<Option<[f64; 2]>> {
        let Some(list) = &self.backlash_um else {
            return Ok(None);
        };
        match super::parse::float_list(list, "backlash-um")?[..] {
            [b] => Ok(Some([b, b])),
            [s, r] => Ok(Some([s, r])),
            _ => Err(usage(format!(
                "invalid value `{list}` for --backlash-um: give one width in µm or SUN,RING"
            ))),
        }
    }

    /// Loads the preset and applies the overrides; a bad preset is a usage error.
    pub fn load(&self) -> anyhow::Result<GearSet> {
        let mut gs = GearSet::load(&self.preset).map_err(usage)?;
        if let Some(m) = self.mass_matrix {
            gs.mass_matrix = m;
        }
        if let Some(a) = self.alpha {
            gs.damping.alpha_per_s = a;
        }
        if let Some(b) = self.beta {
            gs.damping.beta_s = b;
        }
        if let Some(m) = self.stiffness_model {
            if m == StiffnessModel::Energy && gs.tooth.is_none() {
                return Err(usage(format!(
                    "invalid value energy for --stiffness-model: preset `{}` has no [tooth] table (module, face width, material, bores); allowed paper, or a preset with [tooth] such as energy-demo",
                    gs.name
                )));
            }
            gs.mesh.stiffness_model = m;
        }
        let sensor = &mut gs.sensor;
        if let Some(m) = self.sensor {
            sensor.model = m;
        }
        if let Some(m) = self.sampling {
            sensor.sampling = m;
        }
        if let Some(f) = self.mesh_force {
            sensor.mesh_force = f;
        }
        let n = gs.planet_angles_rad.len();
        let checked = [
            self.sensor_angle.map(|a| sensor.set_angle_deg(a)),
            self.sensor_width.map(|w| sensor.set_width_deg(w, n)),
        ];
        for (r, option) in checked
            .into_iter()
            .zip(["--sensor-angle", "--sensor-width"])
        {
            if let Some(Err((_, why))) = r {
                return Err(usage(format!("invalid value for {option}: {why}")));
            }
        }
        let contact = &mut gs.mesh.contact;
        if let Err((field, why)) = contact.set_overrides(self.contact, self.backlash_pair_um()?) {
            let option = if self.backlash_um.is_some() || self.contact.is_some() {
                "--backlash-um"
            } else {
                "the preset's"
            };
            return Err(usage(format!(
                "{option} {field} {why} (preset `{}`, contact {})",
                gs.name,
                contact.model.name()
            )));
        }
        Ok(gs)
    }
}

/// Tooth faults: the paper's broken planet tooth (shorthand) and any `--fault SPEC`.
#[derive(Debug, clap::Args)]
pub struct FaultArgs {
    /// Breakage size p in [0, 1]: the lost fraction of the tooth's contact arc (0 = healthy);
    /// shorthand for --fault break@planetP#T,size=p.
    #[arg(long, default_value_t = 0.0, value_parser = unit_interval, allow_negative_numbers = true)]
    pub breakage: f64,
    /// Planet carrying the broken tooth, 1..=N.
    #[arg(long, default_value_t = 1)]
    pub planet: usize,
    /// Broken tooth number on that planet, 1..=z_p.
    #[arg(long, default_value_t = 1)]
    pub tooth: u32,
    /// A tooth fault, repeatable: KIND@GEAR#TOOTH[,key=value...] with KIND break (size in
    /// [0,1]), crack (depth in [0,1] of q_ref, angle_deg; energy model only) or spall
    /// (start, length, width in [0,1], depth_mm, flank=sun|ring for a planet), GEAR sun,
    /// ring or planet1..planetN, e.g. crack@planet1#1,depth=0.5. Added to the preset's
    /// [[faults]]; one fault per tooth.
    #[arg(long = "fault", value_name = "SPEC")]
    pub faults: Vec<String>,
    /// A manufacturing or assembly error, repeatable (added to the preset's [[errors]]):
    /// runout@GEAR,amplitude_um=A[,phase_deg=P] (GEAR sun, ring, carrier or planetN);
    /// pin@planetN,tangential_um=T,radial_um=R; pitch@GEAR,rms_um=S,seed=K or
    /// pitch@GEAR,errors_um=[e1,...] (one per tooth); profile@GEAR,amplitude_um=A[,harmonics=[1,0.5,...]].
    /// Sizes at ISO quality 6: run-out 11-14 um, profile 5 um.
    #[arg(long = "error", value_name = "SPEC")]
    pub errors: Vec<String>,
}

impl FaultArgs {
    /// The preset's faults, the breakage shorthand and every --fault, checked against `gs`.
    pub fn faults(&self, gs: &GearSet) -> anyhow::Result<Vec<Fault>> {
        let n = gs.planet_count();
        if self.planet == 0 || self.planet > n {
            return Err(usage(format!(
                "invalid value {} for --planet: allowed 1..={n} (preset `{}` has {n} planets)",
                self.planet, gs.name
            )));
        }
        if self.tooth == 0 || self.tooth > gs.teeth.planet {
            return Err(usage(format!(
                "invalid value {} for --tooth: allowed 1..={} (the planet has {} teeth)",
                self.tooth, gs.teeth.planet, gs.teeth.planet
            )));
        }
        let breakage = (self.breakage > 0.0)
            .then(|| Fault::planet_break(self.planet - 1, self.tooth, self.breakage));
        faults::gather(gs, breakage, &self.faults).map_err(|e| usage(format!("--fault: {e}")))
    }

    /// `gs` with every --error added to its errors (checked against it).
    pub fn with_errors(&self, gs: GearSet) -> anyhow::Result<GearSet> {
        with_errors(gs, &self.errors)
    }
}

/// `gs` with the `--error` specs added to its errors, checked against it (a bad one is a
/// usage error naming it): every command that takes `--error`.
pub fn with_errors(mut gs: GearSet, specs: &[String]) -> anyhow::Result<GearSet> {
    gearscope::gearset::errors::add_specs(&mut gs, specs)
        .map_err(|e| usage(format!("--error: {e}")))?;
    Ok(gs)
}

/// `gs` with tooth friction's coefficient `mu` (`--friction`, over the preset's
/// `[mesh] friction_coeff`), checked.
pub fn with_friction(mut gs: GearSet, mu: Option<f64>) -> anyhow::Result<GearSet> {
    gs.set_friction_coeff(mu).map_err(|(key, why)| {
        usage(format!(
            "invalid tooth friction: {key} {why} (preset `{}` [mesh] and --friction)",
            gs.name
        ))
    })?;
    Ok(gs)
}

/// `gs` with its `snr_db` turned into a noise level by a clean pass of `config` over the
/// window `from_s < t <= to_s` (said on stderr); unchanged without `snr_db`.
pub fn resolve_snr(
    gs: GearSet,
    config: &gearscope::dynamics::RunConfig,
    from_s: f64,
    to_s: f64,
) -> anyhow::Result<GearSet> {
    let (gs, level) =
        gearscope::dynamics::resolve_snr(&gs, config, from_s, to_s).map_err(anyhow::Error::msg)?;
    if let Some(l) = level {
        eprintln!(
            "measurement chain: snr {} dB: a clean pass measured the signal's RMS {:.6} m/s^2 from {} s to {to_s} s, so the noise RMS is {:.6} m/s^2",
            l.snr_db,
            gearscope::io::text::seconds(from_s),
            l.signal_rms_m_per_s2,
            l.noise_rms_m_per_s2
        );
    }
    Ok(gs)
}

/// The --friction option's help (simulate, record, sweep, load-sharing, app).
pub const FRICTION_HELP: &str = "Tooth friction coefficient mu in [0, 0.5] (Coulomb, on every pair in contact, reversing at the pitch point; 0.03-0.1 for lubricated steel), over the preset's [mesh] friction_coeff; 0 = none";

/// The faults of the preset's `[[faults]]`, parsed and checked.
pub fn preset_faults(gs: &GearSet) -> anyhow::Result<Vec<Fault>> {
    faults::gather(gs, None, &[]).map_err(usage)
}

/// A dynamic run: speed, breakage, duration, step and sample rate.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Set speed C of the carrier, rpm (the paper: 77, 117, 157, 197, 237, 277, 317).
    #[arg(long, value_parser = speed, allow_negative_numbers = true, required_unless_present = "speed_profile", conflicts_with = "speed_profile")]
    pub speed: Option<f64>,
    /// A time-varying set speed instead of --speed: T0:RPM0,T1:RPM1,... (s, rpm; times
    /// increasing), linear between the points and held after the last; the loads of
    /// Eqs. 15-16 follow it (the paper's run-up: 0:77,20:317).
    #[arg(long, value_name = "T:RPM,...", value_parser = profile, allow_negative_numbers = true)]
    pub speed_profile: Option<SpeedProfile>,
    #[command(flatten)]
    pub faults: FaultArgs,
    /// Simulated time, s (the paper: 5).
    #[arg(long, default_value_t = 5.0, value_parser = positive, allow_negative_numbers = true)]
    pub duration: f64,
    /// Newmark time step, s (the paper: 1e-6).
    #[arg(long, default_value_t = 1e-6, value_parser = positive, allow_negative_numbers = true)]
    pub dt: f64,
    /// Sensor sample rate, Hz; 1/rate must be a whole number of time steps.
    #[arg(long, default_value_t = 40_000.0, value_parser = positive, allow_negative_numbers = true)]
    pub sample_rate: f64,
    #[command(flatten)]
    pub daq: DaqArgs,
    #[arg(long, value_name = "MU", help = FRICTION_HELP, allow_negative_numbers = true)]
    pub friction: Option<f64>,
}

/// The measurement chain after the sensor (overrides the preset's `[daq]`).
#[derive(Debug, clap::Args)]
pub struct DaqArgs {
    /// Additive white Gaussian noise on each sensor sample, m/s^2 RMS (0 = none).
    #[arg(long, value_parser = non_negative, allow_negative_numbers = true)]
    pub noise_rms: Option<f64>,
    /// The noise as a signal-to-noise ratio instead, dB in [-20, 120]: a clean pass of the
    /// same run first measures the signal's RMS over the analysed window (the run then
    /// costs twice).
    #[arg(long, allow_negative_numbers = true, conflicts_with = "noise_rms")]
    pub snr_db: Option<f64>,
    /// Seed of the noise (the same seed gives the same bits).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Accelerometer resonance f_n, Hz (a single-degree-of-freedom sensor on the signal
    /// before sampling; with --accel-damping).
    #[arg(long, value_parser = positive, allow_negative_numbers = true, requires = "accel_damping")]
    pub accel_resonance: Option<f64>,
    /// Accelerometer damping ratio, (0, 1].
    #[arg(long, value_parser = positive, allow_negative_numbers = true, requires = "accel_resonance")]
    pub accel_damping: Option<f64>,
    /// ADC resolution, 2..=32 bits (with --adc-range); clipped values are counted.
    #[arg(long, requires = "adc_range")]
    pub adc_bits: Option<u32>,
    /// ADC full scale, +-m/s^2.
    #[arg(long, value_parser = positive, allow_negative_numbers = true, requires = "adc_bits")]
    pub adc_range: Option<f64>,
}

impl DaqArgs {
    /// `gs` with the chain's options applied over its `[daq]`, checked.
    pub fn apply(&self, mut gs: GearSet) -> anyhow::Result<GearSet> {
        let d = &mut gs.daq;
        if let Some(x) = self.noise_rms {
            d.noise_m_per_s2_rms = x;
            d.snr_db = None;
        }
        if let Some(x) = self.snr_db {
            d.snr_db = Some(x);
            d.noise_m_per_s2_rms = 0.0;
        }
        if let Some(x) = self.seed {
            d.seed = x;
        }
        if let (Some(resonance_hz), Some(damping_ratio)) =
            (self.accel_resonance, self.accel_damping)
        {
            d.accelerometer = Some(gearscope::gearset::Accelerometer {
                resonance_hz,
                damping_ratio,
            });
        }
        if let (Some(bits), Some(range_m_per_s2)) = (self.adc_bits, self.adc_range) {
            d.adc = Some(gearscope::gearset::Adc {
                bits,
                range_m_per_s2,
            });
        }
        d.check().map_err(|(key, why)| {
            usage(format!("invalid measurement chain: {key} {why} (preset `{}` [daq] and the --noise-rms/--snr-db/--accel-*/--adc-* options)", gs.name))
        })?;
        Ok(gs)
    }
}

impl RunArgs {
    /// `gs` with the run's --error specs, --friction and measurement-chain options applied.
    pub fn gear_set(&self, gs: GearSet) -> anyhow::Result<GearSet> {
        let gs = with_friction(self.faults.with_errors(gs)?, self.friction)?;
        self.daq.apply(gs)
    }

    /// The validated run configuration and the number of samples to produce.
    pub fn config(&self, gs: &GearSet) -> anyhow::Result<(RunConfig, u64)> {
        let config = RunConfig {
            speed_profile: None,
            set_speed_rpm: self.speed.unwrap_or(1.0),
            dt_s: self.dt,
            sample_rate_hz: self.sample_rate,
            faults: self.faults.faults(gs)?,
        };
        let config = match &self.speed_profile {
            Some(p) => config.with_profile(p.clone()),
            None => config,
        };
        config.validate_parameters(gs).map_err(usage)?;
        for w in gearscope::mesh::MeshModel::warnings_of(gs) {
            eprintln!("warning: {w}");
        }
        let samples = (self.duration * self.sample_rate).round();
        if !(1.0..=1e10).contains(&samples) {
            return Err(usage(format!(
                "invalid value {} for --duration: allowed at least one sample period ({} s) and at most 1e10 samples",
                self.duration,
                1.0 / self.sample_rate
            )));
        }
        Ok((config, samples as u64))
    }
}

/// Checks that an output path's folder exists, so a long run does not fail at the end.
pub fn check_output_dir(path: &Path) -> anyhow::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !dir.is_dir() {
        return Err(usage(format!(
            "cannot write `{}`: folder `{}` does not exist",
            path.display(),
            dir.display()
        )));
    }
    Ok(())
}

/// A progress bar on stderr (hidden when stderr is not a terminal).
pub fn progress(len: u64, what: &str) -> anyhow::Result<indicatif::ProgressBar> {
    let bar = indicatif::ProgressBar::new(len);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{what} [{{bar:40}}] {{percent:>3}}% {{pos}}/{{len}} samples, ETA {{eta}}"
        ))
        .context("progress bar template")?
        .progress_chars("=> "),
    );
    Ok(bar)
}

/// `--jobs`, default one per core; 0 is refused.
pub fn jobs(j: Option<usize>) -> anyhow::Result<usize> {
    let jobs = j.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(usage("invalid value 0 for --jobs: allowed 1 or more"));
    }
    Ok(jobs)
}

/// An output folder: created if missing, refused if a file is in the way.
pub fn out_folder(dir: &Path) -> anyhow::Result<()> {
    if dir.exists() && !dir.is_dir() {
        return Err(usage(format!(
            "invalid value `{}` for --out: it exists and is not a folder",
            dir.display()
        )));
    }
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create `{}`", dir.display()))
}
