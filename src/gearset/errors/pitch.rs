//! Cumulative pitch (indexing) errors, one per tooth.

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use serde::Serialize;

use super::{ErrorGear, GearSet, Keys, MAX_ERROR_UM, um};

/// Where a gear's pitch errors come from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum PitchSource {
    /// Drawn: independent normal values, their mean removed and scaled so that their RMS
    /// is exactly `rms_m` (ChaCha8 seeded with `seed`: the same teeth on every machine).
    Random {
        /// RMS over the teeth, m.
        rms_m: f64,
        /// The generator's seed.
        seed: u64,
    },
    /// Listed in the spec, tooth 1 first.
    Listed,
}

/// The cumulative pitch error of every tooth of `gear`, m: tooth i's flank stands
/// `errors_m[i − 1]` proud of its nominal place along the line of action (positive
/// presses it into its mate). A mesh sees the mean of the errors of its pairs in
/// contact, weighted by each pair's stiffness, a comb at f_m ± k f_rel (f_rel the gear's
/// rotation relative to the carrier).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PitchErrors {
    /// The sun, the ring or a planet.
    pub gear: ErrorGear,
    /// How they were given.
    pub source: PitchSource,
    /// Per tooth, m (tooth 1 first).
    pub errors_m: Vec<f64>,
}

impl PitchErrors {
    pub(super) fn from_keys(k: &mut Keys, gear: ErrorGear, gs: &GearSet) -> Result<Self, String> {
        let Some(teeth) = gear.teeth(gs) else {
            return Err("pitch errors sit on the sun, ring or a planet, not the carrier".into());
        };
        let listed = k.list("errors_um", -MAX_ERROR_UM, MAX_ERROR_UM)?;
        let random = k.has("rms_um") || k.has("seed");
        match (listed, random) {
            (Some(_), true) => Err("give either rms_um and seed or errors_um, not both".into()),
            (Some(list), false) => {
                if list.len() != teeth as usize {
                    return Err(format!(
                        "errors_um needs {teeth} values (one per tooth of the {}), got {}",
                        gear.name(),
                        list.len()
                    ));
                }
                Ok(Self {
                    gear,
                    source: PitchSource::Listed,
                    errors_m: list.iter().map(|e| e * 1e-6).collect(),
                })
            }
            (None, _) => {
                let rms_m = k.number("rms_um", None, 0.0, MAX_ERROR_UM)? * 1e-6;
                let seed = k.number("seed", None, 0.0, u32::MAX.into())?;
                if seed.fract() != 0.0 {
                    return Err(format!(
                        "seed = {seed} is not a whole number (allowed 0..={})",
                        u32::MAX
                    ));
                }
                let seed = seed as u64;
                Ok(Self {
                    gear,
                    source: PitchSource::Random { rms_m, seed },
                    errors_m: drawn(teeth as usize, rms_m, seed),
                })
            }
        }
    }

    pub(super) fn spec(&self) -> String {
        let gear = self.gear.name();
        match self.source {
            PitchSource::Random { rms_m, seed } => {
                format!("pitch@{gear},rms_um={},seed={seed}", um(rms_m))
            }
            PitchSource::Listed => {
                let list: Vec<String> = self.errors_m.iter().map(|&e| um(e)).collect();
                format!("pitch@{gear},errors_um=[{}]", list.join(","))
            }
        }
    }
}

/// `teeth` values of zero mean and RMS exactly `rms_m` (0 for one tooth, or for
/// `rms_m` = 0).
fn drawn(teeth: usize, rms_m: f64, seed: u64) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let raw: Vec<f64> = (0..teeth)
        .map(|_| StandardNormal.sample(&mut rng))
        .collect();
    let mean = raw.iter().sum::<f64>() / teeth as f64;
    let centred: Vec<f64> = raw.iter().map(|x| x - mean).collect();
    let rms = (centred.iter().map(|x| x * x).sum::<f64>() / teeth as f64).sqrt();
    if rms == 0.0 {
        return vec![0.0; teeth];
    }
    centred.iter().map(|x| x / rms * rms_m).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drawn_errors_have_the_rms_and_a_zero_mean_and_follow_the_seed() {
        let a = drawn(96, 5e-6, 3);
        let rms = (a.iter().map(|x| x * x).sum::<f64>() / 96.0).sqrt();
        // Scaled to it: equal but for rounding.
        assert!((rms - 5e-6).abs() < 1e-18, "{rms}");
        assert!(a.iter().sum::<f64>().abs() < 1e-18);
        assert_eq!(a, drawn(96, 5e-6, 3));
        assert_ne!(a, drawn(96, 5e-6, 4));
    }
}
