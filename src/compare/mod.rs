//! Comparing two runs' outputs (recordings or CSV files) value by value: which series
//! match within a tolerance, the largest absolute and relative differences and where, the
//! run parameters that differ, and both runs' validity verdicts.
//!
//! Both files are first read into a [`Table`] (`rrd` reads an `.rrd` with Rerun's
//! dataframe API, `csv` a `simulate` or `sweep` CSV), then [`compare`]d series by series.
//! A value pair (b, n) matches when |n − b| ≤ atol + rtol·|b| (the rule of NumPy's
//! `allclose`, with the baseline as the reference), NaN matching NaN; texts match when
//! equal.

pub mod csv;
#[cfg(feature = "record")]
pub mod rrd;
mod table;

use std::collections::BTreeMap;

use serde::Serialize;

pub use table::{Series, Table};

/// Errors reading a file to compare.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// A file cannot be read as a recording or a CSV.
    #[error("cannot read `{path}`: {reason}")]
    Unreadable {
        /// The file.
        path: String,
        /// Why not.
        reason: String,
    },
    /// The two files cannot be compared (different kinds of file).
    #[error("cannot compare `{baseline}` with `{new}`: {reason}")]
    Incompatible {
        /// The baseline file.
        baseline: String,
        /// The new file.
        new: String,
        /// Why they cannot be compared.
        reason: String,
    },
}

/// The tolerance of a comparison: |new − baseline| ≤ atol + rtol·|baseline|.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerance {
    /// Relative tolerance (of the baseline's value).
    pub rtol: f64,
    /// Absolute tolerance, in the series' unit.
    pub atol: f64,
}

impl Tolerance {
    fn matches(&self, b: f64, n: f64) -> bool {
        if b.is_nan() || n.is_nan() {
            return b.is_nan() && n.is_nan();
        }
        if b == n {
            return true; // equal infinities too
        }
        (n - b).abs() <= self.atol + self.rtol * b.abs()
    }
}

/// One largest difference and where it is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Difference {
    /// The difference: |new − baseline|, or that divided by max(|new|, |baseline|).
    pub value: f64,
    /// The row's key (a time in s on a duration timeline, else the key column's value or
    /// the row number).
    pub key: f64,
    /// The row number (0-based, in key order).
    pub row: usize,
    /// The value's position within the row (0 for scalars).
    pub index: usize,
    /// The baseline's value there.
    pub baseline: f64,
    /// The new file's value there.
    pub new: f64,
}

/// The verdict on one series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Every value within the tolerance, every key and text equal.
    Match,
    /// Something differs.
    Differs,
    /// The series is only in the baseline.
    OnlyInBaseline,
    /// The series is only in the new file.
    OnlyInNew,
}

impl Status {
    /// The status as the report prints it (`match`, `differs`, …).
    pub fn name(self) -> &'static str {
        match self {
            Self::Match => "match",
            Self::Differs => "differs",
            Self::OnlyInBaseline => "only in baseline",
            Self::OnlyInNew => "only in new",
        }
    }
}

/// The comparison of one series (an entity's component, or a CSV column).
#[derive(Debug, Clone, Serialize)]
pub struct SeriesReport {
    /// Entity path (or `csv`).
    pub entity: String,
    /// Component (or column name).
    pub component: String,
    /// The verdict on the series.
    pub status: Status,
    /// What the key of a row is: a timeline's name, a column's, or `row`.
    pub key: String,
    /// Rows in the baseline.
    pub rows_baseline: usize,
    /// Rows in the new file.
    pub rows_new: usize,
    /// Numbers compared.
    pub values: usize,
    /// Numbers outside the tolerance.
    pub values_differing: usize,
    /// Where the largest absolute difference is.
    pub max_abs_diff: Option<Difference>,
    /// Where the largest relative difference is.
    pub max_rel_diff: Option<Difference>,
    /// Rows whose keys differ, and the largest key difference.
    pub keys_differing: usize,
    /// The largest key difference (in the key's unit).
    pub max_key_diff: f64,
    /// Rows whose number of values differs.
    pub shape_differing: usize,
    /// Texts compared.
    pub texts: usize,
    /// Texts that differ.
    pub texts_differing: usize,
    /// The first differing text, as "row R: `baseline line` vs `new line`".
    pub first_text_difference: Option<String>,
}

/// A run parameter that differs (absent on one side: `None`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterDifference {
    /// The parameter's name.
    pub name: String,
    /// Its value in the baseline.
    pub baseline: Option<String>,
    /// Its value in the new file.
    pub new: Option<String>,
}

/// The comparison of two files.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The baseline file's path.
    pub baseline: String,
    /// The new file's path.
    pub new: String,
    /// What wrote each file (e.g. "Rerun 0.36.3", "CSV").
    pub format_baseline: String,
    /// What wrote the new file.
    pub format_new: String,
    /// The tolerance the values were compared with.
    pub tolerance: Tolerance,
    /// True when every series matches.
    pub matches: bool,
    /// Series compared.
    pub series_compared: usize,
    /// Series that differ (or are on one side only).
    pub series_differing: usize,
    /// The run parameters that differ.
    pub parameters_differing: Vec<ParameterDifference>,
    /// The baseline's validity verdict, when it states one.
    pub validity_baseline: Option<String>,
    /// The new file's validity verdict, when it states one.
    pub validity_new: Option<String>,
    /// Every series' comparison.
    pub series: Vec<SeriesReport>,
}

