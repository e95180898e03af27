//! The carrier angle of a signal, sample by sample: from a speed channel, from a
//! tachometer, or from a constant speed (issue 13, item 1). Angles are in carrier
//! revolutions, 0 at the first sample (speed, constant) or at the first tach pulse, and
//! increase with time; the speed must stay above zero (order tracking cannot unwrap a
//! reversing shaft).

use super::SignalError;

/// Fewest tach pulses accepted: three give the speed at every pulse by a parabola.
pub const MIN_TACH_PULSES: usize = 3;

/// The carrier angle at every sample of a signal.
#[derive(Debug, Clone, PartialEq)]
pub struct CarrierAngle {
    /// Angle at sample i, carrier revolutions.
    pub revs: Vec<f64>,
    /// Sample rate, Hz.
    pub fs_hz: f64,
    /// First and last sample where the angle is known (from a tach: the first and last
    /// pulse; otherwise the whole signal).
    pub valid: [usize; 2],
}

impl CarrierAngle {
    /// A constant speed `rpm` for `n` samples at `fs_hz`.
    pub fn constant(rpm: f64, n: usize, fs_hz: f64) -> Result<Self, SignalError> {
        if !(rpm.is_finite() && rpm > 0.0) {
            return Err(SignalError::Speed { index: 0, rpm });
        }
        let per_sample = rpm / 60.0 / fs_hz;
        Ok(Self {
            revs: (0..n).map(|i| i as f64 * per_sample).collect(),
            fs_hz,
            valid: [0, n.saturating_sub(1)],
        })
    }

    /// From a speed channel in rpm, one value per sample, integrated by the trapezoid
    /// rule (exact for a speed linear between samples).
    pub fn from_speed_rpm(rpm: &[f64], fs_hz: f64) -> Result<Self, SignalError> {
        if let Some((index, &v)) = rpm
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && **v > 0.0))
        {
            return Err(SignalError::Speed { index, rpm: v });
        }
        let half_dt_min = 0.5 / fs_hz / 60.0;
        let mut revs = Vec::with_capacity(rpm.len());
        let mut acc = 0.0;
        for (i, &v) in rpm.iter().enumerate() {
            if i > 0 {
                acc += (rpm[i - 1] + v) * half_dt_min;
            }
            revs.push(acc);
        }
        Ok(Self {
            revs,
            fs_hz,
            valid: [0, rpm.len().saturating_sub(1)],
        })
    }

    /// From a tachometer channel with `ppr` pulses per carrier revolution. A pulse is a
    /// rising edge through the upper threshold after the signal was below the lower one
    /// (thresholds at 60 % and 40 % of its range: hysteresis against noise), its time
    /// interpolated linearly between the two samples around the upper crossing. Pulse k
    /// is at angle k/ppr; the speed at each pulse is the slope of the parabola through it
    /// and its neighbours, and the angle between pulses a cubic Hermite curve on those
    /// angles and speeds (so the speed is interpolated between pulses, and a speed that
    /// changes linearly in time is followed exactly).
    pub fn from_tach(tach: &[f64], fs_hz: f64, ppr: u32) -> Result<Self, SignalError> {
        if ppr == 0 {
            return Err(SignalError::TachPulses { got: 0, need: 1 });
        }
        let times = tach_pulses(tach, fs_hz)?;
        let n = times.len();
        if n < MIN_TACH_PULSES {
            return Err(SignalError::TachPulses {
                got: n,
                need: MIN_TACH_PULSES,
            });
        }
        let step = 1.0 / f64::from(ppr);
        let slopes = pulse_speeds(&times, step);
        let mut revs = vec![f64::NAN; tach.len()];
        let first = (times[0] * fs_hz).ceil() as usize;
        let last = ((times[n - 1] * fs_hz).floor() as usize).min(tach.len().saturating_sub(1));
        let mut k = 0;
        for (i, r) in revs.iter_mut().enumerate().take(last + 1).skip(first) {
            let t = i as f64 / fs_hz;
            while k + 2 < n && times[k + 1] <= t {
                k += 1;
            }
            let h = times[k + 1] - times[k];
            let s = (t - times[k]) / h;
            let (s2, s3) = (s * s, s * s * s);
            let y0 = k as f64 * step;
            *r = (2.0 * s3 - 3.0 * s2 + 1.0) * y0
                + (s3 - 2.0 * s2 + s) * h * slopes[k]
                + (-2.0 * s3 + 3.0 * s2) * (y0 + step)
                + (s3 - s2) * h * slopes[k + 1];
        }
        Ok(Self {
            revs,
            fs_hz,
            valid: [first, last],
        })
    }

    /// The angle of samples `i0..i1` only, its valid span clipped to them
    /// ([`Self::has_valid_span`] says whether any of it is left).
    pub fn slice(&self, i0: usize, i1: usize) -> Self {
        let i1 = i1.min(self.revs.len());
        let i0 = i0.min(i1);
        Self {
            revs: self.revs[i0..i1].to_vec(),
            fs_hz: self.fs_hz,
            valid: [
                self.valid[0].max(i0) - i0,
                self.valid[1].min(i1.saturating_sub(1)).saturating_sub(i0),
            ],
        }
    }

    /// Whether the angle is known over more than one sample.
    pub fn has_valid_span(&self) -> bool {
        self.valid[1] > self.valid[0]
    }

    /// Mean carrier speed over the valid span, rpm (None without a valid span).
    pub fn mean_rpm(&self) -> Option<f64> {
        let [a, b] = self.valid;
        self.has_valid_span()
            .then(|| (self.revs[b] - self.revs[a]) * self.fs_hz / (b - a) as f64 * 60.0)
    }

    /// Carrier speed at sample i, rev/s (central difference of the angle).
    pub fn speed_rev_s(&self, i: usize) -> f64 {
        let [a, b] = self.valid;
        let (lo, hi) = (i.saturating_sub(1).max(a), (i + 1).min(b));
        if hi <= lo {
            return 0.0;
        }
        (self.revs[hi] - self.revs[lo]) * self.fs_hz / (hi - lo) as f64
    }
}

