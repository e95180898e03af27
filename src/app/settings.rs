//! What the user sets in the control panel, and how it becomes a run: every value is
//! checked by the core's validation, whose message (option, value, allowed range) is shown.

use crate::dynamics::{PAPER_RUN_UP, RunConfig, SpeedProfile};
use crate::gearset::{
    ContactModel, GearSet, MassMatrixVariant, Sampling, SensorModel, StiffnessModel,
};
use crate::mesh::{Fault, faults};
use crate::signal::BandChoice;
use serde::Deserialize;

/// The paper's seven set speeds, rpm (quick picks).
pub use crate::sweep::PAPER_SPEEDS_RPM;

/// The measurement chain's values a control starts from where the preset has none (the
/// `rig-realistic` preset's).
pub const DEFAULT_ACCEL_RESONANCE_HZ: f64 = 25_000.0;
/// See [`DEFAULT_ACCEL_RESONANCE_HZ`].
pub const DEFAULT_ACCEL_DAMPING_RATIO: f64 = 0.05;
/// See [`DEFAULT_ACCEL_RESONANCE_HZ`].
pub const DEFAULT_ADC_BITS: u32 = 16;
/// See [`DEFAULT_ACCEL_RESONANCE_HZ`].
pub const DEFAULT_ADC_RANGE_M_PER_S2: f64 = 1000.0;

/// Control-panel values (SI except where a name says otherwise). A lesson step's
/// `[settings]` table names these fields (`set_speed_rpm = 237`, `band_hz = "auto"`);
/// a field it does not name keeps [`Settings::default`]'s value, an unknown one is an
/// error that lists the fields.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settings {
    /// Built-in preset name or TOML path.
    pub preset: String,
    /// Breakage size p in [0, 1].
    pub breakage_size: f64,
    /// Faulty planet, 1-based.
    pub faulty_planet: usize,
    /// Broken tooth, 1-based.
    pub faulty_tooth: u32,
    /// Further faults as specs (`crack@planet1#3,depth=0.5`), added to the breakage.
    pub faults: Vec<String>,
    /// Manufacturing errors as specs (`pin@planet1,tangential_um=10`), added to the
    /// preset's `[[errors]]`.
    pub errors: Vec<String>,
    /// Tooth friction μ; None keeps the preset's `[mesh] friction_coeff`.
    pub friction_coeff: Option<f64>,
    /// The measurement chain's noise, m/s² RMS; None keeps the preset's `[daq]`.
    pub noise_m_per_s2_rms: Option<f64>,
    /// The accelerometer's resonance f_n, Hz, and damping ratio ζ; either set puts an
    /// accelerometer in the chain (the other from the preset's, else 25 kHz / 0.05).
    pub accel_resonance_hz: Option<f64>,
    /// See `accel_resonance_hz`.
    pub accel_damping_ratio: Option<f64>,
    /// The ADC's bits and full scale (±m/s²); either set puts an ADC in the chain (the
    /// other from the preset's, else 16 bits / ±1000 m/s²).
    pub adc_bits: Option<u32>,
    /// See `adc_bits`.
    pub adc_range_m_per_s2: Option<f64>,
    /// Mesh-stiffness model; None keeps the preset's.
    pub stiffness_model: Option<StiffnessModel>,
    /// Mesh contact law; None keeps the preset's `[mesh] contact`.
    pub contact: Option<ContactModel>,
    /// Backlash of the sun and the ring meshes along the line of action, µm (the
    /// `backlash` law); None keeps the preset's widths.
    pub backlash_um: Option<[f64; 2]>,
    /// Set carrier speed, rpm.
    pub set_speed_rpm: f64,
    /// Run the paper's run-up ([`crate::dynamics::PAPER_RUN_UP`]) instead of the constant
    /// set speed.
    pub run_up: bool,
    /// Sensor model and sampling; None keeps the preset's.
    pub sensor: Option<SensorModel>,
    /// Point sampling or anti-alias filtered; None keeps the preset's.
    pub sampling: Option<Sampling>,
    /// Housing angle of the transfer-path sensor, degrees; None keeps the preset's.
    pub sensor_angle_deg: Option<f64>,
    /// Rayleigh damping C = αM + βK; None keeps the preset's.
    pub alpha_per_s: Option<f64>,
    /// Rayleigh β, s; None keeps the preset's.
    pub beta_s: Option<f64>,
    /// Integration time step, µs.
    pub dt_us: f64,
    /// Sensor sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Mass matrix; None keeps the preset's.
    pub mass_matrix: Option<MassMatrixVariant>,
    /// Demodulation band: None = automatic (kurtogram); in a lesson `[lo, hi]` or
    /// `"auto"`.
    #[serde(deserialize_with = "band_or_auto")]
    pub band_hz: Option<[f64; 2]>,
    /// Simulate a healthy (p = 0) twin beside the run.
    pub compare_healthy: bool,
    /// History kept for scrubbing and plots, s of simulated time.
    pub history_s: f64,
    /// Stop after this much simulated time, s (0: run until paused).
    pub duration_s: f64,
    /// Sliding analysis window, s.
    pub analysis_window_s: f64,
    /// Poses kept per second of simulated time (animation frames), Hz.
    pub pose_rate_hz: f64,
}

