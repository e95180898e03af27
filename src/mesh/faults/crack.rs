//! A root crack (fault-models §6.1): effective sections above the crack mouth, energy
//! model only.

use super::{Effect, Gear, Keys, MeshContext, Rule, ToothFault, ToothRef};
use crate::gearset::StiffnessModel;

/// A straight crack from the mouth at the base circle into the tooth at `angle_deg` to
/// the centreline, `depth` = q/q_ref (1: its tip on the centreline).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crack {
    /// q/q_ref: 0 healthy, 1 the crack's tip on the tooth's centreline.
    pub depth: f64,
    /// ν_c, degrees (45 by default). With the depth given as a fraction of q_ref =
    /// x_m / sin ν_c the remaining section h_q = x_m (1 − depth) does not depend on the
    /// angle; it sets the crack's length q = depth · q_ref, which the drawings show.
    pub angle_deg: f64,
}

impl Crack {
    pub(crate) fn from_keys(k: &mut Keys) -> Result<Self, String> {
        Ok(Self {
            depth: k.number("depth", None, 0.0, 1.0)?,
            angle_deg: k.number("angle_deg", Some(45.0), 1.0, 90.0)?,
        })
    }
}

impl ToothFault for Crack {
    fn kind(&self) -> &'static str {
        "crack"
    }

    fn params(&self) -> String {
        format!("depth={},angle_deg={}", self.depth, self.angle_deg)
    }

    fn is_noop(&self) -> bool {
        self.depth == 0.0
    }

    fn unsupported(&self, model: StiffnessModel, at: ToothRef) -> Option<String> {
        if model == StiffnessModel::Paper {
            return Some(
                "a crack changes the tooth's sections, which the paper model (Eqs. 2-4, a parabola per pair) does not have: use the energy model (`--stiffness-model energy` with a [tooth] preset such as energy-demo)".into(),
            );
        }
        (at.gear == Gear::Ring).then(|| {
            "cracks on ring teeth are not modelled (fault-models §6.1 gives the rule for external teeth): allowed sun, planet1..planetN".into()
        })
    }

    /// The symmetric effective-section model weakens a planet tooth in both of its meshes
    /// (fault-models §5) and a sun tooth in its one mesh, over the whole engagement.
    fn effect(&self, ctx: &MeshContext, at: ToothRef) -> Option<Effect> {
        let acts =
            matches!(at.gear, Gear::Planet(_)) || super::central_mesh(at.gear) == Some(ctx.kind);
        acts.then_some(Effect {
            from: f64::NEG_INFINITY,
            to: f64::INFINITY,
            rule: Rule::Crack(self.depth),
        })
    }
}
