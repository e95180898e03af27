//! Run parameters and their validation.

use super::profile::SpeedProfile;
use crate::gearset::GearSet;
use crate::mesh::{Fault, faults};

/// What one simulation run needs beyond the gear set (rapier-style plain data).
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    /// Set speed C of Eqs. 15–16, rpm; with a profile, the speed it holds after its last
    /// point (what the run's speed checks and frequency cursors use).
    pub set_speed_rpm: f64,
    /// A time-varying set speed (None: the constant `set_speed_rpm`).
    pub speed_profile: Option<SpeedProfile>,
    /// Newmark time step, s (the paper: 1e-6).
    pub dt_s: f64,
    /// Sensor sample rate, Hz (the paper: 40 kHz). 1/rate must be a whole number of steps.
    pub sample_rate_hz: f64,
    /// Tooth faults, at most one per tooth (size 0 is healthy).
    pub faults: Vec<Fault>,
}

impl RunConfig {
    /// The paper's broken planet tooth (planet 0-based, tooth 1-based, size p), if p > 0.
    pub fn with_breakage(mut self, planet: usize, tooth: u32, size: f64) -> Self {
        self.faults = vec![Fault::planet_break(planet, tooth, size)];
        self
    }

    /// The paper's settings at `set_speed_rpm`, healthy.
    pub fn paper(set_speed_rpm: f64) -> Self {
        Self {
            set_speed_rpm,
            dt_s: 1e-6,
            sample_rate_hz: 40_000.0,
            faults: Vec::new(),
            speed_profile: None,
        }
    }

    /// The run with set speed `profile` (a constant one is kept as the plain set speed).
    pub fn with_profile(mut self, profile: SpeedProfile) -> Self {
        self.set_speed_rpm = profile.final_rpm();
        self.speed_profile = (!profile.is_constant()).then_some(profile);
        self
    }

    /// The set speed at `t_s`, rpm.
    pub fn set_speed_at(&self, t_s: f64) -> f64 {
        self.speed_profile
            .as_ref()
            .map_or(self.set_speed_rpm, |p| p.rpm_at(t_s))
    }

    /// Checks every value against `gs`; the error names the option, value and range.
    pub fn validate_parameters(&self, gs: &GearSet) -> Result<(), ConfigError> {
        let bad = |option: &'static str, value: String, allowed: String| ConfigError {
            option,
            value,
            allowed,
        };
        if !(self.set_speed_rpm.is_finite()
            && self.set_speed_rpm > 0.0
            && self.set_speed_rpm <= 100_000.0)
        {
            return Err(bad(
                "speed",
                self.set_speed_rpm.to_string(),
                "(0, 100000] rpm".into(),
            ));
        }
        if !(self.dt_s.is_finite() && self.dt_s > 0.0 && self.dt_s <= 1e-3) {
            return Err(bad("dt", self.dt_s.to_string(), "(0, 1e-3] s".into()));
        }
        if !(self.sample_rate_hz.is_finite() && self.sample_rate_hz > 0.0) {
            return Err(bad(
                "sample-rate",
                self.sample_rate_hz.to_string(),
                "> 0 Hz".into(),
            ));
        }
        self.steps_per_sample().ok_or_else(|| {
            bad(
                "sample-rate",
                self.sample_rate_hz.to_string(),
                format!(
                    "a rate whose period 1/rate is a whole number (>= 1) of time steps dt = {} s, e.g. {} Hz",
                    self.dt_s,
                    1.0 / (25.0 * self.dt_s)
                ),
            )
        })?;
        faults::check_all(&self.faults, gs).map_err(|e| {
            bad(
                "fault",
                e.spec,
                format!("a fault that fits the gear set ({})", e.reason),
            )
        })?;
        Ok(())
    }

    /// [`Self::validate_parameters`], and `gs`'s noise level resolved ([`super::resolve_snr`]): a
    /// run cannot know its signal's RMS before it, so `snr_db` must have been measured.
    pub fn validate(&self, gs: &GearSet) -> Result<(), ConfigError> {
        self.validate_parameters(gs)?;
        if let Some(snr) = gs.daq.snr_db {
            return Err(ConfigError {
                option: "snr-db",
                value: format!("{snr} (unresolved)"),
                allowed: "a noise level measured first (dynamics::resolve_snr)".into(),
            });
        }
        Ok(())
    }

    /// The sensor samples a run of `duration_s` makes (rounded to the nearest).
    pub fn samples_over(&self, duration_s: f64) -> u64 {
        (duration_s * self.sample_rate_hz).round() as u64
    }

    /// Time steps per sensor sample, if 1/rate is a whole multiple of dt.
    pub fn steps_per_sample(&self) -> Option<u64> {
        let ratio = 1.0 / (self.sample_rate_hz * self.dt_s);
        let r = ratio.round();
        ((ratio - r).abs() <= 1e-9 * ratio.max(1.0) && (1.0..1e12).contains(&r)).then_some(r as u64)
    }
}

/// A run parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid value {value} for --{option}: allowed {allowed}")]
pub struct ConfigError {
    /// The option's name (the CLI flag without dashes).
    pub option: &'static str,
    /// The value given.
    pub value: String,
    /// The allowed range.
    pub allowed: String,
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The state became NaN or infinite.
    #[error("the simulation diverged (NaN/Inf) at t = {time_s:.6} s, step {step}: {cause}")]
    Diverged {
        /// Simulated time of the failing step, s.
        time_s: f64,
        /// Its number.
        step: u64,
        /// Why, from the samples before it.
        cause: super::divergence::Divergence,
    },
    /// The Newmark matrix lost positive definiteness (non-physical parameters).
    #[error("the Newmark system became singular at t = {time_s:.6} s, step {step}")]
    Singular {
        /// Simulated time of the failing step, s.
        time_s: f64,
        /// Its number.
        step: u64,
    },
}
