//! The rotation into the carrier frame, (sin θ, cos θ) of each step's predicted carrier
//! angle θ, carried from step to step instead of evaluated anew.
//!
//! θ changes by δ = θ_n − θ_{n−1} ≈ Ω_c dt a step (2.5e-5 rad for yang2017 at 237 rpm and
//! 1 µs), so (sin θ_n, cos θ_n) is the last step's pair turned by δ, with sin δ and cos δ
//! from their Taylor series (sin δ = δ − δ³/6 + δ⁵/120, cos δ = 1 − δ²/2 + δ⁴/24; for
//! |δ| ≤ [`MAX_TURN_RAD`] the terms left out, δ⁷/5040 and δ⁶/720, are below 1.4e-21, far
//! under one rounding of the result): ≈ 20 instructions against glibc's `sincos`, 133 a
//! step (callgrind), which was also on the step's chain of dependent operations. Each turn
//! rounds, so every [`EXACT_EVERY`] steps the pair is evaluated exactly again (`sin_cos`),
//! as it is after any larger δ (a long step, a state set from outside): the pair stays
//! within 1e-14 of the exact one (6.1e-15 over the unit test's run-up; with 256 turns
//! between exact evaluations 1.5e-14, the rounding drifting).

/// Steps between exact evaluations.
pub(super) const EXACT_EVERY: u32 = 64;

/// The largest δ a step turns the pair by, rad; beyond it the pair is evaluated exactly
/// (1e-3 rad a step: 9 500 rpm of carrier speed at 1 µs).
pub(super) const MAX_TURN_RAD: f64 = 1e-3;

/// (sin θ, cos θ) of the last predicted carrier angle θ.
#[derive(Debug, Clone, Copy)]
pub(super) struct CarrierRotation {
    theta_rad: f64,
    sin_cos: (f64, f64),
    /// Turns since the last exact evaluation.
    turns: u32,
}

impl CarrierRotation {
    /// The exact pair at `theta_rad`.
    pub(super) fn exact(theta_rad: f64) -> Self {
        Self {
            theta_rad,
            sin_cos: theta_rad.sin_cos(),
            turns: 0,
        }
    }

    /// (sin θ, cos θ) of the last angle.
    #[inline(always)]
    pub(super) fn sin_cos(&self) -> (f64, f64) {
        self.sin_cos
    }

    /// Moves to `theta_rad` and returns its (sin, cos): the last pair turned by
    /// δ = θ − θ_last, or the exact pair every [`EXACT_EVERY`] steps and after a δ over
    /// [`MAX_TURN_RAD`] (or a NaN angle, which then stays NaN).
    #[inline(always)]
    pub(super) fn advance(&mut self, theta_rad: f64) -> (f64, f64) {
        let d = theta_rad - self.theta_rad;
        if self.turns < EXACT_EVERY && d.abs() <= MAX_TURN_RAD {
            let d2 = d * d;
            let sin_d = d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0)));
            let cos_d = 1.0 - d2 * 0.5 * (1.0 - d2 * (1.0 / 12.0));
            let (sn, cs) = self.sin_cos;
            self.sin_cos = (sn * cos_d + cs * sin_d, cs * cos_d - sn * sin_d);
            self.turns += 1;
        } else {
            self.sin_cos = theta_rad.sin_cos();
            self.turns = 0;
        }
        self.theta_rad = theta_rad;
        self.sin_cos
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run-up from rest to 10 rad/s of carrier speed with a 1-kHz wobble of 1 µrad
    /// (the vibration on top of the rotation), 10⁶ steps of 1 µs: every step's pair
    /// within 1e-14 of libm's (the turns' rounding, ≤ 64 turns between exact ones;
    /// measured 6.1e-15), and the exact evaluation every 65th step.
    /// A jump of 0.1 rad is evaluated exactly (the same bits as `sin_cos`).
    #[test]
    fn the_turned_pair_stays_on_the_exact_one() {
        let mut r = CarrierRotation::exact(0.3);
        let mut worst: f64 = 0.0;
        let mut exact_steps = 0;
        for n in 1..=1_000_000u32 {
            let t = f64::from(n) * 1e-6;
            let theta = 0.3 + 5.0 * t * t + 1e-6 * (std::f64::consts::TAU * 1e3 * t).sin();
            let (sn, cs) = r.advance(theta);
            let (s0, c0) = theta.sin_cos();
            exact_steps += u32::from(r.turns == 0);
            worst = worst.max((sn - s0).abs()).max((cs - c0).abs());
        }
        assert!(worst <= 1e-14, "largest difference from sin_cos: {worst:e}");
        assert!(worst > 0.0, "the pair was never turned");
        assert_eq!(exact_steps, 1_000_000 / (EXACT_EVERY + 1));
        let (sn, cs) = r.advance(r.theta_rad + 0.1);
        let (s0, c0) = r.theta_rad.sin_cos();
        assert_eq!((sn.to_bits(), cs.to_bits()), (s0.to_bits(), c0.to_bits()));
    }
}
