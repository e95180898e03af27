//! Line amplitudes that do not mislead (issue 11): the value of a spectrum at a
//! characteristic frequency is reported only when that line is resolved from its nearest
//! neighbour cursor, i.e. the two lie at least [`RESOLVED_BINS`] analysis bins apart.
//! Closer than that, a Hann window's main lobe (±2 bins) mixes them and the ±1-bin
//! maximum below would copy one line's value into the other's.

use serde::Serialize;

use super::cursors::Cursor;
use super::spectrum::Spectrum;

/// Lines closer than this are one frequency (a ring fault's f_rf = N f_c is the planets'
/// own passing line), Hz: no window resolves them, and the warning says so rather than
/// asking for an infinite one. Far above the rounding of a sum of cursor frequencies
/// (≈ 1e-13 Hz), far below any resolution an analysed window has (a 1000-s window:
/// 1e-3 Hz).
const COINCIDENT_HZ: f64 = 1e-9;

/// Lines closer than this many analysis bins (fs / window length) are not resolved.
pub const RESOLVED_BINS: f64 = 2.0;

/// The amplitude near `hz`: the largest bin within ±1 bin (the line may fall between
/// bins), 0 outside the spectrum.
fn amplitude_at(s: &Spectrum, hz: f64) -> f64 {
    let k = (hz / s.resolution_hz).round() as i64;
    (k - 1..=k + 1)
        .filter(|&i| i >= 0 && (i as usize) < s.amplitude.len())
        .map(|i| s.amplitude[i as usize])
        .fold(0.0, f64::max)
}

/// A characteristic line's amplitude, or why none is given.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "lowercase")]
pub enum LineValue {
    /// The ±1-bin amplitude of a resolved line.
    Resolved {
        /// The line's amplitude, in the signal's unit.
        amplitude: f64,
    },
    /// Closer to `neighbour` than [`RESOLVED_BINS`] bins (the nearest cursor's label;
    /// two or more joined by " and ", lowest frequency first, when equally near).
    Unresolved {
        /// The nearest cursor's label (or labels).
        neighbour: String,
        /// The distance to it, Hz.
        spacing_hz: f64,
        /// The analysis's resolution, fs / window length, Hz.
        resolution_hz: f64,
        /// The resolution that would resolve it, Hz (spacing / 2).
        needed_resolution_hz: f64,
    },
}

impl LineValue {
    /// The amplitude, NaN when unresolved (for CSV/JSON columns).
    pub fn or_nan(&self) -> f64 {
        match self {
            Self::Resolved { amplitude } => *amplitude,
            Self::Unresolved { .. } => f64::NAN,
        }
    }

    /// Why the line has no value, naming the resolution needed (None when resolved).
    pub fn warning(&self, label: &str) -> Option<String> {
        match self {
            Self::Resolved { .. } => None,
            Self::Unresolved {
                neighbour,
                spacing_hz,
                resolution_hz,
                needed_resolution_hz,
            } if *spacing_hz <= COINCIDENT_HZ => Some(format!(
                "{label} coincides with {neighbour} (the same frequency, {spacing_hz:.1e} Hz \
                 apart): no analysed window separates them; reported as NaN"
            )),
            Self::Unresolved {
                neighbour,
                spacing_hz,
                resolution_hz,
                needed_resolution_hz,
            } => Some(format!(
                "{label} is not resolved from {neighbour} ({spacing_hz:.3} Hz apart at a \
                 resolution of {resolution_hz:.3} Hz): it needs a resolution of \
                 {needed_resolution_hz:.3} Hz or finer, an analysed window of at least \
                 {:.2} s; reported as NaN",
                1.0 / needed_resolution_hz
            )),
        }
    }
}

/// The value of the line `label` at `hz` in `s`, judged against every other cursor in
/// `cursors` (other labels; a cursor at the same frequency under another name counts).
pub fn line_value(s: &Spectrum, hz: f64, label: &str, cursors: &[Cursor]) -> LineValue {
    let res = s.window_resolution_hz;
    let others = || cursors.iter().filter(|c| c.label != label);
    let nearest = others()
        .map(|c| (c.hz - hz).abs())
        .min_by(|a, b| a.total_cmp(b));
    match nearest {
        Some(d) if d < RESOLVED_BINS * res => LineValue::Unresolved {
            neighbour: neighbours(others(), hz, d),
            spacing_hz: d,
            resolution_hz: res,
            needed_resolution_hz: d / RESOLVED_BINS,
        },
        _ => LineValue::Resolved {
            amplitude: amplitude_at(s, hz),
        },
    }
}

/// The labels of the cursors `d` from `hz`, lowest frequency first, joined by " and ":
/// lines placed symmetrically about `hz` (f_p + f_c lies halfway between 4 f_c and
/// 2 f_p − 2 f_c) are equally near, and naming only the one that comes out nearer by the
/// last bit would flip with any change of rounding. Equal within 1e-9 of `hz` (rounding
/// is ≈ 1e-16 of it).
fn neighbours<'a>(cursors: impl Iterator<Item = &'a Cursor>, hz: f64, d: f64) -> String {
    let tie = 1e-9 * hz.abs().max(d);
    let mut near: Vec<&Cursor> = cursors
        .filter(|c| ((c.hz - hz).abs() - d).abs() <= tie)
        .collect();
    near.sort_by(|a, b| a.hz.total_cmp(&b.hz).then_with(|| a.label.cmp(&b.label)));
    near.dedup_by(|a, b| a.label == b.label);
    near.iter()
        .map(|c| c.label.as_str())
        .collect::<Vec<_>>()
        .join(" and ")
}

