//! Functions of a mesh's contact position γ tabulated over a period and looked up by the
//! step for all M meshes at once (ARCHITECTURE.md, "Excitations and split steps"): the
//! manufacturing errors' excitation ([`super::excitation`]) and friction's direction and
//! arms ([`super::friction`]).

// The lanes walk several fixed-size arrays in lockstep; index loops say that more plainly
// than nested zips and compile to the same code.
#![allow(clippy::needless_range_loop)]

use super::model::{contact_gamma, floor};

/// Samples of a table per pitch of contact position: linear interpolation between them
/// is within 2 × 10⁻⁵ of a run-out's sine over its shortest period (27 pitches, the
/// paper's sun: (2π/(27·64))²/8 relative), and a step (a pitch error's at a pair's
/// entry, a pair's share of the load) is spread over 1/64 of a pitch.
pub const SAMPLES_PER_PITCH: usize = 64;

/// The bit pattern of 1.0.
const ONE_BITS: u64 = 0x3ff0_0000_0000_0000;

/// Q functions of γ, periodic with `period` pitches, sampled [`SAMPLES_PER_PITCH`] times
/// a pitch (the last sample repeats the first), the Q values of a sample side by side
/// (one index, one cache line for all Q).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct PeriodicTable<const Q: usize> {
    /// Samples in the period (P × S).
    samples: i64,
    values: Vec<[f64; Q]>,
}

impl<const Q: usize> PeriodicTable<Q> {
    pub(super) fn new(period_pitch: u32, f: impl Fn(f64) -> [f64; Q]) -> Self {
        let n = period_pitch as usize * SAMPLES_PER_PITCH;
        let mut values: Vec<[f64; Q]> = (0..n)
            .map(|s| f(s as f64 / SAMPLES_PER_PITCH as f64))
            .collect();
        values.push(values[0]);
        Self {
            samples: n as i64,
            values,
        }
    }

    /// The sample index of sample number `b` (an integer-valued f64, any sign), in
    /// 0..P·S: `b` mod P·S in integers (a float floor, divide and two corrections cost
    /// ≈ 15 instructions more a lookup, callgrind); 0 for a NaN or a `b` beyond 2⁵², never
    /// a panic.
    #[inline]
    pub(super) fn index(&self, b: f64) -> usize {
        if b.abs() < 4_503_599_627_370_496.0 {
            // SAFETY: |b| < 2^52 was checked (a NaN fails it), so b fits an i64.
            let i = unsafe { b.to_int_unchecked::<i64>() };
            // rem_euclid is in 0..n, so i + 1 ≤ n is within the table.
            i.rem_euclid(self.samples) as usize
        } else {
            0
        }
    }

    /// Samples `i` and i + 1.
    pub(super) fn pair(&self, i: usize) -> ([f64; Q], [f64; Q]) {
        (self.values[i], self.values[i + 1])
    }

    /// The lines through the samples around sample number `b`: (value, change to the
    /// next) of each function.
    pub(super) fn line(&self, b: f64) -> [(f64, f64); Q] {
        let (v0, v1) = self.pair(self.index(b));
        std::array::from_fn(|q| (v0[q], v1[q] - v0[q]))
    }
}

/// What a lookup of Q tabulated quantities keeps between steps for a kernel of M meshes:
/// each mesh's sample number b = ⌊γ S⌋ and, per quantity, the line through its two
/// samples there (value = base + f · slope, f = γ S − b). The step only checks that every
/// γ S is still within [b, b + 1), lanes at once, and the lines are renewed where one is
/// not (every 1/64 pitch, tens of steps: a floor, a modulo and two table lookups a mesh
/// in every step cost ≈ 320 instructions a step, callgrind). Plain data the caller owns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineMemos<const M: usize, const Q: usize> {
    sample: [f64; M],
    base: [[f64; M]; Q],
    slope: [[f64; M]; Q],
}

impl<const M: usize, const Q: usize> LineMemos<M, Q> {
    /// Remembers nothing yet (NaN is within no interval).
    pub const EMPTY: Self = Self {
        sample: [f64::NAN; M],
        base: [[0.0; M]; Q],
        slope: [[0.0; M]; Q],
    };
}

