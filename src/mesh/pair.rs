//! The stiffness of one tooth pair over its contact: the paper's parabola (Eqs. 3–4) or a
//! table (the energy method, faults).

/// The stiffness of one tooth pair over its contact, Eq. 3 with k_max, k_min from Eq. 4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairStiffness {
    /// k_max, N/m (at X = e/2).
    pub k_max_n_per_m: f64,
    /// k_min, N/m (at X = 0 and X = e).
    pub k_min_n_per_m: f64,
    /// Contact ratio e.
    pub contact_ratio: f64,
    a: f64,
    b: f64,
}

impl PairStiffness {
    /// Eq. 4: k_C = k_mean/(e(2/3 + m/3)) is k_max, k_min = m k_C. With this choice the
    /// time average of the mesh stiffness equals `k_mean`.
    pub fn from_mean(k_mean_n_per_m: f64, contact_ratio: f64, m: f64) -> Self {
        let e = contact_ratio;
        let k_max = k_mean_n_per_m / (e * (2.0 / 3.0 + m / 3.0));
        let k_min = m * k_max;
        let d = k_max - k_min;
        Self {
            k_max_n_per_m: k_max,
            k_min_n_per_m: k_min,
            contact_ratio: e,
            a: -4.0 * d / (e * e),
            b: 4.0 * d / e,
        }
    }

    /// Stiffness of a healthy pair at contact position `x` (pitches), N/m; 0 outside [0, e].
    #[inline]
    pub fn at(&self, x: f64) -> f64 {
        if (0.0..=self.contact_ratio).contains(&x) {
            self.inside(x)
        } else {
            0.0
        }
    }

    /// Eq. 3 at `x` ∈ [0, e].
    #[inline(always)]
    fn inside(&self, x: f64) -> f64 {
        parabola(self.a, self.b, self.k_min_n_per_m, x)
    }

    /// Eq. 3's coefficients (a, b, k_min) of k(X) = (a X + b) X + k_min, N/m per pitch²,
    /// N/m per pitch and N/m: what [`super::lanes`] evaluates mesh by mesh in lanes.
    pub(super) fn coefficients(&self) -> (f64, f64, f64) {
        (self.a, self.b, self.k_min_n_per_m)
    }
}

/// Eq. 3 in Horner's form, (a x + b) x + k_min: one expression for the pair's own
/// evaluation and the lanes' (the same operations, the same bits).
#[inline(always)]
pub(super) fn parabola(a: f64, b: f64, k_min: f64, x: f64) -> f64 {
    (a * x + b) * x + k_min
}

/// a + f (b − a): the table's linear interpolation between samples a and b, one
/// expression for the table's own lookup and the lanes' (the same bits).
#[inline(always)]
pub(super) fn lerp(a: f64, b: f64, f: f64) -> f64 {
    a + f * (b - a)
}

/// A pair stiffness sampled at equal steps over [0, e], linearly interpolated.
#[derive(Debug, Clone, PartialEq)]
pub struct PairTable {
    contact_ratio: f64,
    inv_step: f64,
    /// len − 2: the last sample an interval starts at.
    last_start: i32,
    values_n_per_m: Vec<f64>,
}

impl PairTable {
    /// A table of `values` (at least 2) at X = e i/(len − 1).
    pub fn new(contact_ratio: f64, values: Vec<f64>) -> Self {
        assert!(
            (2..1 << 31).contains(&values.len()),
            "a pair table needs two samples and fewer than 2³¹: {}",
            values.len()
        );
        Self {
            contact_ratio,
            inv_step: (values.len() - 1) as f64 / contact_ratio,
            last_start: i32::try_from(values.len() - 2).expect("checked above"),
            values_n_per_m: values,
        }
    }

    /// Contact ratio e.
    pub fn contact_ratio(&self) -> f64 {
        self.contact_ratio
    }

    /// Stiffness at `x` (pitches), N/m; 0 outside [0, e].
    #[inline]
    pub fn at(&self, x: f64) -> f64 {
        if (0.0..=self.contact_ratio).contains(&x) {
            // SAFETY: x ∈ [0, e] was checked.
            unsafe { self.inside(x) }
        } else {
            0.0
        }
    }

    /// The interpolant at `x`.
    ///
    /// # Safety
    /// `x` ∈ [0, e].
    #[inline(always)]
    unsafe fn inside(&self, x: f64) -> f64 {
        let v = &self.values_n_per_m;
        let u = x * self.inv_step;
        // SAFETY: x ∈ [0, e] by this function's contract, so u = x (len − 1)/e is finite and in
        // [0, len − 1], and `new` asserts len < 2³¹: the truncation fits an i32 and needs
        // none of the saturation checks of `as` (`u as usize` cost ≈ 21 instructions a
        // lookup, callgrind, this one conversion and a `min` ≈ 4). The index stays an i32
        // for the subtraction (a usize's conversion to f64 takes 6 instructions on x86-64,
        // an i32's one) and reaches the slice through u32 (i + 2 cannot overflow).
        let i = unsafe { u.to_int_unchecked::<i32>() }.min(self.last_start);
        let f = u - f64::from(i);
        let i = i as u32 as usize;
        // One bounds check for both samples (i ≤ len − 2 by `last_start`).
        let [a, b] = v[i..i + 2] else {
            unreachable!("a two-element slice")
        };
        lerp(a, b, f)
    }

