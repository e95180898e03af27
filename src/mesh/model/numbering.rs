//! The tooth numbering of a mesh: which planet and central-gear teeth the pairs in
//! contact hold (Eqs. 7 and 9), and [`ToothMemo`], the numbering a faulted mesh keeps
//! between steps.

use super::super::MeshKind;
use super::super::fault_curves::{MeshFaults, SLOT_HEALTHY};
use super::MeshModel;

/// ⌊x⌋ by a truncating cast where |x| < 2^52: the baseline x86-64 target has no rounding
/// instruction, so `f64::floor` is a libm call (7 % of a faulted run's time when measured
/// with perf). Exact, like `floor`; larger or NaN values go to `floor`.
#[inline]
pub(in crate::mesh) fn floor(x: f64) -> f64 {
    if x.abs() < 4_503_599_627_370_496.0 {
        // SAFETY: |x| < 2^52 was checked, so the truncation fits an i64 (a plain `as`
        // adds the saturation and NaN checks, ≈ 6 instructions a call, callgrind).
        let t = unsafe { x.to_int_unchecked::<i64>() } as f64;
        if t > x { t - 1.0 } else { t }
    } else {
        x.floor()
    }
}

/// `v` mod `z` for an integer-valued `v`, in 0..z: a multiply and a floor instead of
/// f64's `rem_euclid` (a libm `fmod`, the step's dearest call where teeth are numbered),
/// corrected by one period where the rounded quotient is off by one. In f64 so that a
/// diverged (huge or NaN) spin cannot overflow an integer: such a `v` gives some tooth in
/// range (0 for NaN), never a panic.
#[inline]
fn wrap(v: f64, z: u32) -> u32 {
    let zf = f64::from(z);
    let mut r = v - floor(v / zf) * zf;
    if r >= zf {
        r -= zf;
    } else if r < 0.0 {
        r += zf;
    }
    if (0.0..zf).contains(&r) { r as u32 } else { 0 }
}

/// The tooth numbering of one mesh at one ⌊γ⌋, remembered between steps: it changes once
/// per mesh period (thousands of steps), so a faulted mesh skips its two modulo
/// operations in all other steps. Plain data the caller owns (the stepper keeps one per
/// mesh), so the model stays immutable and shareable; a memo belongs to one model
/// (start from [`ToothMemo::EMPTY`] for another).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothMemo {
    pub(in crate::mesh) base: f64,
    /// Planet and central tooth of pairs 0, 1, 2 (newest first; ε < 2.5 allows 3).
    pub(in crate::mesh) planet: [u32; 3],
    pub(in crate::mesh) central: [u32; 3],
    /// Which fault curve each of them uses (`MeshFaults::slot`).
    pub(in crate::mesh) slot: [u8; 3],
    /// Every slot a sum can reach (j ≤ e) [`SLOT_HEALTHY`]: no pair in contact at `base`
    /// holds a faulted tooth.
    pub(in crate::mesh) healthy: bool,
}

impl ToothMemo {
    /// Remembers nothing yet.
    pub const EMPTY: Self = Self {
        base: f64::NAN,
        planet: [0; 3],
        central: [0; 3],
        slot: [0; 3],
        healthy: false,
    };
}

impl MeshModel {
    /// Fills `memo` with the teeth and fault slots of the pairs at ⌊γ⌋ = `base`: once a
    /// mesh period, so out of line (inlined, its registers were saved around every
    /// faulted mesh's sum).
    #[cold]
    #[inline(never)]
    pub(super) fn renumber(
        &self,
        kind: MeshKind,
        planet: usize,
        faults: &MeshFaults,
        base: f64,
        memo: &mut ToothMemo,
    ) {
        let (mut t, mut c) = self.numbering(kind, planet, base);
        for j in 0..3 {
            memo.planet[j] = t;
            memo.central[j] = c;
            memo.slot[j] = faults.slot(t, c);
            (t, c) = self.older(kind, t, c);
        }
        // Only the pairs a sum can reach count: pair j is summed unless X + j > e, and
        // X ≥ 0, so none with j > e (for e < 2 the third slot's tooth is never in contact;
        // counting it kept a faulted mesh off the lanes' sum one mesh period in three more,
        // callgrind: energy-demo with two faults 0.48 → 0.32 recomputed meshes a step).
        let e = self.kind_curve(kind).0.contact_ratio();
        memo.healthy = (0..3).all(|j| j as f64 > e || memo.slot[j] == SLOT_HEALTHY);
        memo.base = base;
    }

