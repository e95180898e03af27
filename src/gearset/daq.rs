//! The measurement chain after the sensor model (`[daq]` in a preset, options on the
//! commands that run): an accelerometer's resonance, additive noise and an ADC, all off
//! unless asked for (the paper's presets measure the model's acceleration exactly).

use serde::{Deserialize, Serialize};

/// A single-degree-of-freedom accelerometer: H(s) = ω_n²/(s² + 2ζω_n s + ω_n²), unity
/// at low frequency, 1/(2ζ) at its resonance (a base-excited seismic mass read by its
/// relative displacement; Harris' Shock and Vibration Handbook, ch. 12).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Accelerometer {
    /// f_n, Hz (> 0).
    pub resonance_hz: f64,
    /// ζ, in (0, 1].
    pub damping_ratio: f64,
}

/// An ADC: `bits` bits over ±`range_m_per_s2`, values beyond clipped (and counted).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Adc {
    /// Resolution, 2..=32 bits.
    pub bits: u32,
    /// Full scale, m/s² (> 0): codes span [−range, range).
    pub range_m_per_s2: f64,
}

/// The chain, stage by stage; each off where None / 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Daq {
    /// The accelerometer's resonance (on the signal at the step rate, before sampling).
    pub accelerometer: Option<Accelerometer>,
    /// White Gaussian noise added to each sample, RMS m/s² (0: none).
    pub noise_m_per_s2_rms: f64,
    /// The ADC (after the noise).
    pub adc: Option<Adc>,
    /// The noise generator's seed (the same seed, the same bits).
    pub seed: u64,
}

impl Daq {
    /// Whether any stage is on.
    pub fn is_on(&self) -> bool {
        self.accelerometer.is_some() || self.noise_m_per_s2_rms > 0.0 || self.adc.is_some()
    }

    /// Checks every value against its allowed range: the error is (key, reason).
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        if let Some(a) = self.accelerometer {
            if !(a.resonance_hz.is_finite() && a.resonance_hz > 0.0 && a.resonance_hz <= 1e7) {
                return Err((
                    "resonance_hz",
                    format!("must be in (0, 1e7] Hz, got {}", a.resonance_hz),
                ));
            }
            if !(a.damping_ratio > 0.0 && a.damping_ratio <= 1.0) {
                return Err((
                    "damping_ratio",
                    format!("must be in (0, 1], got {}", a.damping_ratio),
                ));
            }
        }
        if !(self.noise_m_per_s2_rms.is_finite() && self.noise_m_per_s2_rms >= 0.0) {
            return Err((
                "noise_m_per_s2_rms",
                format!(
                    "must be a finite number >= 0, got {}",
                    self.noise_m_per_s2_rms
                ),
            ));
        }
        if let Some(adc) = self.adc {
            if !(2..=32).contains(&adc.bits) {
                return Err(("bits", format!("must be in 2..=32, got {}", adc.bits)));
            }
            if !(adc.range_m_per_s2.is_finite() && adc.range_m_per_s2 > 0.0) {
                return Err((
                    "range_m_per_s2",
                    format!("must be a finite number > 0, got {}", adc.range_m_per_s2),
                ));
            }
        }
        Ok(())
    }
}

/// `[daq]` as written in a preset (every key optional; the accelerometer needs both of
/// its keys, the ADC both of its).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DaqFile {
    resonance_hz: Option<f64>,
    damping_ratio: Option<f64>,
    #[serde(default)]
    noise_m_per_s2_rms: f64,
    bits: Option<u32>,
    range_m_per_s2: Option<f64>,
    #[serde(default)]
    seed: u64,
}

impl DaqFile {
    /// The checked chain; the error is (key, reason).
    pub(crate) fn build(&self) -> Result<Daq, (&'static str, String)> {
        let accelerometer = match (self.resonance_hz, self.damping_ratio) {
            (Some(resonance_hz), Some(damping_ratio)) => Some(Accelerometer {
                resonance_hz,
                damping_ratio,
            }),
            (None, None) => None,
            _ => {
                return Err((
                    "resonance_hz",
                    "the accelerometer needs both resonance_hz and damping_ratio".into(),
                ));
            }
        };
        let adc = match (self.bits, self.range_m_per_s2) {
            (Some(bits), Some(range_m_per_s2)) => Some(Adc {
                bits,
                range_m_per_s2,
            }),
            (None, None) => None,
            _ => return Err(("bits", "the ADC needs both bits and range_m_per_s2".into())),
        };
        let daq = Daq {
            accelerometer,
            noise_m_per_s2_rms: self.noise_m_per_s2_rms,
            adc,
            seed: self.seed,
        };
        daq.check()?;
        Ok(daq)
    }
}
