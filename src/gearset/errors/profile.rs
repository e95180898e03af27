//! A profile error: the same static transmission error on every tooth of a gear.

use serde::Serialize;

use super::{ErrorGear, Keys, micrometres, um};

/// The largest number of harmonics a profile error lists.
const MAX_HARMONICS: usize = 32;

/// A static transmission error of every mesh of `gear`, periodic with the mesh period:
/// e(γ) = A Σ_h c_h sin(2π h γ), γ the mesh's contact position in pitches (profile form
/// errors, tip relief; the TE term of δ = b'q − e). A planet's touches both its meshes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToothProfileError {
    /// The gear whose flanks carry it (not the carrier).
    pub gear: ErrorGear,
    /// A, m.
    pub amplitude_m: f64,
    /// c_h of harmonics 1, 2, … of the mesh frequency (default `[1]`).
    pub harmonics: Vec<f64>,
}

impl ToothProfileError {
    pub(super) fn from_keys(k: &mut Keys, gear: ErrorGear) -> Result<Self, String> {
        if gear == ErrorGear::Carrier {
            return Err("a profile error sits on the sun, the ring or a planet".into());
        }
        let amplitude_m = micrometres(k, "amplitude_um", None, false)?;
        let harmonics = k.list("harmonics", -10.0, 10.0).map_err(|e| {
            format!("{e} (harmonics: 1 to {MAX_HARMONICS} relative amplitudes in [-10, 10])")
        })?;
        let harmonics = harmonics.unwrap_or_else(|| vec![1.0]);
        if harmonics.is_empty() || harmonics.len() > MAX_HARMONICS {
            return Err(format!(
                "harmonics has {} values: allowed 1 to {MAX_HARMONICS}",
                harmonics.len()
            ));
        }
        Ok(Self {
            gear,
            amplitude_m,
            harmonics,
        })
    }

    pub(super) fn spec(&self) -> String {
        let h = if self.harmonics == [1.0] {
            String::new()
        } else {
            let list: Vec<String> = self.harmonics.iter().map(|c| format!("{c}")).collect();
            format!(",harmonics=[{}]", list.join(","))
        };
        format!(
            "profile@{},amplitude_um={}{h}",
            self.gear.name(),
            um(self.amplitude_m)
        )
    }
}
