//! The spectral lines each error produces, for `gearscope frequencies` and the tests.

use super::{ErrorGear, ManufacturingError};
use crate::gearset::{GearSet, Kinematics};

/// One line an error produces: its label and frequency, Hz.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ErrorLine {
    /// The error's spec.
    pub error: String,
    /// `f_m + f_rel`, `2 f_m`, …
    pub label: String,
    /// Its frequency, Hz.
    pub hz: f64,
}

/// The lines of `error` of gear set `gs` at the speeds `k` (its f_m decides: the tooth-count one or the
/// model's). A run-out or pitch errors of a gear turning at f_rel relative to the
/// carrier modulate the mesh at f_rel: f_m ± k f_rel (k = 1 for a run-out, 1..=3 shown
/// for pitch errors), each also shifted by ± f_c at a fixed sensor (the carrier carries
/// the planets past it; Inalpolat & Kahraman 2010). The carrier frame is where pins and
/// the carrier's run-out stand still: f_rel = 0, and a fixed sensor hears f_m ± f_c and
/// f_m ± 2 f_c (the N-fold rule broken). A profile error adds h f_m for each harmonic h.
pub fn lines(error: &ManufacturingError, gs: &GearSet, k: &Kinematics) -> Vec<ErrorLine> {
    let spec = error.spec();
    let line = |label: String, hz: f64| ErrorLine {
        error: spec.clone(),
        label,
        hz,
    };
    let (fm, fc) = (k.mesh_hz, k.carrier_hz);
    let relative = |gear: ErrorGear| match gear {
        ErrorGear::Sun => Some(("f_rel", k.mesh_hz / f64::from(gs.teeth.sun))),
        ErrorGear::Planet(_) => Some(("f_p", k.mesh_hz / f64::from(gs.teeth.planet))),
        ErrorGear::Ring => Some(("f_c", k.carrier_hz)),
        ErrorGear::Carrier => None,
    };
    let comb = |name: &str, f_rel: f64, orders: u32| {
        let mut out = Vec::new();
        for m in 1..=orders {
            let mk = if m == 1 {
                String::new()
            } else {
                format!("{m} ")
            };
            for (s, sign) in [("-", -1.0), ("+", 1.0)] {
                let base = fm + sign * f64::from(m) * f_rel;
                out.push(line(format!("f_m {s} {mk}{name}"), base));
                for (t, shift) in [("-", -1.0), ("+", 1.0)] {
                    out.push(line(
                        format!("f_m {s} {mk}{name} {t} f_c"),
                        base + shift * fc,
                    ));
                }
            }
        }
        out
    };
    let carrier_frame = || {
        [
            (-2.0, "f_m - 2 f_c"),
            (-1.0, "f_m - f_c"),
            (1.0, "f_m + f_c"),
            (2.0, "f_m + 2 f_c"),
        ]
        .iter()
        .map(|&(m, label)| line(label.into(), fm + m * fc))
        .collect::<Vec<_>>()
    };
    match error {
        ManufacturingError::RunOut(r) => match relative(r.gear) {
            Some(("f_c", _)) => carrier_frame(),
            Some((name, f)) => comb(name, f, 1),
            None => carrier_frame(),
        },
        ManufacturingError::Pin(_) => carrier_frame(),
        ManufacturingError::Pitch(p) => match relative(p.gear) {
            Some(("f_c", _)) => carrier_frame(),
            Some((name, f)) => comb(name, f, 3),
            None => Vec::new(),
        },
        ManufacturingError::Profile(p) => p
            .harmonics
            .iter()
            .enumerate()
            .filter(|(_, c)| **c != 0.0)
            .map(|(h, _)| {
                let h = h + 1;
                let label = if h == 1 {
                    "f_m".to_string()
                } else {
                    format!("{h} f_m")
                };
                line(label, h as f64 * fm)
            })
            .collect(),
    }
}
