//! The anti-alias stage of a data-acquisition system: a linear-phase low-pass on the
//! 1/dt-rate sensor signal, decimated by R to the output rate fs in one or two FIR stages,
//! each evaluated only at its own output samples (polyphase decimation).
//!
//! Specification (issue 12): pass band to 0.4 fs, and nothing that folds onto
//! [0, 0.5 fs] passes with more than −80 dB (the stages are designed for
//! [`design::DESIGN_ATTENUATION_DB`] = 90 dB).
//!
//! Two stages (multistage decimation: Crochiere & Rabiner, "Optimum FIR digital filter
//! implementations for decimation, interpolation, and narrow-band filtering", IEEE Trans.
//! ASSP 23(5), 1975) where R = R1·R2 has a divisor: stage 1 runs at the input rate and
//! decimates by R1 with its pass band to 0.4 fs and its stop band from R fs/R1 − 0.5 fs
//! (only what would fold onto [0, 0.5 fs] must go, so its transition band is wide and the
//! filter short); stage 2 runs at R2·fs and decimates by R2 with pass band 0.4 fs and stop
//! band from 0.5 fs. The cascade equals the single filter H1(z)·H2(z^R1) followed by
//! decimation by R (the noble identity), whose response the tests check against the
//! specification. R1 is the divisor of R with the fewest multiply-adds per input step
//! (N1/(2 R1) + N2/(2 R), symmetric taps folded); for R prime, one stage (R1 = 1).
//! R = 25 (1 µs, 40 kHz): 37 + 287 taps, 9.5 multiply-adds a step, instead of one stage of
//! 1429 taps (28.6), and 13 KB of taps and history per channel instead of 57 (the
//! instructions a step hardly change, callgrind: each stage's pushes and calls cost what
//! the multiply-adds saved; the steps/s rise by 4–7 %, criterion, docs/performance.md).
//! The delay is (N1 − 1)/2 + R1 (N2 − 1)/2 input steps. Several channels (the ring
//! sensor and the transfer path) go through one decimator in lockstep, sharing its
//! bookkeeping and its sums' loops, each with the bits it has alone.

pub mod design;
mod fir;

use fir::FirStage;

/// End of the pass band as a fraction of the output rate.
pub const PASS_EDGE: f64 = 0.4;
/// Start of the stop band as a fraction of the output rate.
pub const STOP_EDGE: f64 = 0.5;

/// A streaming decimator of C channels in lockstep: push every input (one value a
/// channel), read the filtered values at the last input whenever an output sample is due
/// (every R-th input, counted from the first). Each channel's output has the bits a
/// one-channel decimator gives on its values alone.
#[derive(Debug, Clone)]
pub struct Decimator<const C: usize> {
    /// Stage 1 and its factor R1 (none for one stage).
    first: Option<(FirStage<C>, u64)>,
    /// Inputs since stage 1's last output.
    phase: u64,
    last: FirStage<C>,
    delay_steps: f64,
}

impl<const C: usize> Decimator<C> {
    /// A decimator for factor `r` (≥ 1; 1 passes the signal through).
    pub fn new(r: u64) -> Self {
        if r <= 1 {
            return Self {
                first: None,
                phase: 0,
                last: FirStage::new(vec![1.0]),
                delay_steps: 0.0,
            };
        }
        let r1 = split(r);
        let (pass, stop) = stage2_edges(r, r1);
        let last = FirStage::new(design::kaiser_lowpass(pass, stop));
        let half = |taps: &[f64]| (taps.len() - 1) as f64 / 2.0;
        let mut delay_steps = r1 as f64 * half(last.taps());
        let first = (r1 > 1).then(|| {
            let (pass, stop) = stage1_edges(r, r1);
            let f = FirStage::new(design::kaiser_lowpass(pass, stop));
            delay_steps += half(f.taps());
            (f, r1)
        });
        Self {
            first,
            phase: 0,
            last,
            delay_steps,
        }
    }

    /// The group delay, in input steps.
    pub fn delay_steps(&self) -> f64 {
        self.delay_steps
    }

    /// Takes one input sample of every channel.
    #[inline(always)]
    pub fn push(&mut self, x: [f64; C]) {
        match &mut self.first {
            None => self.last.push(x),
            Some((f, r1)) => {
                f.push(x);
                self.phase += 1;
                if self.phase == *r1 {
                    self.phase = 0;
                    self.last.push(f.output());
                }
            }
        }
    }

    /// The filtered values at the newest input, valid at every R-th input (stage 1's
    /// output is then its newest).
    pub fn output(&self) -> [f64; C] {
        self.last.output()
    }
}

/// Stage 1's (pass, stop) edges for decimation by `r1` of the `r` in all: pass band to
/// 0.4/R, stop band from 1/R1 − 0.5/R (cycles per input sample).
fn stage1_edges(r: u64, r1: u64) -> (f64, f64) {
    let rf = r as f64;
    (PASS_EDGE / rf, 1.0 / r1 as f64 - STOP_EDGE / rf)
}

