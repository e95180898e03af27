//! Characteristic-frequency cursors of a gear set and labelled spectral peaks.

use serde::Serialize;

use super::lines::RESOLVED_BINS;
use super::spectrum::Spectrum;
use crate::gearset::Kinematics;

/// A labelled characteristic frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cursor {
    /// Its frequency, Hz (or carrier orders for an order spectrum).
    pub hz: f64,
    /// e.g. `f_c`, `3f_p`, `f_p+f_c`, `7f_m-2f_c`.
    pub label: String,
}

/// A spectral peak, labelled with the nearest cursor within the tolerance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Peak {
    /// The peak's frequency, Hz.
    pub hz: f64,
    /// Its amplitude, in the signal's unit.
    pub amplitude: f64,
    /// The nearest cursor within the tolerance, if any.
    pub label: Option<String>,
}

fn term(k: u32, name: &str) -> String {
    if k == 1 {
        name.to_string()
    } else {
        format!("{k}{name}")
    }
}

/// Cursors up to `max_hz`: harmonics 1–10 of f_c, f_s and f_p; every mesh harmonic k f_m;
/// mesh sidebands k f_m ± n f_c and fault sidebands k f_p ± n f_c (k ≤ 3), n = 1..3; the
/// same for f_sf (a sun fault) and f_rf (a ring fault) when `k.faulty_central` has them.
pub fn cursors(k: &Kinematics, max_hz: f64) -> Vec<Cursor> {
    let mut out = Vec::new();
    let mut push = |hz: f64, label: String| {
        if hz > 0.0 && hz <= max_hz {
            out.push(Cursor { hz, label });
        }
    };
    for (f, name) in [
        (k.carrier_hz, "f_c"),
        (k.sun_hz, "f_s"),
        (k.planet_hz, "f_p"),
    ] {
        for h in 1..=10 {
            push(f64::from(h) * f, term(h, name));
        }
    }
    let mesh_harmonics = if k.mesh_hz > 0.0 {
        (max_hz / k.mesh_hz).floor() as u32 + 1
    } else {
        0
    };
    // Sidebands base ± n f_c, n = 1..3, of the harmonic `h` of `name` at `base` Hz.
    let sidebands = |push: &mut dyn FnMut(f64, String), base: f64, h: u32, name: &str| {
        for n in 1..=3 {
            let side = f64::from(n) * k.carrier_hz;
            push(base + side, format!("{}+{}", term(h, name), term(n, "f_c")));
            push(base - side, format!("{}-{}", term(h, name), term(n, "f_c")));
        }
    };
    for h in 1..=mesh_harmonics.min(1000) {
        let base = f64::from(h) * k.mesh_hz;
        push(base, term(h, "f_m"));
        sidebands(&mut push, base, h, "f_m");
    }
    let mut faults = vec![(k.planet_hz, "f_p")];
    if k.faulty_central.sun {
        faults.push((k.sun_fault_hz, "f_sf"));
    }
    if k.faulty_central.ring {
        faults.push((k.ring_fault_hz, "f_rf"));
    }
    for &(f, name) in &faults[1..] {
        for h in 1..=10 {
            push(f64::from(h) * f, term(h, name));
        }
    }
    for (f, name) in faults {
        for h in 1..=3 {
            sidebands(&mut push, f64::from(h) * f, h, name);
        }
    }
    out.sort_by(|a, b| a.hz.total_cmp(&b.hz));
    out
}

/// Label tolerance at `hz`: 1.5 bins or 0.2 % of the frequency, whichever is larger
/// (the model's mesh rate sits 0.04 % below z_r f_c, and speeds fluctuate).
pub fn label_tolerance_hz(hz: f64, resolution_hz: f64) -> f64 {
    (1.5 * resolution_hz).max(0.002 * hz)
}

/// The `count` strongest local maxima of `s` in (min_hz, max_hz], at least 3 bins apart,
/// strongest first, each labelled with the nearest cursor within [`label_tolerance_hz`]
/// when that cursor alone explains it (no other cursor within [`RESOLVED_BINS`] bins of
/// the analysis resolution; otherwise the label is None).
pub fn find_peaks(
    s: &Spectrum,
    min_hz: f64,
    max_hz: f64,
    count: usize,
    cursors: &[Cursor],
) -> Vec<Peak> {
    let a = &s.amplitude;
    let mut cands: Vec<usize> = (1..a.len().saturating_sub(1))
        .filter(|&k| {
            let f = s.frequency_hz(k);
            f > min_hz && f <= max_hz && a[k] > a[k - 1] && a[k] >= a[k + 1] && a[k] > 0.0
        })
        .collect();
    cands.sort_by(|&x, &y| a[y].total_cmp(&a[x]));
    let mut picked: Vec<usize> = Vec::new();
    for k in cands {
        if picked.len() == count {
            break;
        }
        if picked.iter().all(|&p| p.abs_diff(k) >= 3) {
            picked.push(k);
        }
    }
    picked
        .into_iter()
        .map(|k| {
            let hz = s.frequency_hz(k);
            let tol = label_tolerance_hz(hz, s.resolution_hz);
            let nearest = cursors
                .iter()
                .map(|c| ((c.hz - hz).abs(), c))
                .filter(|(d, _)| *d <= tol)
                .min_by(|x, y| x.0.total_cmp(&y.0))
                .map(|(_, c)| c);
            // One cursor must explain the peak: none if another cursor is not resolved
            // from the nearest (closer than RESOLVED_BINS analysis bins).
            let label = nearest
                .filter(|c| {
                    !cursors.iter().any(|o| {
                        o.label != c.label
                            && (o.hz - c.hz).abs() < RESOLVED_BINS * s.window_resolution_hz
                    })
                })
                .map(|c| c.label.clone());
            Peak {
                hz,
                amplitude: a[k],
                label,
            }
        })
        .collect()
}