    /// The samples, 1/(sample spacing) in 1/pitch and the last sample an interval starts
    /// at: what [`super::lanes`] interpolates mesh by mesh in lanes.
    pub(super) fn parts(&self) -> (&[f64], f64, i32) {
        (&self.values_n_per_m, self.inv_step, self.last_start)
    }

    /// ∫_0^e k dx by the trapezoid rule (exact for the interpolant): the mean mesh stiffness
    /// of an unfaulted mesh, N/m (each pitch holds the sum of all pairs in contact).
    pub fn integral(&self) -> f64 {
        let v = &self.values_n_per_m;
        let h = 1.0 / self.inv_step;
        h * (v.iter().sum::<f64>() - 0.5 * (v[0] + v[v.len() - 1]))
    }
}

/// The healthy pair curve of a mesh.
#[derive(Debug, Clone, PartialEq)]
pub enum PairCurve {
    /// The paper's parabola.
    Parabola(PairStiffness),
    /// The energy method's table.
    Table(PairTable),
}

impl PairCurve {
    /// Stiffness at contact position `x`, N/m.
    #[inline]
    pub fn at(&self, x: f64) -> f64 {
        match self {
            Self::Parabola(p) => p.at(x),
            Self::Table(t) => t.at(x),
        }
    }

    /// Σ k(X + j) over the pairs in contact at the newest pair's position `x` ∈ [0, 1)
    /// (j = 0, 1, … while X + j ≤ e), in order of j: the mesh stiffness of an unfaulted
    /// mesh, N/m. The same sum as [`Self::at`] pair by pair, with the curve's kind matched
    /// once and the lower bound checked once (X + j ≥ X ≥ 0); 0 for a NaN or negative `x`,
    /// which is no contact position.
    #[inline]
    pub fn contact_sum(&self, x: f64) -> f64 {
        if !in_contact_range(x) {
            return 0.0;
        }
        match self {
            Self::Parabola(p) => contact_sum(p.contact_ratio, x, |xi| p.inside(xi)),
            // SAFETY: x ≥ 0 was checked and `contact_sum` passes X + j ≤ e only.
            Self::Table(t) => contact_sum(t.contact_ratio, x, |xi| unsafe { t.inside(xi) }),
        }
    }

    /// Stiffness at `x`, N/m: [`Self::at`] without its range check.
    ///
    /// # Safety
    /// `x` ∈ [0, e] (a table's lookup truncates without range checks).
    #[inline(always)]
    pub(crate) unsafe fn inside(&self, x: f64) -> f64 {
        debug_assert!(
            (0.0..=self.contact_ratio()).contains(&x),
            "outside the contact: {x}"
        );
        match self {
            Self::Parabola(p) => p.inside(x),
            // SAFETY: x ∈ [0, e] by this function's contract.
            Self::Table(t) => unsafe { t.inside(x) },
        }
    }

    /// Contact ratio e.
    pub fn contact_ratio(&self) -> f64 {
        match self {
            Self::Parabola(p) => p.contact_ratio,
            Self::Table(t) => t.contact_ratio(),
        }
    }
}

/// Whether `x` can be a newest pair's contact position: X = γ − ⌊γ⌋ is ≥ 0, or NaN for a
/// diverged spin (false: every pair's stiffness is 0); the sums' one lower-bound check.
#[inline(always)]
pub(crate) fn in_contact_range(x: f64) -> bool {
    x >= 0.0
}

/// Σ inside(X + j) for X + j ≤ e, in order of j.
#[inline(always)]
fn contact_sum(e: f64, x: f64, inside: impl Fn(f64) -> f64) -> f64 {
    let mut k = 0.0;
    let mut xi = x;
    while xi <= e {
        k += inside(xi);
        xi += 1.0;
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn parabola_hits_its_ends_and_peak() {
        let p = PairStiffness::from_mean(5e8, 1.24, 0.67);
        assert_relative_eq!(p.at(0.0), p.k_min_n_per_m, max_relative = 1e-12);
        assert_relative_eq!(p.at(1.24), p.k_min_n_per_m, max_relative = 1e-12);
        assert_relative_eq!(p.at(0.62), p.k_max_n_per_m, max_relative = 1e-12);
        assert_eq!(p.at(1.25), 0.0);
    }

    #[test]
    fn table_interpolates_and_integrates() {
        // k = 1 + x on [0, 2] with 3 samples: exact for a line, integral 4.
        let t = PairTable::new(2.0, vec![1.0, 2.0, 3.0]);
        assert_eq!(t.at(0.5), 1.5);
        assert_eq!(t.at(2.0), 3.0);
        assert_eq!(t.at(2.1), 0.0);
        assert!((t.integral() - 4.0).abs() < 1e-12);
    }
}
