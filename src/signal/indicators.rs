//! Gear condition indicators (issue 13, item 5), as MATLAB's `gearConditionMetrics`
//! documents them (after Večeř, Kreidl & Šmíd, "Condition indicators for gearbox
//! condition monitoring systems", Acta Polytechnica 45, 2005, and Zakrajsek, Townsend &
//! Decker, NASA TM-105950, 1993). With x the TSA record, d its difference signal, r its
//! residual, y its regular signal (see [`super::tsa`]), N the record length and a bar
//! the mean:
//! - RMS, peak max|x|, crest factor peak/RMS, kurtosis N Σ(x−x̄)⁴ / (Σ(x−x̄)²)² of x;
//! - FM0 = (max x − min x) / Σ_h A_h, A_h the amplitude of mesh harmonic h in x;
//! - FM4 = N Σ(d−d̄)⁴ / (Σ(d−d̄)²)²;
//! - M6A = N² Σ(d−d̄)⁶ / (Σ(d−d̄)²)³;
//! - M8A = N³ Σ(d−d̄)⁸ / (Σ(d−d̄)²)⁴;
//! - NA4 = N Σ(r−r̄)⁴ / ((1/M) Σ_m Σ(r_m−r̄_m)²)², the variance averaged over the M records
//!   of a run history up to the current one; for one record (M = 1, [`Indicators::of`])
//!   the kurtosis of r, for a series of records [`na4_run`];
//! - ER (energy ratio) = RMS(d) / RMS(y);
//! - SLF (sideband level factor) = (A_{z−1} + A_{z+1}) / σ_x, the first-order sidebands of
//!   the fundamental mesh order z over the standard deviation of x.
//!
//! A ratio whose denominator is zero (a constant record) is reported as NaN and written
//! as null in JSON: "undefined", not a number that means nothing.

use serde::Serialize;

use super::stats::Stats;
use super::tsa::TsaParts;

/// The indicators of one TSA record.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Indicators {
    /// RMS of the record.
    pub rms: f64,
    /// max |x|.
    pub peak: f64,
    /// Peak over RMS.
    pub crest_factor: f64,
    /// Kurtosis of the record (3 for Gaussian).
    pub kurtosis: f64,
    /// FM0: peak-to-peak over the sum of the mesh harmonics' amplitudes.
    pub fm0: f64,
    /// FM4: kurtosis of the difference signal.
    pub fm4: f64,
    /// M6A: normalised sixth moment of the difference signal.
    pub m6a: f64,
    /// M8A: normalised eighth moment of the difference signal.
    pub m8a: f64,
    /// NA4: kurtosis of the residual over the run history's mean variance.
    pub na4: f64,
    /// ER: RMS of the difference signal over RMS of the regular signal.
    pub er: f64,
    /// SLF: the first-order mesh sidebands' amplitudes over the record's standard deviation.
    pub slf: f64,
}

/// N^(k/2 − 1) Σ(v−v̄)^k / (Σ(v−v̄)²)^(k/2): the k-th normalised moment (k even).
pub fn normalised_moment(v: &[f64], k: i32) -> f64 {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let (mut m2, mut mk) = (0.0, 0.0);
    for &x in v {
        let d = x - mean;
        m2 += d * d;
        mk += d.powi(k);
    }
    ratio(n.powi(k / 2 - 1) * mk, m2.powi(k / 2))
}

/// NA4 of each record of a run history, in order: record m's residual r_m normalised by
/// the variance averaged over records 1..=m (MATLAB's `gearConditionMetrics` with records
/// sorted chronologically): NA4_m = N Σ(r_m−r̄_m)⁴ / ((1/m) Σ_{j≤m} Σ(r_j−r̄_j)²)². Unlike
/// the kurtosis, it grows when the residual's amplitude grows from record to record.
/// Records of unequal length use each record's own N.
pub fn na4_run(residuals: &[&[f64]]) -> Vec<f64> {
    let mut variance_sum = 0.0;
    residuals
        .iter()
        .enumerate()
        .map(|(m, r)| {
            let n = r.len() as f64;
            let mean = r.iter().sum::<f64>() / n;
            let (mut m2, mut m4) = (0.0, 0.0);
            for &x in *r {
                let d = x - mean;
                m2 += d * d;
                m4 += d.powi(4);
            }
            variance_sum += m2;
            ratio(n * m4, (variance_sum / (m + 1) as f64).powi(2))
        })
        .collect()
}

