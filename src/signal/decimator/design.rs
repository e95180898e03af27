//! The Kaiser-window FIR design (Kaiser, "Nonrecursive digital filter design using the
//! I0-sinh window function", Proc. IEEE ISCAS 1974; Oppenheim & Schafer, *Discrete-Time
//! Signal Processing*, 3rd ed., §7.6.1): ripple A = [`DESIGN_ATTENUATION_DB`] (10 dB margin
//! on the 80 dB asked of the decimator), β = 0.1102 (A − 8.7), the ideal response the sinc
//! of cut-off halfway across the transition band, normalised to unit gain at 0 Hz.
//!
//! Written here because no maintained Rust crate in this build offers a Kaiser FIR design
//! (sci-rs 0.4 has IIR designs only); the taps are checked against the specification by
//! their own frequency response in the tests.

/// Stop-band attenuation the design aims at, dB.
pub const DESIGN_ATTENUATION_DB: f64 = 90.0;

/// The Kaiser-window linear-phase low-pass with pass band to `pass` and stop band from
/// `stop` (cycles per input sample, 0 < pass < stop ≤ 0.5), [`DESIGN_ATTENUATION_DB`]
/// down (see the module documentation), odd length, unit gain at 0 Hz.
pub fn kaiser_lowpass(pass: f64, stop: f64) -> Vec<f64> {
    let a = DESIGN_ATTENUATION_DB;
    let beta = 0.1102 * (a - 8.7);
    let len = kaiser_length(pass, stop);
    let fc = (pass + stop) / 2.0;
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

/// Kaiser's length N = ⌈(A − 8) / (2.285 Δω)⌉ + 1 for the transition `pass` → `stop`
/// (cycles per sample, Δω = 2π (stop − pass)), made odd so that the centre falls on a tap
/// (a whole-step delay).
pub fn kaiser_length(pass: f64, stop: f64) -> usize {
    let dw = std::f64::consts::TAU * (stop - pass);
    let len = ((DESIGN_ATTENUATION_DB - 8.0) / (2.285 * dw)).ceil() as usize + 1;
    len | 1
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
    fn a_kaiser_low_pass_meets_its_edges() {
        // Pass band to 0.1 within 0.01 dB (the Kaiser ripple at 90 dB is ~3e-5), at least
        // 80 dB down from 0.15 to 0.5, on a grid of 1000 frequencies each.
        let taps = kaiser_lowpass(0.1, 0.15);
        assert_eq!(taps.len() % 2, 1);
        for i in 0..=1000 {
            let f = 0.1 * f64::from(i) / 1000.0;
            assert!((20.0 * gain(&taps, f).log10()).abs() < 0.01, "pass {f}");
            let f = 0.15 + 0.35 * f64::from(i) / 1000.0;
            assert!(20.0 * gain(&taps, f).log10() < -80.0, "stop {f}");
        }
    }
}