/// Compares `new` with `baseline` within `tol`.
pub fn compare(baseline: &Table, new: &Table, tol: Tolerance) -> Report {
    let mut series = Vec::new();
    let names: std::collections::BTreeSet<&(String, String)> =
        baseline.series.keys().chain(new.series.keys()).collect();
    for name in names {
        series.push(match (baseline.series.get(name), new.series.get(name)) {
            (Some(b), Some(n)) => compare_series(name, b, n, tol),
            (Some(b), None) => one_sided(name, b, Status::OnlyInBaseline),
            (None, Some(n)) => one_sided(name, n, Status::OnlyInNew),
            (None, None) => unreachable!("a name from one of the two maps"),
        });
    }
    let parameters_differing = differing_parameters(&baseline.parameters, &new.parameters);
    let series_differing = series.iter().filter(|s| s.status != Status::Match).count();
    Report {
        baseline: baseline.path.clone(),
        new: new.path.clone(),
        format_baseline: baseline.format.clone(),
        format_new: new.format.clone(),
        tolerance: tol,
        matches: series_differing == 0,
        series_compared: series.len(),
        series_differing,
        parameters_differing,
        validity_baseline: baseline.validity.clone(),
        validity_new: new.validity.clone(),
        series,
    }
}

fn differing_parameters(
    b: &BTreeMap<String, String>,
    n: &BTreeMap<String, String>,
) -> Vec<ParameterDifference> {
    let names: std::collections::BTreeSet<&String> = b.keys().chain(n.keys()).collect();
    names
        .into_iter()
        .filter(|k| b.get(*k) != n.get(*k))
        .map(|k| ParameterDifference {
            name: k.clone(),
            baseline: b.get(k).cloned(),
            new: n.get(k).cloned(),
        })
        .collect()
}

fn empty_report(name: &(String, String), key: &str, status: Status) -> SeriesReport {
    SeriesReport {
        entity: name.0.clone(),
        component: name.1.clone(),
        status,
        key: key.to_string(),
        rows_baseline: 0,
        rows_new: 0,
        values: 0,
        values_differing: 0,
        max_abs_diff: None,
        max_rel_diff: None,
        keys_differing: 0,
        max_key_diff: 0.0,
        shape_differing: 0,
        texts: 0,
        texts_differing: 0,
        first_text_difference: None,
    }
}

fn one_sided(name: &(String, String), s: &Series, status: Status) -> SeriesReport {
    let mut r = empty_report(name, &s.key, status);
    if status == Status::OnlyInBaseline {
        r.rows_baseline = s.rows();
    } else {
        r.rows_new = s.rows();
    }
    r
}

/// Keeps the larger of `best` and a candidate (NaN-free candidates only).
fn keep_max(best: &mut Option<Difference>, d: Difference) {
    if best.is_none_or(|b| d.value > b.value) {
        *best = Some(d);
    }
}

fn compare_series(name: &(String, String), b: &Series, n: &Series, tol: Tolerance) -> SeriesReport {
    let mut r = empty_report(name, &b.key, Status::Match);
    r.rows_baseline = b.rows();
    r.rows_new = n.rows();
    let rows = b.rows().min(n.rows());
    for row in 0..rows {
        let (kb, kn) = (b.keys[row], n.keys[row]);
        if b.key_compared && !tol.matches(kb, kn) {
            r.keys_differing += 1;
            r.max_key_diff = r.max_key_diff.max((kn - kb).abs());
        }
        let (vb, vn) = (b.row_values(row), n.row_values(row));
        if vb.len() != vn.len() {
            r.shape_differing += 1;
            continue;
        }
        for (index, (&x, &y)) in vb.iter().zip(vn).enumerate() {
            r.values += 1;
            if !tol.matches(x, y) {
                r.values_differing += 1;
            }
            let abs = (y - x).abs();
            if !abs.is_nan() && abs > 0.0 {
                let at = |value| Difference {
                    value,
                    key: kb,
                    row,
                    index,
                    baseline: x,
                    new: y,
                };
                keep_max(&mut r.max_abs_diff, at(abs));
                keep_max(&mut r.max_rel_diff, at(abs / x.abs().max(y.abs())));
            } else if x.is_nan() != y.is_nan() {
                // NaN on one side only: an infinite difference.
                let at = Difference {
                    value: f64::INFINITY,
                    key: kb,
                    row,
                    index,
                    baseline: x,
                    new: y,
                };
                keep_max(&mut r.max_abs_diff, at);
                keep_max(&mut r.max_rel_diff, at);
            }
        }
    }
    let (tb, tn) = (&b.texts, &n.texts);
    r.texts = tb.len().max(tn.len());
    for i in 0..r.texts {
        let (x, y) = (tb.get(i), tn.get(i));
        if x.map(|t| &t.1) != y.map(|t| &t.1) {
            r.texts_differing += 1;
            if r.first_text_difference.is_none() {
                r.first_text_difference = Some(first_line_difference(x, y));
            }
        }
    }
    let differs = r.rows_baseline != r.rows_new
        || r.values_differing > 0
        || r.keys_differing > 0
        || r.shape_differing > 0
        || r.texts_differing > 0;
    if differs {
        r.status = Status::Differs;
    }
    r
}

