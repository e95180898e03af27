//! Time-domain statistics of a signal window.

use serde::Serialize;

/// RMS, peak, peak-to-peak, crest factor and kurtosis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    /// Root mean square, signal units.
    pub rms: f64,
    /// Largest |x|.
    pub peak: f64,
    /// max − min.
    pub peak_to_peak: f64,
    /// peak / RMS.
    pub crest_factor: f64,
    /// Fourth standardised moment (3 for a Gaussian signal; MATLAB's `kurtosis`).
    pub kurtosis: f64,
}

impl Stats {
    /// Statistics of `x` (non-empty).
    pub fn of(x: &[f64]) -> Self {
        let n = x.len().max(1) as f64;
        let mean = x.iter().sum::<f64>() / n;
        let (mut m2, mut m4, mut sq) = (0.0, 0.0, 0.0);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &v in x {
            let d = v - mean;
            m2 += d * d;
            m4 += d * d * d * d;
            sq += v * v;
            lo = lo.min(v);
            hi = hi.max(v);
        }
        let rms = (sq / n).sqrt();
        let peak = lo.abs().max(hi.abs());
        let var = m2 / n;
        Self {
            rms,
            peak,
            peak_to_peak: hi - lo,
            crest_factor: if rms > 0.0 { peak / rms } else { 0.0 },
            kurtosis: if var > 0.0 {
                (m4 / n) / (var * var)
            } else {
                0.0
            },
        }
    }
}
