//! Zero-phase Butterworth band-pass. The design is `sci-rs`'s (SciPy's
//! `butter(..., output='sos')`), and so are the steady-state initial conditions
//! (`sosfilt_zi`). The forward–backward pass is SciPy's `sosfiltfilt` (odd extension of
//! 3(2n+1) samples at both ends), written here with reused buffers and, for long
//! signals, two interleaved lanes (see `pass_fixed`); a unit test checks that it equals
//! `sci-rs`'s `sosfiltfilt` to round-off.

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
    /// Samples after which any start-up transient has decayed below 1e-32 of its size
    /// (twice the 1e-16 decay length of the slowest pole: margin for the cascade).
    settle: usize,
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
        let settle = settle_len(&sos);
        Ok(Self {
            band_hz: [lo_hz, hi_hz],
            order,
            sos,
            zi,
            settle,
        })
    }

    /// Fewest samples [`Self::filtfilt`] accepts (its edge padding needs more).
    pub fn min_len(&self) -> usize {
        3 * (2 * self.sos.len() + 1) + 1
    }

    /// Zero-phase filtering (forward, then backward).
    pub fn filtfilt(&self, x: &[f64]) -> Result<Vec<f64>, SignalError> {
        let mut out = Vec::new();
        self.filtfilt_into(x, &mut out)?;
        Ok(out)
    }

    /// [`Self::filtfilt`] into a caller's buffer.
    pub fn filtfilt_into(&self, x: &[f64], out: &mut Vec<f64>) -> Result<(), SignalError> {
        if x.len() < self.min_len() {
            return Err(SignalError::TooShort {
                got: x.len(),
                need: self.min_len(),
                what: "band-pass filtering",
            });
        }
        let n = x.len();
        let pad = 3 * (2 * self.sos.len() + 1);
        out.clear();
        out.extend((1..=pad).rev().map(|i| 2.0 * x[0] - x[i]));
        out.extend_from_slice(x);
        out.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
        self.pass(out);
        out.reverse();
        self.pass(out);
        out.reverse();
        out.drain(..pad);
        out.truncate(n);
        Ok(())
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

    /// Filters `buf` in place, forward in time, from the steady state of its first sample
    /// (transposed direct form II per section).
    fn pass(&self, buf: &mut [f64]) {
        // One instance per section count keeps the cascade unrolled.
        macro_rules! cascade {
            ($($n:literal),*) => {
                match self.sos.len() {
                    $($n => self.pass_fixed::<$n>(buf),)*
                    n => unreachable!("orders 1..=10 give 1..=10 sections, got {n}"),
                }
            };
        }
        cascade!(1, 2, 3, 4, 5, 6, 7, 8, 9, 10)
    }

    /// The cascade's recursion is latency-bound (one sample per biquad latency). Long
    /// signals are therefore filtered as two interleaved lanes: lane A the first part from
    /// the true initial state, lane B the rest, started `settle` samples early from the
    /// steady state of its first warm-up sample, its warm-up output discarded. After
    /// `settle` samples lane B's start-up error is below 1e-32 of the signal: the result
    /// equals the single-lane one to round-off, at nearly twice the speed.
    fn pass_fixed<const S: usize>(&self, buf: &mut [f64]) {
        let coef: [[f64; 5]; S] = std::array::from_fn(|i| {
            let s = &self.sos[i];
            [s.b[0], s.b[1], s.b[2], s.a[1], s.a[2]]
        });
        let init = |x0: f64| -> [[f64; 2]; S] {
            std::array::from_fn(|i| [self.zi[i][0] * x0, self.zi[i][1] * x0])
        };
        let run = |z: &mut [[f64; 2]; S], mut x: f64| -> f64 {
            for i in 0..S {
                let [b0, b1, b2, a1, a2] = coef[i];
                let y = b0 * x + z[i][0];
                z[i][0] = b1 * x - a1 * y + z[i][1];
                z[i][1] = b2 * x - a2 * y;
                x = y;
            }
            x
        };
        let (n, l) = (buf.len(), self.settle);
        if n < 4 * l {
            let mut z = init(buf[0]);
            for v in buf.iter_mut() {
                *v = run(&mut z, *v);
            }
            return;
        }
        let h = (n + l) / 2;
        let warm = buf[h - l..h].to_vec();
        let (a, b) = buf.split_at_mut(h);
        let mut za = init(a[0]);
        let mut zb = init(warm[0]);
        for (va, &wb) in a[..l].iter_mut().zip(&warm) {
            *va = run(&mut za, *va);
            run(&mut zb, wb);
        }
        let mut b_iter = b.iter_mut();
        for va in a[l..].iter_mut() {
            *va = run(&mut za, *va);
            if let Some(vb) = b_iter.next() {
                *vb = run(&mut zb, *vb);
            }
        }
        for vb in b_iter {
            *vb = run(&mut zb, *vb);
        }
    }
}

/// Settle length of a cascade: twice the samples its slowest pole (radius r) needs to
/// decay by 1e-16, r from each section's denominator 1 + a1 z⁻¹ + a2 z⁻².
fn settle_len(sos: &[Sos<f64>]) -> usize {
    let r = sos
        .iter()
        .map(|s| {
            let (a1, a2) = (s.a[1] / s.a[0], s.a[2] / s.a[0]);
            let disc = a1 * a1 - 4.0 * a2;
            if disc < 0.0 {
                a2.sqrt()
            } else {
                ((a1.abs() + disc.sqrt()) / 2.0).abs()
            }
        })
        .fold(0.0_f64, f64::max);
    if r >= 1.0 || !r.is_finite() {
        return usize::MAX / 8;
    }
    (2.0 * (1e-16_f64).ln() / r.max(1e-300).ln()).ceil() as usize + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Agrees with `sci-rs`'s `sosfiltfilt` (SciPy's algorithm) to round-off, for a
    /// short signal (one lane) and a long one (two lanes).
    #[test]
    fn matches_sci_rs_sosfiltfilt() {
        let fs = 40_000.0;
        let f = BandPass::new(1700.0, 2500.0, 4, fs).unwrap();
        assert!(
            4 * f.settle < 100_000 && 4 * f.settle > 5000,
            "settle {}",
            f.settle
        );
        for len in [5000, 100_000] {
            compare(&f, len);
        }
    }

    fn compare(f: &BandPass, len: usize) {
        let x: Vec<f64> = (0..len)
            .map(|i| ((i as f64) * 0.37).sin() + 0.3 * ((i as f64) * 0.051).cos() + 0.2)
            .collect();
        let ours = f.filtfilt(&x).unwrap();
        let theirs = sci_rs::signal::filter::sosfiltfilt_dyn(x.iter(), &f.sos);
        let scale = theirs.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert_eq!(ours.len(), theirs.len());
        for (a, b) in ours.iter().zip(&theirs) {
            assert!((a - b).abs() < 1e-9 * scale, "{a} vs {b}");
        }
    }
}