/// "row R: `line` vs `line`", the first line where two texts differ.
fn first_line_difference(b: Option<&(usize, String)>, n: Option<&(usize, String)>) -> String {
    let row = b.or(n).map_or(0, |t| t.0);
    let (lb, ln) = match (b, n) {
        (Some(b), Some(n)) => {
            let mut lines = b.1.lines().zip(n.1.lines());
            lines
                .find(|(x, y)| x != y)
                .map(|(x, y)| (x.to_string(), y.to_string()))
                .unwrap_or_else(|| {
                    (
                        format!("({} lines)", b.1.lines().count()),
                        format!("({} lines)", n.1.lines().count()),
                    )
                })
        }
        (Some(b), None) => (
            b.1.lines().next().unwrap_or("").to_string(),
            "(absent)".into(),
        ),
        (None, Some(n)) => (
            "(absent)".into(),
            n.1.lines().next().unwrap_or("").to_string(),
        ),
        (None, None) => (String::new(), String::new()),
    };
    let cut = |s: String| {
        if s.chars().count() > 100 {
            s.chars().take(100).collect::<String>() + "…"
        } else {
            s
        }
    };
    format!("row {row}: `{}` vs `{}`", cut(lb), cut(ln))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(values: &[f64], texts: &[&str]) -> Table {
        let mut t = Table::new("x", "test");
        let mut s = Series::new("sim_time", true);
        for (i, &v) in values.iter().enumerate() {
            s.push_row(i as f64 * 0.5, &[v, 2.0 * v]);
        }
        for (i, text) in texts.iter().enumerate() {
            s.texts.push((i, text.to_string()));
        }
        t.series.insert(("/a".into(), "c".into()), s);
        t
    }

    const TOL: Tolerance = Tolerance {
        rtol: 1e-6,
        atol: 0.0,
    };

    #[test]
    fn identical_tables_match() {
        let t = table(&[1.0, f64::NAN, -3.0], &["x"]);
        let r = compare(&t, &t, TOL);
        assert!(r.matches, "{r:?}");
        assert_eq!(r.series[0].values, 6);
        assert!(r.series[0].max_abs_diff.is_none());
    }

    #[test]
    fn the_largest_difference_is_found_and_placed() {
        // Row 1 (key 0.5 s) moves by 0.5 (its second value by 1.0): outside 1e-6 relative.
        let b = table(&[1.0, 2.0, 3.0], &[]);
        let n = table(&[1.0, 2.5, 3.0 + 1e-9], &[]);
        let r = compare(&b, &n, TOL);
        assert!(!r.matches);
        let s = &r.series[0];
        assert_eq!(s.status, Status::Differs);
        // 2 of 6 values differ beyond the tolerance: row 1's (3e-9/3 = 1e-9 relative on
        // row 2 is inside it).
        assert_eq!(s.values_differing, 2);
        let d = s.max_abs_diff.unwrap();
        assert_eq!((d.row, d.index, d.key), (1, 1, 0.5));
        assert!((d.value - 1.0).abs() < 1e-12, "{d:?}");
        // Relative: 0.5 / 2.5 = 0.2 on both values of row 1; the first is kept.
        let d = s.max_rel_diff.unwrap();
        assert!((d.value - 0.2).abs() < 1e-12, "{d:?}");
    }

    #[test]
    fn missing_rows_texts_and_series_are_reported() {
        let b = table(&[1.0, 2.0], &["a\nb"]);
        let mut n = table(&[1.0], &["a\nc"]);
        n.series
            .insert(("/b".into(), "c".into()), Series::new("row", false));
        let r = compare(&b, &n, TOL);
        assert_eq!(r.series_differing, 2);
        let s = &r.series[0];
        assert_eq!((s.rows_baseline, s.rows_new), (2, 1));
        assert_eq!(s.texts_differing, 1);
        assert_eq!(
            s.first_text_difference.as_deref(),
            Some("row 0: `b` vs `c`")
        );
        assert_eq!(r.series[1].status, Status::OnlyInNew);
    }

    #[test]
    fn tolerance_is_numpys_allclose() {
        let t = Tolerance {
            rtol: 1e-3,
            atol: 1e-6,
        };
        assert!(t.matches(1000.0, 1000.9)); // 0.9 ≤ 1e-6 + 1
        assert!(!t.matches(1000.0, 1001.1));
        assert!(t.matches(0.0, 5e-7)); // atol near zero
        assert!(!t.matches(1.0, f64::NAN));
        assert!(t.matches(f64::INFINITY, f64::INFINITY));
    }
}
