//! A flank spall (fault-models §6.2): the pair loses the spall's share of the face width
//! while the contact crosses it.

use super::{Effect, Gear, Keys, MeshContext, Rule, ToothFault, ToothRef};
use crate::gearset::StiffnessModel;
use crate::mesh::MeshKind;

/// Which of a planet tooth's flanks the spall is on (its sun or its ring mesh; a sun or
/// ring tooth has one loaded flank).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flank {
    /// The flank that meets the sun.
    Sun,
    /// The flank that meets the ring.
    Ring,
}

/// A rectangular spall over `start..start + length` of the flank's active profile
/// (fractions from the root) and `width` of the face width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spall {
    /// Where it starts on the active profile, a fraction from the root.
    pub start: f64,
    /// Its length along the active profile, a fraction of it.
    pub length: f64,
    /// Its width, a fraction of the face width.
    pub width: f64,
    /// Depth, mm: drawn, but it does not change the stiffness as long as it exceeds the
    /// elastic approach (µm), fault-models §6.2.
    pub depth_mm: f64,
    /// Which of a planet tooth's flanks it is on.
    pub flank: Flank,
}

impl Spall {
    pub(crate) fn from_keys(k: &mut Keys, gear: Gear) -> Result<Self, String> {
        let start = k.number("start", None, 0.0, 1.0)?;
        let length = k.number("length", None, 0.0, 1.0)?;
        if start + length > 1.0 + 1e-12 {
            return Err(format!(
                "start + length = {} exceeds 1 (the flank's active profile)",
                start + length
            ));
        }
        let width = k.number("width", None, 0.0, 1.0)?;
        let depth_mm = k.number("depth_mm", Some(0.1), 1e-3, 10.0)?;
        let flank = match gear {
            Gear::Planet(_) => match k.word("flank", "sun", &["sun", "ring"])? {
                "ring" => Flank::Ring,
                _ => Flank::Sun,
            },
            // A central gear has one loaded flank, the one in its mesh.
            Gear::Sun => {
                k.word("flank", "sun", &["sun"])?;
                Flank::Sun
            }
            Gear::Ring => {
                k.word("flank", "ring", &["ring"])?;
                Flank::Ring
            }
        };
        Ok(Self {
            start,
            length,
            width,
            depth_mm,
            flank,
        })
    }
}

impl ToothFault for Spall {
    fn kind(&self) -> &'static str {
        "spall"
    }

    fn params(&self) -> String {
        let flank = match self.flank {
            Flank::Sun => ",flank=sun",
            Flank::Ring => ",flank=ring",
        };
        format!(
            "start={},length={},width={},depth_mm={}{flank}",
            self.start, self.length, self.width, self.depth_mm
        )
    }

    fn is_noop(&self) -> bool {
        self.width == 0.0 || self.length == 0.0
    }

    fn unsupported(&self, _: StiffnessModel, _: ToothRef) -> Option<String> {
        None
    }

    /// Inside the spall the pair keeps 1 − w of its face width: in the energy model on
    /// the Hertz and beam terms of both teeth (§6.2's default rule), in the paper model on
    /// the whole pair (variant (i): k × (1 − w), the exact scaling when every term
    /// scales with 1/L). A full-width spall loses the contact.
    fn effect(&self, ctx: &MeshContext, _: ToothRef) -> Option<Effect> {
        let mesh = match self.flank {
            Flank::Sun => MeshKind::Sun,
            Flank::Ring => MeshKind::Ring,
        };
        (mesh == ctx.kind).then(|| {
            let (from, to) = ctx.flank_interval(self.start, self.start + self.length);
            Effect {
                from,
                to,
                rule: if self.width >= 1.0 {
                    Rule::Lost
                } else {
                    Rule::FaceWidth(1.0 - self.width)
                },
            }
        })
    }
}
