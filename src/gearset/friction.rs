//! Tooth friction (`[mesh] friction_coeff`, `--friction MU`): Coulomb friction on each
//! tooth pair in contact, off (μ = 0) unless asked for. The mesh module tabulates its
//! direction and arms ([`crate::mesh::FrictionTables`]); the step applies it.

use serde::Serialize;

/// The largest friction coefficient accepted: lubricated steel gears run at 0.03–0.1
/// (realism notes §2.3); 0.5 already means dry, galling flanks.
pub const MAX_FRICTION_COEFF: f64 = 0.5;

/// The regularisation width of friction's reversal at the pitch point by default,
/// pitches of contact position: λ = tanh((X − X_pitch)/w) is within 1e-4 of its sign
/// 0.1 pitch from the pitch point, and spans ≈ 5 samples of the 64-a-pitch tables.
pub const DEFAULT_SMOOTHING_PITCH: f64 = 0.02;

/// Coulomb friction on the flanks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Friction {
    /// μ, in [0, [`MAX_FRICTION_COEFF`]]; 0 is no friction (the model of before).
    pub coeff: f64,
    /// w of the sign's regularisation tanh((X − X_pitch)/w), pitches, in (0, 0.5].
    pub smoothing_pitch: f64,
    /// X_pitch, the pitch point's contact position in a pair's contact, pitches from its
    /// start (in [0, ε]): by default from the `[tooth]` geometry's active path, or ε/2
    /// (symmetric addenda) for the paper's stiffness model, which has no geometry.
    pub pitch_point_pitch: Option<f64>,
}

impl Default for Friction {
    fn default() -> Self {
        Self {
            coeff: 0.0,
            smoothing_pitch: DEFAULT_SMOOTHING_PITCH,
            pitch_point_pitch: None,
        }
    }
}

impl Friction {
    /// Whether friction acts (μ > 0).
    pub fn is_on(&self) -> bool {
        self.coeff > 0.0
    }

    /// Checks every value against its allowed range (`contact_ratio` bounds the pitch
    /// point): the error is (key, reason).
    pub fn check(&self, contact_ratio: f64) -> Result<(), (&'static str, String)> {
        if !(0.0..=MAX_FRICTION_COEFF).contains(&self.coeff) {
            return Err((
                "friction_coeff",
                format!("must be in [0, {MAX_FRICTION_COEFF}], got {}", self.coeff),
            ));
        }
        if !(self.smoothing_pitch > 0.0 && self.smoothing_pitch <= 0.5) {
            return Err((
                "friction_smoothing_pitch",
                format!("must be in (0, 0.5] pitches, got {}", self.smoothing_pitch),
            ));
        }
        if let Some(x) = self.pitch_point_pitch
            && !(0.0..=contact_ratio).contains(&x)
        {
            return Err((
                "friction_pitch_point_pitch",
                format!("must be in [0, {contact_ratio}] (the contact ratio), got {x}"),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_checks_name_the_key_and_the_range() {
        assert!(Friction::default().check(1.6).is_ok());
        let bad = |f: Friction| f.check(1.6).unwrap_err();
        let mu = bad(Friction {
            coeff: 0.7,
            ..Friction::default()
        });
        assert_eq!(mu.0, "friction_coeff");
        assert!(
            mu.1.contains("[0, 0.5]") && mu.1.contains("0.7"),
            "{}",
            mu.1
        );
        let nan = bad(Friction {
            coeff: f64::NAN,
            ..Friction::default()
        });
        assert_eq!(nan.0, "friction_coeff");
        let w = bad(Friction {
            smoothing_pitch: 0.0,
            ..Friction::default()
        });
        assert_eq!(w.0, "friction_smoothing_pitch");
        let x = bad(Friction {
            pitch_point_pitch: Some(1.7),
            ..Friction::default()
        });
        assert_eq!(x.0, "friction_pitch_point_pitch");
        assert!(x.1.contains("1.6"), "{}", x.1);
    }
}
