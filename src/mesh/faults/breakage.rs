//! A broken tooth: the paper's lost contact arc (Eq. 13 and its mirror, readings A6),
//! on any gear.

use super::{Effect, Gear, Keys, MeshContext, Rule, ToothFault, ToothRef};
use crate::gearset::StiffnessModel;

/// Tooth breakage of size p: the lost fraction of the tooth's contact arc, at its tip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Break {
    /// p in [0, 1].
    pub size: f64,
}

impl Break {
    pub(crate) fn from_keys(k: &mut Keys) -> Result<Self, String> {
        Ok(Self {
            size: k.number("size", None, 0.0, 1.0)?,
        })
    }
}

impl ToothFault for Break {
    fn kind(&self) -> &'static str {
        "break"
    }

    fn params(&self) -> String {
        format!("size={}", self.size)
    }

    fn is_noop(&self) -> bool {
        self.size == 0.0
    }

    fn unsupported(&self, _: StiffnessModel, _: ToothRef) -> Option<String> {
        None
    }

    /// The lost arc is at the tooth's tip: X > (1 − p)ε where the root is at X = 0 (the
    /// planet in the sun mesh, Eq. 13; the ring in the ring mesh), X < pε where it is at
    /// X = ε (the planet in the ring mesh, A6; the sun in the sun mesh). The same p holds
    /// in both of a planet's meshes (the paper's definition; a tip broken to one radius
    /// would give a slightly different p in each, fault-models §6.3).
    fn effect(&self, ctx: &MeshContext, at: ToothRef) -> Option<Effect> {
        let acts =
            matches!(at.gear, Gear::Planet(_)) || super::central_mesh(at.gear) == Some(ctx.kind);
        let e = ctx.contact_ratio;
        let p = self.size;
        acts.then(|| {
            let (from, to) = if ctx.root_at_start {
                ((1.0 - p) * e, f64::INFINITY)
            } else {
                (f64::NEG_INFINITY, p * e)
            };
            Effect {
                from,
                to,
                rule: Rule::Lost,
            }
        })
    }
}