impl Default for Settings {
    /// The paper's box at 237 rpm with p = 1 on tooth 1 of planet 1.
    fn default() -> Self {
        Self {
            preset: "yang2017".into(),
            breakage_size: 1.0,
            faulty_planet: 1,
            faulty_tooth: 1,
            faults: Vec::new(),
            errors: Vec::new(),
            friction_coeff: None,
            noise_m_per_s2_rms: None,
            accel_resonance_hz: None,
            accel_damping_ratio: None,
            adc_bits: None,
            adc_range_m_per_s2: None,
            stiffness_model: None,
            contact: None,
            backlash_um: None,
            set_speed_rpm: 237.0,
            run_up: false,
            sensor: None,
            sampling: None,
            sensor_angle_deg: None,
            alpha_per_s: None,
            beta_s: None,
            dt_us: 1.0,
            sample_rate_hz: 40_000.0,
            mass_matrix: None,
            band_hz: Some([1700.0, 2500.0]),
            compare_healthy: false,
            history_s: 10.0,
            duration_s: 0.0,
            analysis_window_s: 0.5,
            pose_rate_hz: 10_000.0,
        }
    }
}

/// `band_hz` in a lesson file: `[lo, hi]` Hz or `"auto"` (the kurtogram).
fn band_or_auto<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
    #[derive(serde::Deserialize)]
    #[serde(untagged)]
    enum Band {
        Fixed([f64; 2]),
        Named(String),
    }
    match Band::deserialize(d)? {
        Band::Fixed(b) => Ok(Some(b)),
        Band::Named(s) if s == "auto" => Ok(None),
        Band::Named(s) => Err(serde::de::Error::custom(format!(
            "band_hz = \"{s}\": allowed [lo, hi] in Hz or \"auto\""
        ))),
    }
}

/// Why settings cannot run, with the offending value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettingsError {
    /// The preset cannot be loaded or does not take the faults (the reason).
    #[error("{0}")]
    GearSet(String),
    /// The run configuration is out of range (the reason).
    #[error("{0}")]
    Config(String),
    /// A control's value is out of its range.
    #[error("{option} = {value} is out of range: allowed {allowed}")]
    Range {
        /// The control's option name.
        option: &'static str,
        /// The value given.
        value: String,
        /// The allowed range.
        allowed: &'static str,
    },
}

/// `ok`, else the range error naming `option`, `value` and what is `allowed` (the
/// controls' checks and a lesson's view keys).
pub(super) fn check(
    ok: bool,
    option: &'static str,
    value: f64,
    allowed: &'static str,
) -> Result<(), SettingsError> {
    if ok {
        Ok(())
    } else {
        Err(SettingsError::Range {
            option,
            value: value.to_string(),
            allowed,
        })
    }
}

