//! The anti-alias stage of a data-acquisition system: a linear-phase low-pass FIR on the
//! 1/dt-rate sensor signal, evaluated only at the output samples (polyphase decimation).
//!
//! Design (Kaiser window method; Kaiser, "Nonrecursive digital filter design using the
//! I0-sinh window function", Proc. IEEE ISCAS 1974; Oppenheim & Schafer, *Discrete-Time
//! Signal Processing*, 3rd ed., §7.6.1): for a decimation factor R (input rate R·fs) the
//! pass band ends at 0.4 fs and the stop band starts at 0.5 fs (the output Nyquist
//! frequency), so nothing that folds onto [0, 0.5 fs] passes with more than −A dB. With
//! ripple A = 90 dB (10 dB margin on the 80 dB asked of it), β = 0.1102 (A − 8.7) and the
//! length N = ⌈(A − 8) / (2.285 Δω)⌉ + 1, Δω = 2π·0.1/R; the ideal response is the sinc of
//! cut-off 0.45 fs, normalised to unit gain at 0 Hz. The delay is (N − 1)/2 input steps.
//!
//! Written here because no maintained Rust crate in this build offers a Kaiser FIR design
//! (sci-rs 0.4 has IIR designs only); the taps are checked against the specification by
//! their own frequency response in the tests.

/// Stop-band attenuation the design aims at, dB.
pub const DESIGN_ATTENUATION_DB: f64 = 90.0;
/// End of the pass band as a fraction of the output rate.
pub const PASS_EDGE: f64 = 0.4;
/// Start of the stop band as a fraction of the output rate.
pub const STOP_EDGE: f64 = 0.5;

/// A streaming decimator: push every input sample, read the filtered value at the last
/// input whenever an output sample is due.
#[derive(Debug, Clone)]
pub struct Decimator {
    taps: Vec<f64>,
    /// The last N inputs, stored twice so that the newest N are always contiguous,
    /// oldest first from `head`.
    history: Vec<f64>,
    head: usize,
    /// The same inputs newest first from `reversed_head`: the folded sum then reads both
    /// halves of the window in ascending order, which the compiler vectorises (reading
    /// one half backwards, it did not: 2.5× the instructions per output).
    reversed: Vec<f64>,
    reversed_head: usize,
}

impl Decimator {
    /// A decimator for factor `r` (≥ 1; 1 passes the signal through).
    pub fn new(r: u64) -> Self {
        let taps = design(r);
        let n = taps.len();
        Self {
            taps,
            history: vec![0.0; 2 * n],
            head: 0,
            reversed: vec![0.0; 2 * n],
            reversed_head: 0,
        }
    }

    /// Number of taps N.
    pub fn len(&self) -> usize {
        self.taps.len()
    }

    /// Always false (a filter has at least one tap); for clippy's `len` rule.
    pub fn is_empty(&self) -> bool {
        self.taps.is_empty()
    }

    /// The group delay, in input steps: (N − 1)/2.
    pub fn delay_steps(&self) -> f64 {
        (self.taps.len() - 1) as f64 / 2.0
    }

    /// The filter's coefficients.
    pub fn taps(&self) -> &[f64] {
        &self.taps
    }

    /// Takes one input sample.
    #[inline]
    pub fn push(&mut self, x: f64) {
        let n = self.taps.len();
        self.history[self.head] = x;
        self.history[self.head + n] = x;
        self.head += 1;
        if self.head == n {
            self.head = 0;
        }
        self.reversed_head = if self.reversed_head == 0 {
            n - 1
        } else {
            self.reversed_head - 1
        };
        self.reversed[self.reversed_head] = x;
        self.reversed[self.reversed_head + n] = x;
    }

    /// The filtered value at the newest input: Σ h_k x[n − k]. The taps are symmetric
    /// (h_k = h_{N−1−k}, linear phase), so the sum is folded: Σ h_k (x_k + x_{N−1−k}) over
    /// the first half, half the multiplications.
    pub fn output(&self) -> f64 {
        let n = self.taps.len();
        // history[head..head + n] holds x[n − N + 1] .. x[n], oldest first; reversed
        // [reversed_head..] the same newest first, so newest[k] = window[N − 1 − k].
        let window = &self.history[self.head..self.head + n];
        let newest = &self.reversed[self.reversed_head..self.reversed_head + n];
        let half = n / 2;
        let (taps, front, back) = (&self.taps[..half], &window[..half], &newest[..half]);
        let mut acc = [0.0; 4];
        let (t4, f4, b4) = (
            taps.chunks_exact(4),
            front.chunks_exact(4),
            back.chunks_exact(4),
        );
        let tail = t4
            .remainder()
            .iter()
            .zip(f4.remainder())
            .zip(b4.remainder());
        for ((t, f), b) in t4.zip(f4).zip(b4) {
            for (a, ((t, f), b)) in acc.iter_mut().zip(t.iter().zip(f).zip(b)) {
                *a += t * (f + b);
            }
        }
        let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
        for ((t, f), b) in tail {
            s += t * (f + b);
        }
        if n % 2 == 1 {
            s += self.taps[half] * window[half];
        }
        s
    }
}

