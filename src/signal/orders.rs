//! Computed order tracking (issue 13, item 2): a signal resampled at constant steps of
//! carrier angle, with a low-pass filter that follows the speed, and its order spectrum.
//!
//! The resampler is Smith's band-limited interpolation (J. O. Smith, "Digital Audio
//! Resampling", CCRMA, <https://ccrma.stanford.edu/~jos/resample/>): each output sample is
//! Σ x\[i\] r h(r (i − t)) at the fractional input position t where the carrier reaches the
//! output's angle, h a Kaiser-windowed sinc read from a table (linear interpolation between
//! 256 entries per zero crossing, 8 zero crossings each side, β = 5) and r the cutoff
//! relative to the input's Nyquist frequency. r follows the speed: r = min(1, spr f_c(t) /
//! f_s), so that the filter cuts at the output's Nyquist order spr/2 whatever the speed —
//! the anti-alias filter before resampling. Its transition band runs from 0.8 to 1.2 ×
//! spr/2: what lies above 1.2 × spr/2 is attenuated by ≈ 54 dB (Kaiser's formula for this
//! length and width), and what the transition lets through folds onto orders above
//! 0.8 × spr/2 only, so every order up to 0.8 × spr/2 is clean, and passed within 0.25 %
//! (the kernel's pass-band ripple, largest near the transition: +0.25 % at order 294 of
//! 768 samples a revolution, measured by the test `pass_band_gain_up_to_the_clean_order`,
//! `cargo test --lib pass_band -- --nocapture`). Each
//! output is divided by its kernel's sum (unit gain at DC). Written here because the
//! resampling crates (rubato, libsamplerate's ports) convert between two fixed rates;
//! order tracking needs the output at angle-given instants with a cutoff that moves with
//! the speed.

use super::SignalError;
use super::angle::CarrierAngle;

const ZERO_CROSSINGS: usize = 8;
const TABLE_PER_ZC: usize = 256;
const KAISER_BETA: f64 = 5.0;
/// The highest order kept clean (no aliases, passed within 0.25 %) is this fraction of spr/2.
pub const PASS_FRACTION: f64 = 0.8;

/// A signal sampled at constant carrier-angle steps.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleSignal {
    /// Sample j lies at carrier angle (`first_index` + j) / `samples_per_rev` revolutions.
    pub samples: Vec<f64>,
    /// Samples per carrier revolution.
    pub samples_per_rev: f64,
    /// The angle index of the first sample (see `samples`).
    pub first_index: i64,
}

impl AngleSignal {
    /// Carrier angle of sample j, revolutions.
    pub fn revs(&self, j: usize) -> f64 {
        (self.first_index + j as i64) as f64 / self.samples_per_rev
    }

    /// The samples of the whole revolutions inside the signal (integer `samples_per_rev`
    /// only): starting at the first multiple of it, `revolutions × spr` samples, and that
    /// count of revolutions.
    pub fn whole_revolutions(&self) -> (&[f64], usize) {
        let spr = self.samples_per_rev.round() as i64;
        let start = (-self.first_index).rem_euclid(spr) as usize;
        if start >= self.samples.len() {
            return (&[], 0);
        }
        let revs = (self.samples.len() - start) / spr as usize;
        (&self.samples[start..start + revs * spr as usize], revs)
    }
}

/// The band-limited resampler (its kernel table, built once).
#[derive(Debug, Clone)]
pub struct OrderResampler {
    /// (h(u), h(u + 1/TABLE_PER_ZC) − h(u)) at u = k / TABLE_PER_ZC, k = 0..=ZC·TABLE_PER_ZC
    /// (the last entry 0): a value and its slope in one load.
    table: Vec<[f64; 2]>,
}

impl Default for OrderResampler {
    fn default() -> Self {
        let n = ZERO_CROSSINGS * TABLE_PER_ZC;
        let i0 = bessel_i0(KAISER_BETA);
        let h = |k: usize| -> f64 {
            if k >= n {
                return 0.0;
            }
            let u = k as f64 / TABLE_PER_ZC as f64;
            let x = u / ZERO_CROSSINGS as f64;
            let sinc = if k == 0 {
                1.0
            } else {
                (std::f64::consts::PI * u).sin() / (std::f64::consts::PI * u)
            };
            sinc * bessel_i0(KAISER_BETA * (1.0 - x * x).sqrt()) / i0
        };
        let table = (0..=n).map(|k| [h(k), h(k + 1) - h(k)]).collect();
        Self { table }
    }
}