impl Settings {
    /// The gear set with the damping and mass-matrix overrides applied.
    pub fn gear_set(&self) -> Result<GearSet, SettingsError> {
        let mut gs =
            GearSet::load(&self.preset).map_err(|e| SettingsError::GearSet(e.to_string()))?;
        if let Some(a) = self.alpha_per_s {
            check(a.is_finite() && a >= 0.0, "alpha", a, "≥ 0 1/s")?;
            gs.damping.alpha_per_s = a;
        }
        if let Some(b) = self.beta_s {
            check(b.is_finite() && b >= 0.0, "beta", b, "≥ 0 s")?;
            gs.damping.beta_s = b;
        }
        if let Some(m) = self.mass_matrix {
            gs.mass_matrix = m;
        }
        if let Some(m) = self.sensor {
            gs.sensor.model = m;
        }
        if let Some(m) = self.sampling {
            gs.sensor.sampling = m;
        }
        if let Some(a) = self.sensor_angle_deg {
            gs.sensor
                .set_angle_deg(a)
                .map_err(|(_, why)| SettingsError::Config(format!("sensor angle {why}")))?;
        }
        if let Some(m) = self.stiffness_model {
            if m == StiffnessModel::Energy && gs.tooth.is_none() {
                return Err(SettingsError::GearSet(format!(
                    "stiffness model energy needs a preset with [tooth] geometry (e.g. energy-demo); `{}` has none",
                    gs.name
                )));
            }
            gs.mesh.stiffness_model = m;
        }
        let contact = &mut gs.mesh.contact;
        contact
            .set_overrides(self.contact, self.backlash_um)
            .map_err(|(field, why)| {
                SettingsError::Config(format!(
                    "contact {}: {field} {why} (backlash in µm, sun and ring)",
                    contact.model.name()
                ))
            })?;
        crate::gearset::errors::add_specs(&mut gs, &self.errors)
            .map_err(|e| SettingsError::GearSet(format!("manufacturing error: {e}")))?;
        gs.set_friction_coeff(self.friction_coeff)
            .map_err(|(key, why)| SettingsError::Config(format!("tooth friction: {key} {why}")))?;
        if let Some(rms) = self.noise_m_per_s2_rms {
            gs.daq.noise_m_per_s2_rms = rms;
            gs.daq.snr_db = None;
        }
        if self.accel_resonance_hz.is_some() || self.accel_damping_ratio.is_some() {
            let preset = gs.daq.accelerometer;
            gs.daq.accelerometer = Some(crate::gearset::Accelerometer {
                resonance_hz: self
                    .accel_resonance_hz
                    .or(preset.map(|a| a.resonance_hz))
                    .unwrap_or(DEFAULT_ACCEL_RESONANCE_HZ),
                damping_ratio: self
                    .accel_damping_ratio
                    .or(preset.map(|a| a.damping_ratio))
                    .unwrap_or(DEFAULT_ACCEL_DAMPING_RATIO),
            });
        }
        if self.adc_bits.is_some() || self.adc_range_m_per_s2.is_some() {
            let preset = gs.daq.adc;
            gs.daq.adc = Some(crate::gearset::Adc {
                bits: self
                    .adc_bits
                    .or(preset.map(|a| a.bits))
                    .unwrap_or(DEFAULT_ADC_BITS),
                range_m_per_s2: self
                    .adc_range_m_per_s2
                    .or(preset.map(|a| a.range_m_per_s2))
                    .unwrap_or(DEFAULT_ADC_RANGE_M_PER_S2),
            });
        }
        gs.daq.check().map_err(|(key, why)| {
            SettingsError::Config(format!("measurement chain: {key} {why}"))
        })?;
        Ok(gs)
    }