/// The amplitude of the line at exactly `f_hz` in `x` (sampled at `fs_hz`): the
/// Hann-weighted projection 2|Σ w_n x_n e^{−2πi f n/fs}| / Σ w_n (a sine of amplitude A at
/// f reads A wherever f falls between bins). Lines closer than two window resolutions
/// (2 fs/len) leak into each other; the callers keep them further apart.
pub fn line_amplitude(x: &[f64], fs_hz: f64, f_hz: f64) -> f64 {
    let n = x.len();
    let (mut re, mut im, mut wsum) = (0.0, 0.0, 0.0);
    // The phasor advances by a fixed rotation (recomputed every 4096 samples from the
    // exact angle, so rounding does not accumulate).
    let step = std::f64::consts::TAU * f_hz / fs_hz;
    let (ds, dc) = step.sin_cos();
    let (mut s, mut c) = (0.0, 1.0);
    for (i, &v) in x.iter().enumerate() {
        if i % 4096 == 0 {
            (s, c) = (step * i as f64).sin_cos();
        }
        let w = 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n as f64).cos();
        re += w * v * c;
        im -= w * v * s;
        wsum += w;
        (s, c) = (s * dc + c * ds, c * dc - s * ds);
    }
    if wsum > 0.0 {
        2.0 * re.hypot(im) / wsum
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cursor(hz: f64, label: &str) -> Cursor {
        Cursor {
            hz,
            label: label.into(),
        }
    }

    #[test]
    fn close_lines_are_refused_and_far_ones_measured() {
        // 1.25 Hz bins (a 0.8-s window at 40 kHz); lines 1.3 Hz apart as in the issue.
        let s = Spectrum {
            resolution_hz: 1.25,
            window_resolution_hz: 1.25,
            amplitude: (0..80).map(|k| if k == 8 { 2.0 } else { 0.1 }).collect(),
        };
        let cs = [
            cursor(8.7, "f_p-f_c"),
            cursor(10.0, "f_p"),
            cursor(11.3, "f_p+f_c"),
            cursor(40.0, "f_s"),
        ];
        let v = line_value(&s, 10.0, "f_p", &cs);
        assert!(v.or_nan().is_nan());
        let w = v.warning("f_p").unwrap();
        // 1.3 Hz apart needs 0.65 Hz bins: a window of 1/0.65 = 1.54 s.
        assert!(
            w.contains("f_p-f_c") && w.contains("0.650") && w.contains("1.54 s"),
            "{w}"
        );
        // Both sidebands are 1.3 Hz away (by the last bit, 10 − 8.7 and 11.3 − 10 differ):
        // both are named, lower first, whatever the cursors' order.
        for order in [
            cs.clone(),
            [cs[2].clone(), cs[1].clone(), cs[0].clone(), cs[3].clone()],
        ] {
            match line_value(&s, 10.0, "f_p", &order) {
                LineValue::Unresolved { neighbour, .. } => {
                    assert_eq!(neighbour, "f_p-f_c and f_p+f_c");
                }
                v => panic!("{v:?}"),
            }
        }
        // A line at another's frequency (a ring fault's f_rf = 3 f_c): no window resolves
        // it, and the warning says so, not "a window of at least inf s".
        let same = [cursor(30.0, "f_rf"), cursor(30.0, "3f_c")];
        let w = line_value(&s, 30.0, "f_rf", &same).warning("f_rf").unwrap();
        assert!(
            w.contains("coincides with 3f_c") && !w.contains("inf"),
            "{w}"
        );
        // 40 Hz is 28.7 Hz from its neighbour: resolved, the ±1-bin maximum (bin 32).
        assert_eq!(line_value(&s, 40.0, "f_s", &cs).or_nan(), 0.1);
        assert_eq!(amplitude_at(&s, 9.0), 2.0);
        // Zero-padding does not help: 4× finer bins, same window resolution.
        let padded = Spectrum {
            resolution_hz: 0.3125,
            ..s
        };
        assert!(line_value(&padded, 10.0, "f_p", &cs).or_nan().is_nan());
    }

    #[test]
    fn line_amplitude_reads_a_sine_between_bins() {
        // 0.3 × sin at 123.4 Hz plus 1.0 at 150 Hz, 2 s at 1 kHz: within 1e-3 (the 150-Hz
        // line's Hann leakage 26.6 Hz = 53 resolutions away is below 1e-5 of it).
        let x: Vec<f64> = (0..2000)
            .map(|i| {
                let t = i as f64 / 1000.0;
                0.3 * (std::f64::consts::TAU * 123.4 * t).sin()
                    + (std::f64::consts::TAU * 150.0 * t).cos()
            })
            .collect();
        assert!((line_amplitude(&x, 1000.0, 123.4) - 0.3).abs() < 1e-3);
        assert!((line_amplitude(&x, 1000.0, 150.0) - 1.0).abs() < 1e-3);
        assert!(line_amplitude(&x, 1000.0, 137.0) < 1e-3);
    }
}