    /// The planet and central teeth of the newest pair at ⌊γ⌋ = `base`.
    ///
    /// Tooth numbers (Eq. 7, as intended, and Eq. 9 for the central gears): the planet's
    /// newest tooth is mod(⌊γ⌋ + κ0 − 1, z_p) + 1; the central gears' teeth are numbered
    /// counter-clockwise from the tooth at planet 1 at t = 0, so the ring's newest tooth is
    /// 1 + mod(⌊γ⌋ + Δ_n, z_r) and the sun's, which turns past the planets,
    /// 1 + mod(Δ_n − ⌊γ⌋, z_s), Δ_n the central tooth at planet n at t = 0
    /// ([`MeshPhasing`]).
    #[inline]
    pub(super) fn numbering(&self, kind: MeshKind, planet: usize, base: f64) -> (u32, u32) {
        let (kappa0, zc, c0, c_step) = match kind {
            MeshKind::Sun => (1, self.sun_teeth, self.phasing.sun_tooth0[planet], -1.0),
            MeshKind::Ring => (
                1 + self.phasing.ring_tooth_offset,
                self.ring_teeth,
                self.phasing.ring_tooth0[planet],
                1.0,
            ),
        };
        (
            wrap(base + f64::from(kappa0) - 1.0, self.planet_teeth) + 1,
            wrap(c0 + c_step * base, zc) + 1,
        )
    }

    /// The teeth of the next older pair: the planet's previous tooth, the sun's next one,
    /// the ring's previous one.
    #[inline]
    pub(super) fn older(&self, kind: MeshKind, tooth: u32, central: u32) -> (u32, u32) {
        let prev = |t: u32, z: u32| if t <= 1 { z } else { t - 1 };
        let next = |t: u32, z: u32| if t >= z { 1 } else { t + 1 };
        (
            prev(tooth, self.planet_teeth),
            match kind {
                MeshKind::Sun => next(central, self.sun_teeth),
                MeshKind::Ring => prev(central, self.ring_teeth),
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gearset::GearSet;

    #[test]
    fn floor_is_floor() {
        for x in [
            -3.5,
            -3.0,
            -0.5,
            -0.0,
            0.0,
            0.25,
            1.0,
            2.999_999_999,
            1e15 + 0.5,
            5e15,
            -7e18,
            1e300,
        ] {
            assert_eq!(floor(x), x.floor(), "{x}");
        }
        assert!(floor(f64::NAN).is_nan());
    }

    #[test]
    fn wrap_is_rem_euclid_for_whole_numbers() {
        for z in [20u32, 27, 35, 96, 98] {
            for v in (-5000i64..5000).chain([1 << 40, -(1 << 40), (1 << 52) - 1]) {
                let want = (v as f64).rem_euclid(f64::from(z)) as u32;
                assert_eq!(wrap(v as f64, z), want, "{v} mod {z}");
            }
        }
        assert_eq!(wrap(f64::NAN, 35), 0);
        assert!(wrap(1e300, 35) < 35);
    }

    #[test]
    fn central_teeth_pass_every_planet_in_turn() {
        // yang2017: the sun tooth at planet n at t = 0 is 1 + 9(n − 1), the ring's
        // 1 + 32(n − 1) (readings §7).
        let gs = GearSet::load("yang2017").unwrap();
        let m = MeshModel::healthy(&gs);
        for p in 0..3 {
            let s = m.contacts(MeshKind::Sun, p, 0.0);
            let r = m.contacts(MeshKind::Ring, p, 0.0);
            assert_eq!(s[0].central_tooth, 1 + 9 * p as u32);
            assert_eq!(r[0].central_tooth, 1 + 32 * p as u32);
        }
        // One pitch later the sun's next tooth (clockwise: number − 1) and the ring's
        // next (counter-clockwise: number + 1) are the newest.
        let phi = -std::f64::consts::TAU / 35.0 * 1.5;
        assert_eq!(m.contacts(MeshKind::Sun, 0, phi)[0].central_tooth, 27);
        assert_eq!(m.contacts(MeshKind::Ring, 0, phi)[0].central_tooth, 2);
    }
}