    /// The run these settings describe.
    pub fn setup(&self) -> Result<RunSetup, SettingsError> {
        let gs = self.gear_set()?;
        let n = gs.planet_count();
        check(
            (1..=n).contains(&self.faulty_planet),
            "faulty planet",
            self.faulty_planet as f64,
            "1 ..= the preset's planet count",
        )?;
        let p = self.breakage_size;
        check((0.0..=1.0).contains(&p), "breakage size p", p, "0 ..= 1")?;
        check(
            self.history_s > 0.0 && self.history_s <= 600.0,
            "history",
            self.history_s,
            "(0, 600] s",
        )?;
        check(
            self.duration_s >= 0.0 && self.duration_s.is_finite(),
            "duration",
            self.duration_s,
            "≥ 0 s (0: until paused)",
        )?;
        check(
            self.pose_rate_hz >= 100.0 && self.pose_rate_hz <= self.sample_rate_hz,
            "pose rate",
            self.pose_rate_hz,
            "100 Hz ..= the sample rate",
        )?;
        let breakage =
            (p > 0.0).then(|| Fault::planet_break(self.faulty_planet - 1, self.faulty_tooth, p));
        let all = faults::gather(&gs, breakage, &self.faults)
            .map_err(|e| SettingsError::Config(e.to_string()))?;
        let config = RunConfig {
            speed_profile: None,
            set_speed_rpm: self.set_speed_rpm,
            dt_s: self.dt_us * 1e-6,
            sample_rate_hz: self.sample_rate_hz,
            faults: all,
        };
        let config = if self.run_up {
            config.with_profile(SpeedProfile::parse(PAPER_RUN_UP).expect("a valid profile"))
        } else {
            config
        };
        // A preset's snr_db is measured by the simulation thread (a clean pass first).
        config
            .validate_parameters(&gs)
            .map_err(|e| SettingsError::Config(e.to_string()))?;
        Ok(RunSetup {
            gear_set: gs,
            config,
            with_healthy: self.compare_healthy,
            duration_s: (self.duration_s > 0.0).then_some(self.duration_s),
            pose_every: (self.sample_rate_hz / self.pose_rate_hz).round().max(1.0) as u32,
        })
    }

    /// The demodulation band as the analysis module takes it.
    pub fn band(&self) -> BandChoice {
        match self.band_hz {
            Some([lo, hi]) => BandChoice::Fixed(lo, hi),
            None => BandChoice::Auto,
        }
    }
}

/// What a run simulates.
#[derive(Debug, Clone)]
pub struct RunSetup {
    /// The gear set, faults applied.
    pub gear_set: GearSet,
    /// The run configuration (speed, dt, sensors, contact law …).
    pub config: RunConfig,
    /// Also simulate the same run with p = 0 ("compare with healthy").
    pub with_healthy: bool,
    /// Stop after this much simulated time, s (None: until paused or reset).
    pub duration_s: Option<f64>,
    /// One pose (animation frame) every this many samples.
    pub pose_every: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_realism_controls_reach_the_gear_set_and_bad_values_are_named() {
        let s = Settings {
            errors: vec!["pin@planet1,tangential_um=10".into()],
            friction_coeff: Some(0.06),
            noise_m_per_s2_rms: Some(0.5),
            ..Settings::default()
        };
        let gs = s.gear_set().unwrap();
        assert_eq!(gs.errors.len(), 1);
        assert_eq!(gs.friction.coeff, 0.06);
        assert_eq!(gs.daq.noise_m_per_s2_rms, 0.5);
        // The preset's values where the controls are unset.
        let gs = Settings::default().gear_set().unwrap();
        assert!(gs.errors.is_empty() && !gs.friction.is_on() && !gs.daq.is_on());
        let bad = |s: Settings| s.gear_set().unwrap_err().to_string();
        let mu = bad(Settings {
            friction_coeff: Some(0.9),
            ..Settings::default()
        });
        assert!(
            mu.contains("friction_coeff") && mu.contains("[0, 0.5]"),
            "{mu}"
        );
        let spec = bad(Settings {
            errors: vec!["runout@moon,amplitude_um=3".into()],
            ..Settings::default()
        });
        assert!(spec.contains("moon"), "{spec}");
        let noise = bad(Settings {
            noise_m_per_s2_rms: Some(f64::NAN),
            ..Settings::default()
        });
        assert!(noise.contains("noise_m_per_s2_rms"), "{noise}");
        // One of a stage's two values puts the stage in, the other the default; a bad
        // one is named with its range.
        let gs = Settings {
            accel_damping_ratio: Some(0.1),
            adc_bits: Some(12),
            ..Settings::default()
        }
        .gear_set()
        .unwrap();
        let (a, adc) = (gs.daq.accelerometer.unwrap(), gs.daq.adc.unwrap());
        assert_eq!((a.resonance_hz, a.damping_ratio), (25_000.0, 0.1));
        assert_eq!((adc.bits, adc.range_m_per_s2), (12, 1000.0));
        let bits = bad(Settings {
            adc_bits: Some(40),
            ..Settings::default()
        });
        assert!(bits.contains("2..=32"), "{bits}");
    }