/// Where a lookup's contact positions come from: the planet spins (mesh j's planet's
/// spin in lane j), or the γ the stiffness lanes already computed from them with the
/// same offsets (the same bits, a multiply and a divide a lane fewer).
#[derive(Debug, Clone, Copy)]
pub enum Positions<'a, const M: usize> {
    /// Planet spins, rad.
    Spins(&'a [f64; M]),
    /// γ_j, pitches.
    Gamma(&'a [f64; M]),
}

/// Q quantities of every mesh at `at` into `out[q][j]`, mesh j's contact position
/// γ_j = −φ z_p/2π + `offsets[j]`; `line(j, b)` gives mesh j's Q lines at sample number b
/// (see [`LineMemos`]).
#[inline(always)]
pub(super) fn lanes<const M: usize, const Q: usize>(
    (planet_teeth, offsets): (f64, &[f64]),
    at: Positions<'_, M>,
    memos: &mut LineMemos<M, Q>,
    line: impl Fn(usize, f64) -> [(f64, f64); Q],
    out: &mut [[f64; M]; Q],
) {
    let offsets = &offsets[..M];
    let scale = SAMPLES_PER_PITCH as f64;
    let t: [f64; M] = match at {
        Positions::Spins(spins) => {
            std::array::from_fn(|j| contact_gamma(planet_teeth, offsets[j], spins[j]) * scale)
        }
        Positions::Gamma(gamma) => std::array::from_fn(|j| gamma[j] * scale),
    };
    let mut f: [f64; M] = std::array::from_fn(|j| t[j] - memos.sample[j]);
    // f in [0, 1) is a bit pattern below 1.0's: a negative f has its sign bit set, a NaN
    // (an empty memo, a diverged spin: renumbered, to some sample) an exponent above, so
    // one integer comparison a lane (the comparisons of floats, ≈ 25 instructions a step
    // for six meshes, did not vectorise, callgrind). A −0 is renumbered to its own sample.
    let outside = (0..M).fold(0u64, |acc, j| acc | u64::from(f[j].to_bits() >= ONE_BITS));
    if outside != 0 {
        renumber(&t, memos, line);
        f = std::array::from_fn(|j| t[j] - memos.sample[j]);
    }
    for q in 0..Q {
        for j in 0..M {
            out[q][j] = memos.base[q][j] + f[j] * memos.slope[q][j];
        }
    }
}

/// The lines of the meshes whose `t` = γ S left their sample, into `memos`: once per
/// sample, so out of line.
#[cold]
#[inline(never)]
fn renumber<const M: usize, const Q: usize>(
    t: &[f64; M],
    memos: &mut LineMemos<M, Q>,
    line: impl Fn(usize, f64) -> [(f64, f64); Q],
) {
    for j in 0..M {
        let f = t[j] - memos.sample[j];
        if !(0.0..1.0).contains(&f) {
            let b = floor(t[j]);
            memos.sample[j] = b;
            for (q, (base, slope)) in line(j, b).into_iter().enumerate() {
                memos.base[q][j] = base;
                memos.slope[q][j] = slope;
            }
        }
    }
}

/// Q quantities of one mesh at contact position `gamma` (pitches), by its `line`: the
/// lanes' values, the same bits.
pub(super) fn at<const Q: usize>(gamma: f64, line: impl Fn(f64) -> [(f64, f64); Q]) -> [f64; Q] {
    let t = gamma * SAMPLES_PER_PITCH as f64;
    let b = floor(t);
    line(b).map(|(base, slope)| base + (t - b) * slope)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn a_table_interpolates_and_wraps() {
        let t = PeriodicTable::new(3, |g| [(TAU * g / 3.0).sin()]);
        let at = |g: f64| {
            let s = g * SAMPLES_PER_PITCH as f64;
            let b = floor(s);
            let (a, c) = t.pair(t.index(b));
            a[0] + (s - b) * (c[0] - a[0])
        };
        for g in [0.0, 0.3, 1.7, 2.999, 3.0, -0.4, 1234.56] {
            let exact = (TAU * g / 3.0).sin();
            // Linear interpolation of a sine of 192 samples a period: (2π/192)²/8.
            assert!((at(g) - exact).abs() < 1.4e-4, "{g}: {} vs {exact}", at(g));
        }
        // A NaN or huge γ gives some sample, no panic.
        assert_eq!(t.index(f64::NAN), 0);
        assert!(t.index(1e300) < 192);
    }
}