fn ratio(num: f64, den: f64) -> f64 {
    if den > 0.0 { num / den } else { f64::NAN }
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

impl Indicators {
    /// The indicators of a decomposed record whose fundamental mesh order is `mesh_bin`.
    pub fn of(parts: &TsaParts, mesh_bin: usize) -> Self {
        let x = &parts.tsa;
        let s = Stats::of(x);
        let a = &parts.order_amplitude;
        let amp = |k: usize| a.get(k).copied().unwrap_or(0.0);
        let mesh_sum: f64 = parts.mesh_orders.iter().map(|&o| amp(o)).sum();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let sigma = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64).sqrt();
        let sidebands = amp(mesh_bin + 1) + if mesh_bin > 1 { amp(mesh_bin - 1) } else { 0.0 };
        Self {
            rms: s.rms,
            peak: s.peak,
            crest_factor: ratio(s.peak, s.rms),
            kurtosis: normalised_moment(x, 4),
            fm0: ratio(s.peak_to_peak, mesh_sum),
            fm4: normalised_moment(&parts.difference, 4),
            m6a: normalised_moment(&parts.difference, 6),
            m8a: normalised_moment(&parts.difference, 8),
            na4: normalised_moment(&parts.residual, 4),
            er: ratio(rms(&parts.difference), rms(&parts.regular)),
            slf: ratio(sidebands, sigma),
        }
    }

    /// The names of [`Self::values`], as in JSON and CSV columns.
    pub const NAMES: [&'static str; 11] = [
        "rms",
        "peak",
        "crest_factor",
        "kurtosis",
        "fm0",
        "fm4",
        "m6a",
        "m8a",
        "na4",
        "er",
        "slf",
    ];

    /// The inverse of [`Self::values`].
    pub fn from_values(v: [f64; 11]) -> Self {
        let [
            rms,
            peak,
            crest_factor,
            kurtosis,
            fm0,
            fm4,
            m6a,
            m8a,
            na4,
            er,
            slf,
        ] = v;
        Self {
            rms,
            peak,
            crest_factor,
            kurtosis,
            fm0,
            fm4,
            m6a,
            m8a,
            na4,
            er,
            slf,
        }
    }

    /// The values in the order of [`Self::NAMES`].
    pub fn values(&self) -> [f64; 11] {
        [
            self.rms,
            self.peak,
            self.crest_factor,
            self.kurtosis,
            self.fm0,
            self.fm4,
            self.m6a,
            self.m8a,
            self.na4,
            self.er,
            self.slf,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::tsa::TsaOrders;

    /// NA4 over a run history: equal records give the kurtosis every time (M = 1 and
    /// M > 1 agree); a record twice as large as the one before reads 16 Σr⁴ over
    /// ((1 + 4)/2 Σr²)², 16/6.25 = 2.56 × its kurtosis, where the kurtosis stays put.
    #[test]
    fn na4_grows_with_the_residual_over_a_run_history() {
        let r: Vec<f64> = (0..64)
            .map(|i| ((i * 7 % 11) as f64 - 5.0).powi(3))
            .collect();
        let k = normalised_moment(&r, 4);
        let twice: Vec<f64> = r.iter().map(|x| 2.0 * x).collect();
        let same = na4_run(&[&r, &r, &r]);
        for v in &same {
            assert!((v - k).abs() < 1e-12 * k, "{v} vs {k}");
        }
        let grown = na4_run(&[&r, &twice]);
        assert!((grown[0] - k).abs() < 1e-12 * k);
        assert!((grown[1] / k - 2.56).abs() < 1e-12, "{}", grown[1] / k);
        assert!((normalised_moment(&twice, 4) - k).abs() < 1e-12 * k);
        assert!(na4_run(&[&[1.0, 1.0]])[0].is_nan());
    }

    /// A pure mesh tone: FM0 = 2A/A = 2, SLF = 0,
    /// crest factor √2, kurtosis 1.5, a difference signal of round-off only.
    #[test]
    fn pure_mesh_tone() {
        let n = 256;
        let x: Vec<f64> = (0..n)
            .map(|i| 2.0 * (std::f64::consts::TAU * 8.0 * i as f64 / n as f64).sin())
            .collect();
        let parts = TsaParts::of(x, TsaOrders::standard(8));
        let ind = Indicators::of(&parts, 8);
        assert!((ind.fm0 - 2.0).abs() < 1e-9, "{}", ind.fm0);
        assert!(ind.slf.abs() < 1e-9);
        assert!((ind.crest_factor - 2f64.sqrt()).abs() < 1e-9);
        assert!((ind.kurtosis - 1.5).abs() < 1e-9);
        assert!(rms(&parts.difference) < 1e-12);
    }

    /// The normalised moments of a two-level square wave: all 1.
    #[test]
    fn square_wave_moments() {
        let v: Vec<f64> = (0..100)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        for k in [4, 6, 8] {
            assert!((normalised_moment(&v, k) - 1.0).abs() < 1e-12);
        }
        assert!(normalised_moment(&[2.0; 10], 4).is_nan());
    }
}