    #[test]
    fn the_contact_law_reaches_the_gear_set_and_a_bad_backlash_is_named() {
        use crate::gearset::ContactModel;
        let gs = Settings {
            contact: Some(ContactModel::Backlash),
            backlash_um: Some([50.0, 40.0]),
            ..Settings::default()
        }
        .gear_set()
        .unwrap();
        let c = gs.mesh.contact;
        assert_eq!(c.model, ContactModel::Backlash);
        // µm to m: 50 µm and 40 µm, to the last bit of the product.
        assert_eq!(
            (c.sun_backlash_m, c.ring_backlash_m),
            (50.0 * 1e-6, 40.0 * 1e-6)
        );
        // yang2017 has no widths: the backlash law without them is refused, by name.
        let e = Settings {
            contact: Some(ContactModel::Backlash),
            ..Settings::default()
        }
        .gear_set()
        .unwrap_err()
        .to_string();
        assert!(e.contains("sun_backlash_um") && e.contains("> 0 µm"), "{e}");
        let e = Settings {
            contact: Some(ContactModel::Backlash),
            backlash_um: Some([50.0, 2000.0]),
            ..Settings::default()
        }
        .gear_set()
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("ring_backlash_um") && e.contains("[0, 1000]"),
            "{e}"
        );
    }

    #[test]
    fn defaults_make_the_papers_run() {
        let s = Settings::default().setup().unwrap();
        assert_eq!(s.config.set_speed_rpm, 237.0);
        assert_eq!(s.config.faults, vec![Fault::planet_break(0, 1, 1.0)]);
        // 40 kHz / 10 kHz poses.
        assert_eq!(s.pose_every, 4);
    }

    #[test]
    fn bad_values_are_named() {
        let s = Settings {
            breakage_size: 1.5,
            ..Settings::default()
        };
        let e = s.setup().unwrap_err().to_string();
        assert!(
            e.contains("breakage size p = 1.5") && e.contains("0 ..= 1"),
            "{e}"
        );
        let s = Settings {
            faulty_tooth: 99,
            ..Settings::default()
        };
        assert!(s.setup().unwrap_err().to_string().contains("99"));
        let s = Settings {
            faults: vec!["crack@planet1#2,depth=0.5".into()],
            ..Settings::default()
        };
        let e = s.setup().unwrap_err().to_string();
        assert!(e.contains("crack@planet1#2") && e.contains("energy"), "{e}");
        let s = Settings {
            preset: "energy-demo".into(),
            faults: vec![
                "crack@planet1#2,depth=0.5".into(),
                "spall@sun#3,start=0.2,length=0.3,width=0.5".into(),
            ],
            ..Settings::default()
        };
        assert_eq!(s.setup().unwrap().config.faults.len(), 3);
        let s = Settings {
            preset: "no-such".into(),
            ..Settings::default()
        };
        assert!(s.setup().unwrap_err().to_string().contains("no-such"));
    }
}