/// Times of the tach's pulses, s (see [`CarrierAngle::from_tach`]).
pub fn tach_pulses(tach: &[f64], fs_hz: f64) -> Result<Vec<f64>, SignalError> {
    if let Some((index, &value)) = tach.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(SignalError::NonFinite { index, value });
    }
    let (lo, hi) = tach
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if hi <= lo || hi.is_nan() || lo.is_nan() {
        return Err(SignalError::TachPulses { got: 0, need: 3 });
    }
    let (low, high) = (lo + 0.4 * (hi - lo), lo + 0.6 * (hi - lo));
    let mut armed = false;
    let mut out = Vec::new();
    for i in 1..tach.len() {
        if tach[i] < low {
            armed = true;
        } else if armed && tach[i] >= high && tach[i - 1] < high {
            let frac = (high - tach[i - 1]) / (tach[i] - tach[i - 1]);
            out.push((i as f64 - 1.0 + frac) / fs_hz);
            armed = false;
        }
    }
    Ok(out)
}

/// Speed (rev/s) at each pulse: the derivative of the parabola through the pulse and its
/// two neighbours (at the ends, through the first or last three pulses).
fn pulse_speeds(t: &[f64], step: f64) -> Vec<f64> {
    let n = t.len();
    // Derivative at t[j] of the parabola through (t[i], i step) for i = a, a+1, a+2.
    let at = |a: usize, j: usize| -> f64 {
        let (t0, t1, t2) = (t[a], t[a + 1], t[a + 2]);
        let (h0, h1) = (t1 - t0, t2 - t1);
        let (s0, s1) = (step / h0, step / h1);
        // Slope of the parabola at its middle point, then moved to t[j] by its constant
        // second derivative.
        let mid = (h1 * s0 + h0 * s1) / (h0 + h1);
        let curv = 2.0 * (s1 - s0) / (h0 + h1);
        mid + curv * (t[j] - t1)
    };
    (0..n)
        .map(|j| {
            let a = j.saturating_sub(1).min(n - 3);
            at(a, j)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A speed ramp integrates to the exact quadratic angle (trapezoid rule, linear speed).
    #[test]
    fn speed_ramp_integrates_exactly() {
        let fs = 1000.0;
        let rpm: Vec<f64> = (0..2001).map(|i| 60.0 + 120.0 * i as f64 / fs).collect();
        let a = CarrierAngle::from_speed_rpm(&rpm, fs).unwrap();
        // f_c = 1 + 2t rev/s: θ(2 s) = 2 + 4 = 6 rev.
        assert!((a.revs[2000] - 6.0).abs() < 1e-9, "{}", a.revs[2000]);
    }

    /// Pulses of a sine tach on a linear speed ramp give the angle to 1e-5 rev between
    /// pulses: the Hermite curve is exact for a quadratic angle; what is left is the
    /// linear interpolation of each threshold crossing between two samples.
    #[test]
    fn tach_follows_a_ramp() {
        let fs = 20_000.0;
        let theta = |t: f64| t + 0.5 * t * t; // f_c = 1 + t rev/s
        let ppr = 8;
        let tach: Vec<f64> = (0..60_000)
            .map(|i| (std::f64::consts::TAU * f64::from(ppr) * theta(i as f64 / fs)).sin())
            .collect();
        let a = CarrierAngle::from_tach(&tach, fs, ppr).unwrap();
        // Every pulse sits at the same phase of the tach: a constant angle offset.
        let i0 = a.valid[0];
        let offset = theta(i0 as f64 / fs) - a.revs[i0];
        let worst = (a.valid[0]..=a.valid[1])
            .map(|i| (theta(i as f64 / fs) - offset - a.revs[i]).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-5, "worst angle error {worst} rev");
        // f_c(1.5 s) = 2.5 rev/s.
        assert!((a.speed_rev_s(30_000) - 2.5).abs() < 1e-4);
    }

    /// A slice keeps the angles of its samples and clips the valid span; its mean speed
    /// is the slope over that span (60 rpm: 1 rev/s, exact to rounding).
    #[test]
    fn a_slice_clips_the_valid_span() {
        let a = CarrierAngle {
            revs: (0..100).map(|i| f64::from(i) / 10.0).collect(),
            fs_hz: 10.0,
            valid: [20, 80],
        };
        let s = a.slice(50, 100);
        assert_eq!((s.revs.len(), s.valid), (50, [0, 30]));
        assert_eq!(s.revs[0], 5.0);
        assert!((s.mean_rpm().unwrap() - 60.0).abs() < 1e-9);
        let before = a.slice(0, 10);
        assert!(!before.has_valid_span());
        assert_eq!(before.mean_rpm(), None);
    }

    #[test]
    fn bad_speeds_and_tachs_are_errors() {
        assert_eq!(
            CarrierAngle::from_speed_rpm(&[10.0, 0.0, 5.0], 100.0),
            Err(SignalError::Speed { index: 1, rpm: 0.0 })
        );
        let flat = vec![1.0; 100];
        assert!(matches!(
            CarrierAngle::from_tach(&flat, 100.0, 1),
            Err(SignalError::TachPulses { got: 0, .. })
        ));
        let two: Vec<f64> = (0..250).map(|i| f64::from(i % 100 > 50)).collect();
        assert_eq!(
            CarrierAngle::from_tach(&two, 100.0, 1),
            Err(SignalError::TachPulses { got: 2, need: 3 })
        );
    }
}
