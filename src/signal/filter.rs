//! Zero-phase Butterworth band-pass: design and forward–backward filtering by `sci-rs`
//! (SciPy's `butter(..., output='sos')` and `sosfiltfilt`, odd padding of 3(2n+1) samples).

use sci_rs::signal::filter::design::{
    DigitalFilter, FilterBandType, FilterOutputType, Sos, butter_dyn,
};
use sci_rs::signal::filter::sosfiltfilt_dyn;

use super::SignalError;

/// A designed band-pass filter.
#[derive(Debug, Clone)]
pub struct BandPass {
    /// Band edges, Hz: the −3 dB points of one pass.
    pub band_hz: [f64; 2],
    /// Prototype order (the band-pass has twice as many poles).
    pub order: usize,
    sos: Vec<Sos<f64>>,
}

impl BandPass {
    /// Designs an order-`order` Butterworth band-pass for [lo, hi] Hz at `fs_hz`.
    pub fn new(lo_hz: f64, hi_hz: f64, order: usize, fs_hz: f64) -> Result<Self, SignalError> {
        let nyq = fs_hz / 2.0;
        if !(lo_hz.is_finite() && hi_hz.is_finite() && lo_hz > 0.0 && hi_hz < nyq && lo_hz < hi_hz)
        {
            return Err(SignalError::Band {
                lo_hz,
                hi_hz,
                nyquist_hz: nyq,
            });
        }
        if !(1..=10).contains(&order) {
            return Err(SignalError::Order(order));
        }
        let filter = butter_dyn(
            order,
            vec![lo_hz, hi_hz],
            Some(FilterBandType::Bandpass),
            Some(false),
            Some(FilterOutputType::Sos),
            Some(fs_hz),
        );
        let DigitalFilter::Sos(sos) = filter else {
            unreachable!("butter_dyn returns the requested SOS form")
        };
        Ok(Self {
            band_hz: [lo_hz, hi_hz],
            order,
            sos: sos.sos,
        })
    }

    /// Fewest samples [`Self::filtfilt`] accepts (its edge padding needs more).
    pub fn min_len(&self) -> usize {
        3 * (2 * self.sos.len() + 1) + 1
    }

    /// Zero-phase filtering (forward, then backward).
    pub fn filtfilt(&self, x: &[f64]) -> Result<Vec<f64>, SignalError> {
        if x.len() < self.min_len() {
            return Err(SignalError::TooShort {
                got: x.len(),
                need: self.min_len(),
                what: "band-pass filtering",
            });
        }
        Ok(sosfiltfilt_dyn(x.iter(), &self.sos))
    }

    /// Magnitude of one pass at `f_hz` (|H(e^{jω})|).
    pub fn magnitude(&self, f_hz: f64, fs_hz: f64) -> f64 {
        let w = std::f64::consts::TAU * f_hz / fs_hz;
        let z1 = rustfft::num_complex::Complex64::from_polar(1.0, -w);
        let z2 = z1 * z1;
        self.sos
            .iter()
            .map(|s| {
                ((s.b[0] + z1 * s.b[1] + z2 * s.b[2]) / (s.a[0] + z1 * s.a[1] + z2 * s.a[2])).norm()
            })
            .product()
    }
}
