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
    /// The noise given as a signal-to-noise ratio instead, dB (None: `noise_m_per_s2_rms`
    /// decides): the noise RMS is the clean signal's RMS over the analysed window times
    /// 10^(−snr/20), measured by a clean pass of the same run before it
    /// ([`crate::dynamics::resolve_snr`]). Exclusive with `noise_m_per_s2_rms`.
    pub snr_db: Option<f64>,
    /// The ADC (after the noise).
    pub adc: Option<Adc>,
    /// The noise generator's seed (the same seed, the same bits).
    pub seed: u64,
}

impl Daq {
    /// Whether any stage is on.
    pub fn is_on(&self) -> bool {
        self.accelerometer.is_some()
            || self.noise_m_per_s2_rms > 0.0
            || self.snr_db.is_some()
            || self.adc.is_some()
    }

    /// The noise RMS that gives `snr_db` on a signal of RMS `signal_rms` (m/s²): the
    /// power ratio's definition, SNR = 20 log10(RMS_signal / RMS_noise).
    pub fn noise_rms_for_snr(signal_rms: f64, snr_db: f64) -> f64 {
        signal_rms * 10f64.powf(-snr_db / 20.0)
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
        if let Some(snr) = self.snr_db {
            if !(snr.is_finite() && (SNR_DB_MIN..=SNR_DB_MAX).contains(&snr)) {
                return Err((
                    "snr_db",
                    format!("must be in [{SNR_DB_MIN}, {SNR_DB_MAX}] dB, got {snr}"),
                ));
            }
            if self.noise_m_per_s2_rms > 0.0 {
                return Err((
                    "snr_db",
                    format!(
                        "and noise_m_per_s2_rms ({}) both set the noise: give one of them",
                        self.noise_m_per_s2_rms
                    ),
                ));
            }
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

/// The range of `snr_db`, dB: from noise 10× the signal's RMS to noise 10⁻⁶ of it.
pub const SNR_DB_MIN: f64 = -20.0;
/// See [`SNR_DB_MIN`].
pub const SNR_DB_MAX: f64 = 120.0;

/// `[daq]` as written in a preset (every key optional; the accelerometer needs both of
/// its keys, the ADC both of its).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DaqFile {
    resonance_hz: Option<f64>,
    damping_ratio: Option<f64>,
    #[serde(default)]
    noise_m_per_s2_rms: f64,
    snr_db: Option<f64>,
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
            snr_db: self.snr_db,
            adc,
            seed: self.seed,
        };
        daq.check()?;
        Ok(daq)
    }
}
