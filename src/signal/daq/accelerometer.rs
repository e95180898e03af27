//! The accelerometer's resonance as a digital filter at the step rate.

use std::f64::consts::PI;

/// H(s) = ω_n²/(s² + 2ζω_n s + ω_n²) discretised by the bilinear transform with the
/// frequency prewarped at ω_n (Oppenheim & Schafer, *Discrete-Time Signal Processing*,
/// 3rd ed., §7.2): the resonance lands exactly on f_n, and at the step rate (1 MHz for
/// the paper's dt) the response is within 0.2 % of H(jω) up to 16 kHz (0.8 × the
/// 40-kHz sensor's Nyquist frequency) for f_n = 25 kHz. Direct form II transposed. A
/// biquad by hand: `sci-rs` designs filters of the standard families, not this one's
/// coefficients from (f_n, ζ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sdof {
    b: [f64; 3],
    a: [f64; 2],
    s: [f64; 2],
}

impl Sdof {
    /// The filter of resonance `resonance_hz` and damping ratio `damping_ratio` at the
    /// sample rate `rate_hz` (f_n below the Nyquist frequency rate/2).
    pub fn new(resonance_hz: f64, damping_ratio: f64, rate_hz: f64) -> Self {
        let t = 1.0 / rate_hz;
        let wn = 2.0 * PI * resonance_hz;
        let k = wn / (wn * t / 2.0).tan();
        let (k2, w2, c) = (k * k, wn * wn, 2.0 * damping_ratio * wn * k);
        let a0 = k2 + c + w2;
        Self {
            b: [w2 / a0, 2.0 * w2 / a0, w2 / a0],
            a: [(2.0 * w2 - 2.0 * k2) / a0, (k2 - c + w2) / a0],
            s: [0.0; 2],
        }
    }

    /// The next output for input `x`.
    #[inline(always)]
    pub fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s[0];
        self.s[0] = self.b[1] * x - self.a[0] * y + self.s[1];
        self.s[1] = self.b[2] * x - self.a[1] * y;
        y
    }

    /// |H(e^{jωT})| of the filter at `f_hz` (rate `rate_hz`).
    pub fn gain(&self, f_hz: f64, rate_hz: f64) -> f64 {
        let w = 2.0 * PI * f_hz / rate_hz;
        let (c1, s1, c2, s2) = (w.cos(), -w.sin(), (2.0 * w).cos(), -(2.0 * w).sin());
        let num = (
            self.b[0] + self.b[1] * c1 + self.b[2] * c2,
            self.b[1] * s1 + self.b[2] * s2,
        );
        let den = (
            1.0 + self.a[0] * c1 + self.a[1] * c2,
            self.a[0] * s1 + self.a[1] * s2,
        );
        num.0.hypot(num.1) / den.0.hypot(den.1)
    }
}

/// |H(jω)| of the analog SDOF at `f_hz`: 1/√((1 − r²)² + (2ζr)²), r = f/f_n.
pub fn sdof_gain(f_hz: f64, resonance_hz: f64, damping_ratio: f64) -> f64 {
    let r = f_hz / resonance_hz;
    1.0 / ((1.0 - r * r).powi(2) + (2.0 * damping_ratio * r).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_filter_follows_the_sdof_formula_up_to_0_8_nyquist() {
        // rig-realistic's accelerometer (25 kHz, ζ = 0.05) at the paper's step rate, and
        // a resonance inside the band (8 kHz, ζ = 0.02); 0.8 × 20 kHz = 16 kHz.
        for (fn_hz, zeta) in [(25_000.0, 0.05), (8_000.0, 0.02), (25_000.0, 0.7)] {
            let f = Sdof::new(fn_hz, zeta, 1e6);
            let mut worst: f64 = 0.0;
            for i in 0..=1600 {
                let hz = 10.0 * i as f64;
                let rel = f.gain(hz, 1e6) / sdof_gain(hz, fn_hz, zeta) - 1.0;
                worst = worst.max(rel.abs());
            }
            eprintln!("f_n {fn_hz}, ζ {zeta}: worst {worst:.2e}");
            // The 1 %; measured 2e-3 at most.
            assert!(worst < 0.01, "f_n {fn_hz}, ζ {zeta}: {worst}");
        }
    }

    #[test]
    fn a_sine_comes_out_scaled_by_the_gain() {
        let (fn_hz, zeta, rate) = (25_000.0, 0.05, 1e6);
        let mut f = Sdof::new(fn_hz, zeta, rate);
        let hz = 12_000.0;
        let n = 200_000;
        let mut peak: f64 = 0.0;
        for i in 0..n {
            let y = f.step((2.0 * PI * hz * i as f64 / rate).sin());
            if i > n / 2 {
                peak = peak.max(y.abs());
            }
        }
        // The peak of a sine sampled 83 times a period: within 0.1 % of its amplitude.
        let want = sdof_gain(hz, fn_hz, zeta);
        assert!((peak / want - 1.0).abs() < 2e-3, "{peak} vs {want}");
    }
}
