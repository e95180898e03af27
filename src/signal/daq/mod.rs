//! The measurement chain's stages on plain numbers ([`crate::gearset::Daq`] the
//! settings): the accelerometer's resonance, run on the signal at the step rate before
//! the sensor is sampled ([`Sdof`]), then per sample additive noise ([`Noise`]) and the
//! ADC ([`Quantizer`]), joined in [`SampleChain`].

mod accelerometer;
mod adc;
mod noise;

pub use accelerometer::{Sdof, sdof_gain};
pub use adc::Quantizer;
pub use noise::Noise;

use crate::gearset::Daq;

/// The per-sample stages (noise, then the ADC) for the two sensor channels (ring,
/// transfer path), with the count of clipped values.
#[derive(Debug, Clone)]
pub struct SampleChain {
    noise: Option<Noise>,
    adc: Option<Quantizer>,
    clipped: u64,
}

impl SampleChain {
    /// The chain of `daq` (its noise seeded with `daq.seed`).
    pub fn new(daq: &Daq) -> Self {
        Self {
            noise: (daq.noise_m_per_s2_rms > 0.0)
                .then(|| Noise::new(daq.noise_m_per_s2_rms, daq.seed)),
            adc: daq.adc.map(|a| Quantizer::new(a.bits, a.range_m_per_s2)),
            clipped: 0,
        }
    }

    /// One sample of the (ring, transfer-path) channels through the chain; a NaN channel
    /// (a sensor the run does not compute) stays NaN and draws no noise.
    pub fn apply(&mut self, (ring, tp): (f64, f64)) -> (f64, f64) {
        let mut one = |x: f64| {
            if x.is_nan() {
                return x;
            }
            let x = match &mut self.noise {
                Some(n) => x + n.draw(),
                None => x,
            };
            match &self.adc {
                Some(q) => {
                    let (y, clipped) = q.convert(x);
                    self.clipped += u64::from(clipped);
                    y
                }
                None => x,
            }
        };
        let ring = one(ring);
        (ring, one(tp))
    }

    /// Values the ADC clipped so far.
    pub fn clipped(&self) -> u64 {
        self.clipped
    }
}
