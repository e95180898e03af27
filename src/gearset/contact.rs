//! How a mesh spring acts when its teeth stop pressing on each other (issue 11).
//!
//! The paper's mesh springs are linear: a negative compression δ along the line of action
//! (teeth moving apart; δ is positive while they press on each other, as in operation)
//! gives a negative force, i.e. the teeth *pull*. That is the `linear` model, kept as the
//! default so the reproduction stays the paper's. The other two are the usual
//! piecewise-linear mesh laws of lumped gear models (Kahraman & Singh, J. Sound Vib. 142
//! (1990); Parker, Vijayakar & Imajo, J. Sound Vib. 237 (2000)):
//!
//! | model | force along the line of action for compression δ |
//! |---|---|
//! | `linear` | k δ for every δ (the paper) |
//! | `separation` | k δ for δ ≥ 0, 0 for δ < 0 (teeth separate, no back flank) |
//! | `backlash` | k δ for δ ≥ 0, 0 for −b ≤ δ < 0, k (δ + b) for δ < −b (back-flank contact) |
//!
//! The back flank uses the same k(t) as the drive flank (the simplification of the
//! papers above: the two flanks' contact ratios and phases are not modelled apart).
//! δ is evaluated at the Newmark predictor, where the stepper evaluates k (readings
//! §15), so the law switches at most once per step.

use serde::{Deserialize, Serialize};

/// The mesh contact law (preset `[mesh] contact`, CLI `--contact`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ContactModel {
    /// Linear springs that also pull (the paper).
    #[default]
    Linear,
    /// No force while the deflection is negative.
    Separation,
    /// A dead zone of the backlash width, then back-flank contact.
    Backlash,
}

impl ContactModel {
    /// The name used in presets, on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::Separation => "separation",
            Self::Backlash => "backlash",
        }
    }
}

/// The contact law and the backlash of each mesh type.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Contact {
    /// The contact law.
    pub model: ContactModel,
    /// Backlash b of the sun–planet meshes along the line of action, m (`backlash` only).
    pub sun_backlash_m: f64,
    /// Backlash b of the ring–planet meshes along the line of action, m (`backlash` only).
    pub ring_backlash_m: f64,
}

/// The largest backlash accepted, µm (1 mm: far beyond any gear's).
pub const MAX_BACKLASH_UM: f64 = 1000.0;

impl Contact {
    /// Puts a contact law and backlash widths (sun, ring, µm along the line of action)
    /// over these where given (the CLI's `--contact`/`--backlash-um`, the explorer's
    /// controls), then [`Contact::check`]s the result.
    pub fn set_overrides(
        &mut self,
        model: Option<ContactModel>,
        backlash_um: Option<[f64; 2]>,
    ) -> Result<(), (&'static str, String)> {
        if let Some(m) = model {
            self.model = m;
        }
        if let Some([sun, ring]) = backlash_um {
            self.sun_backlash_m = sun * 1e-6;
            self.ring_backlash_m = ring * 1e-6;
        }
        self.check()
    }

    /// Checks that a `backlash` model has a width > 0 on both mesh types (0 would be the
    /// linear law) and that the widths are in [0, 1000] µm; the error names the field.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        for (field, b) in [
            ("sun_backlash_um", self.sun_backlash_m),
            ("ring_backlash_um", self.ring_backlash_m),
        ] {
            let um = b * 1e6;
            if !(um.is_finite() && (0.0..=MAX_BACKLASH_UM).contains(&um)) {
                return Err((
                    field,
                    format!("must be in [0, {MAX_BACKLASH_UM}] µm, got {um}"),
                ));
            }
            if self.model == ContactModel::Backlash && um == 0.0 {
                return Err((
                    field,
                    "must be > 0 µm with contact = \"backlash\" (a zero backlash is the linear law)"
                        .to_string(),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backlash_needs_a_width() {
        let mut c = Contact {
            model: ContactModel::Backlash,
            sun_backlash_m: 50e-6,
            ring_backlash_m: 0.0,
        };
        let (field, why) = c.check().unwrap_err();
        assert_eq!(field, "ring_backlash_um");
        assert!(why.contains("> 0"), "{why}");
        c.ring_backlash_m = 2e-3;
        let (_, why) = c.check().unwrap_err();
        assert!(why.contains("[0, 1000]") && why.contains("2000"), "{why}");
        c.ring_backlash_m = 60e-6;
        assert!(c.check().is_ok());
        assert!(Contact::default().check().is_ok());
    }
}