impl OrderResampler {
    /// Σ x[k] h(r (k − t)) and Σ h(r (k − t)) over `x` = the input's samples lo..=hi
    /// (every |k − t| ≤ ZC / r). The table position of tap k is |k − t| r TABLE_PER_ZC,
    /// stepped by a constant; each tap is a value-and-slope load and a linear
    /// interpolation. Four lanes of partial sums keep the sums in registers and the
    /// additions independent (one chain was latency-bound, 4× slower).
    #[inline]
    fn taps(&self, x: &[f64], lo: usize, t: f64, r: f64) -> (f64, f64) {
        let step = r * TABLE_PER_ZC as f64;
        let last = self.table.len() - 1;
        let tab = &self.table[..];
        let h = |pos: f64| -> f64 {
            let pos = pos.abs();
            let k = (pos as usize).min(last);
            let [h0, dh] = tab[k];
            h0 + (pos - k as f64) * dh
        };
        let mut u = (lo as f64 - t) * step;
        let (mut acc, mut norm) = ([0.0; 4], [0.0; 4]);
        let mut chunks = x.chunks_exact(4);
        for c in &mut chunks {
            for l in 0..4 {
                let w = h(u + l as f64 * step);
                acc[l] += c[l] * w;
                norm[l] += w;
            }
            u += 4.0 * step;
        }
        let (mut a, mut n) = (
            acc[0] + acc[1] + acc[2] + acc[3],
            norm[0] + norm[1] + norm[2] + norm[3],
        );
        for (l, &xv) in chunks.remainder().iter().enumerate() {
            let w = h(u + l as f64 * step);
            a += xv * w;
            n += w;
        }
        (a, n)
    }

    /// `x` (sampled with `angle`, same length) at `samples_per_rev` samples per carrier
    /// revolution, over the angles where the whole kernel lies inside the angle's valid
    /// samples. Errors when that leaves fewer than two samples.
    pub fn resample(
        &self,
        x: &[f64],
        angle: &CarrierAngle,
        samples_per_rev: f64,
    ) -> Result<AngleSignal, SignalError> {
        if !(samples_per_rev.is_finite() && samples_per_rev >= 4.0) {
            return Err(SignalError::SamplesPerRev(samples_per_rev));
        }
        let revs = &angle.revs;
        let fs = angle.fs_hz;
        let [v0, v1] = angle.valid;
        let v1 = v1.min(x.len().saturating_sub(1));
        if v1 < v0 + 2 {
            return Err(SignalError::TooShort {
                got: v1.saturating_sub(v0) + 1,
                need: 3,
                what: "order tracking",
            });
        }
        let mut out = Vec::new();
        let mut first_index = None;
        let mut j = (revs[v0] * samples_per_rev).ceil() as i64;
        let mut i = v0;
        loop {
            let theta = j as f64 / samples_per_rev;
            while i < v1 && revs[i + 1] <= theta {
                i += 1;
            }
            if i >= v1 {
                break;
            }
            let d = revs[i + 1] - revs[i];
            let t = i as f64 + (theta - revs[i]) / d;
            let r = (samples_per_rev * d).min(1.0);
            let half = ZERO_CROSSINGS as f64 / r;
            let (lo, hi) = ((t - half).ceil(), (t + half).floor());
            if lo < v0 as f64 {
                j += 1;
                continue;
            }
            if hi > v1 as f64 {
                break;
            }
            let (lo, hi) = (lo as usize, hi as usize);
            let (acc, norm) = self.taps(&x[lo..=hi], lo, t, r);
            out.push(acc / norm);
            first_index.get_or_insert(j);
            j += 1;
        }
        match first_index {
            Some(first_index) if out.len() >= 2 => Ok(AngleSignal {
                samples: out,
                samples_per_rev,
                first_index,
            }),
            _ => Err(SignalError::TooShort {
                got: x.len(),
                need: (2.0 * ZERO_CROSSINGS as f64 * fs / (samples_per_rev * 0.1)) as usize,
                what: "order tracking (the filter needs this many samples around each output)",
            }),
        }
    }
}