/// The Kaiser-window low-pass for decimation by `r` (see the module documentation).
pub fn design(r: u64) -> Vec<f64> {
    if r <= 1 {
        return vec![1.0];
    }
    let r = r as f64;
    let a = DESIGN_ATTENUATION_DB;
    let beta = 0.1102 * (a - 8.7);
    let dw = std::f64::consts::TAU * (STOP_EDGE - PASS_EDGE) / r;
    let len = ((a - 8.0) / (2.285 * dw)).ceil() as usize + 1;
    // An odd length puts the centre on a tap (a whole-step delay).
    let len = len | 1;
    let fc = (PASS_EDGE + STOP_EDGE) / 2.0 / r; // cycles per input sample
    let mid = (len - 1) as f64 / 2.0;
    let i0_beta = bessel_i0(beta);
    let mut taps: Vec<f64> = (0..len)
        .map(|k| {
            let m = k as f64 - mid;
            let ideal = if m == 0.0 {
                2.0 * fc
            } else {
                (std::f64::consts::TAU * fc * m).sin() / (std::f64::consts::PI * m)
            };
            let x = m / mid;
            ideal * bessel_i0(beta * (1.0 - x * x).max(0.0).sqrt()) / i0_beta
        })
        .collect();
    let sum: f64 = taps.iter().sum();
    for t in &mut taps {
        *t /= sum;
    }
    taps
}

/// The modified Bessel function I0 by its power series Σ ((x/2)^k / k!)², summed until
/// the terms fall below 1e-17 of the sum (β ≤ 10 here: about 30 terms).
fn bessel_i0(x: f64) -> f64 {
    let mut sum = 1.0;
    let mut term = 1.0;
    let half = x / 2.0;
    for k in 1..200 {
        term *= half / k as f64;
        let t2 = term * term;
        sum += t2;
        if t2 < 1e-17 * sum {
            break;
        }
    }
    sum
}

/// |H(f)| of `taps` at `f` cycles per sample.
pub fn gain(taps: &[f64], f: f64) -> f64 {
    let (mut re, mut im) = (0.0, 0.0);
    for (k, &h) in taps.iter().enumerate() {
        let ph = std::f64::consts::TAU * f * k as f64;
        re += h * ph.cos();
        im -= h * ph.sin();
    }
    re.hypot(im)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bessel_i0_matches_tables() {
        // Abramowitz & Stegun Table 9.8: I0(1) = 1.266065878, I0(5) = 27.23987182.
        assert!((bessel_i0(1.0) - 1.266_065_878).abs() < 1e-9);
        assert!((bessel_i0(5.0) - 27.239_871_82).abs() < 1e-7);
    }

    #[test]
    fn the_25x_design_meets_the_specification() {
        // The paper's 1 µs step and 40 kHz: R = 25. Pass band to 0.4 fs within 0.01 dB
        // (the Kaiser ripple at 90 dB is ~3e-5), stop band from 0.5 fs at least 80 dB down
        // (the requirement), checked on a grid of 2000 frequencies up to 12.5 fs.
        let r = 25;
        let taps = design(r);
        assert!(taps.len() % 2 == 1 && taps.len() < 2000, "{}", taps.len());
        let fs = 1.0 / r as f64;
        for i in 0..=200 {
            let f = PASS_EDGE * fs * i as f64 / 200.0;
            let g = gain(&taps, f);
            assert!((20.0 * g.log10()).abs() < 0.01, "pass band {f}: {g}");
        }
        for i in 0..=2000 {
            let f = STOP_EDGE * fs + (0.5 - STOP_EDGE * fs) * i as f64 / 2000.0;
            let g = gain(&taps, f);
            assert!(20.0 * g.log10() < -80.0, "stop band {}: {g}", f / fs);
        }
    }

    #[test]
    fn streaming_output_is_the_convolution() {
        let mut d = Decimator::new(5);
        let x: Vec<f64> = (0..500).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
        for (i, &v) in x.iter().enumerate() {
            d.push(v);
            if i >= d.len() && i % 5 == 0 {
                let direct: f64 = (0..d.len()).map(|k| d.taps()[k] * x[i - k]).sum();
                assert!((d.output() - direct).abs() < 1e-12, "{i}");
            }
        }
        assert_eq!(Decimator::new(1).output(), 0.0);
    }
}
