//! Zero-phase Butterworth band-pass. The design is `sci-rs`'s (SciPy's
//! `butter(..., output='sos')`), and so are the steady-state initial conditions
//! (`sosfilt_zi`). The forward–backward pass is SciPy's `sosfiltfilt` (odd extension of
//! 3(2n+1) samples at both ends), written here as one allocation-light loop: `sci-rs`'s
//! version collects through nalgebra vectors and takes twice as long; a unit test checks
//! the two agree.

use sci_rs::signal::filter::design::{
    DigitalFilter, FilterBandType, FilterOutputType, Sos, butter_dyn,
};
use sci_rs::signal::filter::sosfilt_zi_dyn;

use super::SignalError;

/// A designed band-pass filter.
#[derive(Debug, Clone)]
pub struct BandPass {
    /// Band edges, Hz: the −3 dB points of one pass.
    pub band_hz: [f64; 2],
    /// Prototype order (the band-pass has twice as many poles).
    pub order: usize,
    sos: Vec<Sos<f64>>,
    /// Steady-state initial conditions of each section for a unit step input.
    zi: Vec<[f64; 2]>,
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
        let mut sos = sos.sos;
        sosfilt_zi_dyn::<f64, _, Sos<f64>>(sos.iter_mut());
        let zi = sos.iter().map(|s| [s.zi0, s.zi1]).collect();
        Ok(Self {
            band_hz: [lo_hz, hi_hz],
            order,
            sos,
            zi,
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
        let n = x.len();
        let pad = 3 * (2 * self.sos.len() + 1);
        let mut ext = Vec::with_capacity(n + 2 * pad);
        ext.extend((1..=pad).rev().map(|i| 2.0 * x[0] - x[i]));
        ext.extend_from_slice(x);
        ext.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
        self.pass(ext.iter_mut());
        self.pass(ext.iter_mut().rev());
        ext.drain(..pad);
        ext.truncate(n);
        Ok(ext)
    }

    /// Filters the samples in place, in iteration order, from the steady state of the
    /// first sample (transposed direct form II per section).
    fn pass<'a>(&self, samples: impl Iterator<Item = &'a mut f64>) {
        let mut samples = samples.peekable();
        let Some(first) = samples.peek().map(|v| **v) else {
            return;
        };
        let mut state: Vec<[f64; 2]> = self
            .zi
            .iter()
            .map(|z| [z[0] * first, z[1] * first])
            .collect();
        for v in samples {
            let mut x = *v;
            for (s, z) in self.sos.iter().zip(state.iter_mut()) {
                let y = s.b[0] * x + z[0];
                z[0] = s.b[1] * x - s.a[1] * y + z[1];
                z[1] = s.b[2] * x - s.a[2] * y;
                x = y;
            }
            *v = x;
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Agrees with `sci-rs`'s `sosfiltfilt` (SciPy's algorithm) to round-off.
    #[test]
    fn matches_sci_rs_sosfiltfilt() {
        let fs = 40_000.0;
        let f = BandPass::new(1700.0, 2500.0, 4, fs).unwrap();
        let x: Vec<f64> = (0..5000)
            .map(|i| ((i as f64) * 0.37).sin() + 0.3 * ((i as f64) * 0.051).cos() + 0.2)
            .collect();
        let ours = f.filtfilt(&x).unwrap();
        let theirs = sci_rs::signal::filter::sosfiltfilt_dyn(x.iter(), &f.sos);
        let scale = theirs.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (a, b) in ours.iter().zip(&theirs) {
            assert!((a - b).abs() < 1e-9 * scale, "{a} vs {b}");
        }
    }
}