/// Modified Bessel function I₀ by its power series (converges for every argument used
/// here, |x| ≤ 10, to round-off in < 40 terms).
fn bessel_i0(x: f64) -> f64 {
    let q = x * x / 4.0;
    let (mut term, mut sum) = (1.0, 1.0);
    for k in 1..60 {
        term *= q / (k * k) as f64;
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

/// Default samples per revolution: z_r ⌈2.5 H⌉, so that 2.5× the highest mesh order of
/// interest (H z_r) fits below spr, and a mesh period is a whole number of samples.
pub fn default_samples_per_rev(ring_teeth: u32, mesh_harmonics: u32) -> usize {
    ring_teeth as usize * (2.5 * f64::from(mesh_harmonics.max(1))).ceil() as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sine at order 7 on a constant speed comes out as the same sine in angle, to
    /// 1e-3 of its amplitude (the table and the window's pass-band ripple).
    #[test]
    fn constant_speed_sine() {
        let fs = 8000.0;
        let n = 40_000;
        let angle = CarrierAngle::constant(300.0, n, fs).unwrap();
        let x: Vec<f64> = angle
            .revs
            .iter()
            .map(|r| (std::f64::consts::TAU * 7.0 * r).sin())
            .collect();
        let a = OrderResampler::default()
            .resample(&x, &angle, 64.0)
            .unwrap();
        let worst = a
            .samples
            .iter()
            .enumerate()
            .map(|(j, v)| (v - (std::f64::consts::TAU * 7.0 * a.revs(j)).sin()).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-3, "{worst}");
        let (whole, revs) = a.whole_revolutions();
        assert_eq!(whole.len(), revs * 64);
        assert!(revs >= 23, "{revs} of 25 revolutions kept");
    }

    /// An order above the output's Nyquist order is removed (≥ 50 dB) instead of folding.
    #[test]
    fn high_orders_do_not_alias() {
        let fs = 8000.0;
        let angle = CarrierAngle::constant(300.0, 40_000, fs).unwrap();
        // Order 40 at 32 samples per rev would alias onto order 8.
        let x: Vec<f64> = angle
            .revs
            .iter()
            .map(|r| (std::f64::consts::TAU * 40.0 * r).sin())
            .collect();
        let a = OrderResampler::default()
            .resample(&x, &angle, 32.0)
            .unwrap();
        let rms = (a.samples.iter().map(|v| v * v).sum::<f64>() / a.samples.len() as f64).sqrt();
        assert!(rms < 0.707 * 10f64.powf(-50.0 / 20.0), "{rms}");
    }

    /// The pass band's gain, measured: a unit sine at every order from 1 to the clean
    /// limit (0.8 × spr/2 = 307 at yang2017's 768 samples a revolution), 180 rpm, 40 kHz,
    /// resampled and fitted by least squares over whole revolutions. The largest gain
    /// error is printed (`cargo test --lib pass_band -- --nocapture`) and bounded
    /// at 0.3 %: the Kaiser kernel's (β = 5) ripple near the transition band reads
    /// +0.25 % (order 294, issue 43), the figure the guide states.
    #[test]
    fn pass_band_gain_up_to_the_clean_order() {
        let (fs, rpm, spr) = (40_000.0, 180.0, 768.0);
        let angle = CarrierAngle::constant(rpm, 60_000, fs).unwrap();
        let resampler = OrderResampler::default();
        let clean = (PASS_FRACTION * spr / 2.0).floor() as usize;
        let (mut worst, mut at) = (0.0_f64, 0);
        for k in 1..=clean {
            let w = std::f64::consts::TAU * k as f64;
            let x: Vec<f64> = angle.revs.iter().map(|r| (w * r).sin()).collect();
            let a = resampler.resample(&x, &angle, spr).unwrap();
            let (whole, revs) = a.whole_revolutions();
            assert!(revs >= 3, "{revs} revolutions");
            // `whole` starts at a whole revolution, so its sample j lies at j / spr
            // revolutions past a multiple of 2π at order k. Over whole revolutions sin and
            // cos at order k are orthogonal, each of norm n/2.
            let n = whole.len() as f64;
            let (mut s, mut c) = (0.0, 0.0);
            for (j, v) in whole.iter().enumerate() {
                let th = w * j as f64 / spr;
                s += v * th.sin();
                c += v * th.cos();
            }
            let gain = (s * s + c * c).sqrt() * 2.0 / n;
            if (gain - 1.0).abs() > worst.abs() {
                (worst, at) = (gain - 1.0, k);
            }
        }
        println!(
            "pass band: largest gain error {:+.3} % at order {at}",
            100.0 * worst
        );
        assert!(worst.abs() < 3e-3, "{worst} at order {at}");
    }

    #[test]
    fn bad_samples_per_rev() {
        let angle = CarrierAngle::constant(60.0, 100, 100.0).unwrap();
        assert_eq!(
            OrderResampler::default().resample(&[0.0; 100], &angle, 1.0),
            Err(SignalError::SamplesPerRev(1.0))
        );
        assert_eq!(default_samples_per_rev(96, 3), 768);
    }
}