/// The last stage's (pass, stop) edges in cycles per its own input sample, at R/R1 times
/// the output rate: 0.4 R1/R and 0.5 R1/R.
fn stage2_edges(r: u64, r1: u64) -> (f64, f64) {
    let ratio = r1 as f64 / r as f64;
    (PASS_EDGE * ratio, STOP_EDGE * ratio)
}

/// The R1 (a divisor of `r`, 1 for a single stage) with the fewest multiply-adds per input
/// step: N1/(2 R1) + N2/(2 R), the symmetric taps folded.
fn split(r: u64) -> u64 {
    let cost = |r1: u64| {
        let (pass, stop) = stage2_edges(r, r1);
        let second = design::kaiser_length(pass, stop) as f64 / r as f64;
        let first = if r1 > 1 {
            let (pass, stop) = stage1_edges(r, r1);
            design::kaiser_length(pass, stop) as f64 / r1 as f64
        } else {
            0.0
        };
        (first + second) / 2.0
    };
    (1..r)
        .filter(|d| r.is_multiple_of(*d))
        .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))
        .unwrap_or(1)
}

#[cfg(test)]
mod tests {
    use super::design::gain;
    use super::*;

    /// The stages' tap counts (stage 1's is 0 for a single stage).
    fn stage_taps(d: &Decimator<1>) -> (usize, usize) {
        (
            d.first.as_ref().map_or(0, |(f, _)| f.taps().len()),
            d.last.taps().len(),
        )
    }

    /// The single filter the cascade equals: H1(z)·H2(z^R1).
    fn equivalent_taps(d: &Decimator<1>) -> Vec<f64> {
        let Some((f, r1)) = &d.first else {
            return d.last.taps().to_vec();
        };
        let r1 = *r1 as usize;
        let (h1, h2) = (f.taps(), d.last.taps());
        let mut h = vec![0.0; h1.len() + r1 * (h2.len() - 1)];
        for (k, b) in h2.iter().enumerate() {
            for (i, a) in h1.iter().enumerate() {
                h[k * r1 + i] += a * b;
            }
        }
        h
    }

    #[test]
    fn the_25x_design_meets_the_specification() {
        // The paper's 1 µs step and 40 kHz: R = 25, two stages of 5. The cascade's
        // response: pass band to 0.4 fs within 0.01 dB (each stage's Kaiser ripple at 90 dB
        // is ~3e-5), and at least 80 dB down from 0.5 fs to the input's Nyquist frequency
        // (12.5 fs: everything that folds onto [0, 0.5 fs]), on a grid of 4000 frequencies.
        let r = 25;
        let d = Decimator::<1>::new(r);
        assert_eq!(stage_taps(&d), (37, 287));
        let h = equivalent_taps(&d);
        assert!(((h.len() - 1) as f64 / 2.0 - d.delay_steps()).abs() < 1e-12);
        let fs = 1.0 / r as f64;
        for i in 0..=200 {
            let f = PASS_EDGE * fs * i as f64 / 200.0;
            let g = gain(&h, f);
            assert!((20.0 * g.log10()).abs() < 0.01, "pass band {f}: {g}");
        }
        for i in 0..=4000 {
            let f = STOP_EDGE * fs + (0.5 - STOP_EDGE * fs) * i as f64 / 4000.0;
            let g = gain(&h, f);
            assert!(20.0 * g.log10() < -80.0, "stop band {}: {g}", f / fs);
        }
    }

    #[test]
    fn the_split_is_chosen_by_cost() {
        // 25 = 5·5; a prime factor has one stage; 40 and 24 split (the cheaper divisor).
        assert_eq!(split(25), 5);
        assert_eq!(split(23), 1);
        assert!(split(40) > 1 && 40_u64.is_multiple_of(split(40)));
        assert_eq!(stage_taps(&Decimator::<1>::new(23)).0, 0);
        assert_eq!(Decimator::<1>::new(1).delay_steps(), 0.0);
    }

    #[test]
    fn the_cascade_is_the_equivalent_filter_decimated() {
        // Every R-th output of the streaming two-stage decimator equals the convolution of
        // the input with H1(z)·H2(z^R1) (1e-12 on inputs of ±5: rounding only), for R = 25
        // and R = 12 (4·3 or 3·4 or 6·2: whichever the cost picks).
        for r in [25_u64, 12] {
            let mut d = Decimator::<1>::new(r);
            let h = equivalent_taps(&d);
            let x: Vec<f64> = (0..6000).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
            let mut checked = 0;
            for (i, &v) in x.iter().enumerate() {
                d.push([v]);
                let n = i + 1;
                if n % r as usize == 0 && i >= h.len() {
                    let direct: f64 = (0..h.len()).map(|k| h[k] * x[i - k]).sum();
                    assert!((d.output()[0] - direct).abs() < 1e-12, "R = {r}, input {i}");
                    checked += 1;
                }
            }
            assert!(checked > 50, "R = {r}: {checked}");
        }
    }
}
