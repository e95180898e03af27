//! What the faults make of the pairs that hold their teeth, as the step evaluates them.

use super::pair::PairTable;

/// What a fault makes of the pair holding its tooth, as the step evaluates it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FaultCurve {
    pub(crate) from: f64,
    pub(crate) to: f64,
    pub(crate) inside: Inside,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Inside {
    Zero,
    Factor(f64),
    Table(PairTable),
}

impl FaultCurve {
    /// Out of line, like [`MeshFaults::pair`]: [`MeshFaults::eval`] is inlined into the
    /// step's faulted sum for its healthy-pair arm, and the faulted arms stay calls (inlined
    /// too, they cost 17 instructions a step more on yang2017 and 34 on energy-demo with two
    /// faults, callgrind).
    #[inline(never)]
    fn at(&self, x: f64, healthy: f64) -> f64 {
        if self.from < x && x < self.to {
            match &self.inside {
                Inside::Zero => 0.0,
                Inside::Factor(f) => healthy * f,
                Inside::Table(t) => t.at(x),
            }
        } else {
            healthy
        }
    }
}

/// A pair with no faulted tooth.
pub(crate) const SLOT_HEALTHY: u8 = 255;
/// A pair whose two teeth are both faulted (or beyond the slots): evaluated by search.
pub(crate) const SLOT_BOTH: u8 = 254;
/// Slots from here on are central-gear faults (planet faults below it).
pub(crate) const SLOT_CENTRAL: u8 = 100;

/// The faulted teeth of one mesh: planet teeth and central-gear teeth with their curves.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct MeshFaults {
    pub(crate) planet: Vec<(u32, FaultCurve)>,
    pub(crate) central: Vec<(u32, FaultCurve)>,
}

impl MeshFaults {
    pub(crate) fn is_empty(&self) -> bool {
        self.planet.is_empty() && self.central.is_empty()
    }

    /// Which curve a pair of these teeth uses: [`SLOT_HEALTHY`], an index into `planet`
    /// (below `SLOT_CENTRAL`), `SLOT_CENTRAL` + an index into `central`, or [`SLOT_BOTH`].
    pub(crate) fn slot(&self, planet_tooth: u32, central_tooth: u32) -> u8 {
        let a = self.planet.iter().position(|f| f.0 == planet_tooth);
        let b = self.central.iter().position(|f| f.0 == central_tooth);
        let central_slots = usize::from(SLOT_BOTH - SLOT_CENTRAL);
        match (a, b) {
            (None, None) => SLOT_HEALTHY,
            (Some(i), None) if i < usize::from(SLOT_CENTRAL) => i as u8,
            (None, Some(i)) if i < central_slots => SLOT_CENTRAL + i as u8,
            // Both teeth faulted, or more faulted teeth than slots: the general search.
            _ => SLOT_BOTH,
        }
    }

    /// The stiffness of a pair in `slot` (see [`Self::slot`]); the teeth are needed only
    /// for [`SLOT_BOTH`]. Inlined into the step's faulted sum, so that a healthy pair
    /// (most pairs of a faulted mesh) is answered without a call.
    #[inline(always)]
    pub(crate) fn eval(
        &self,
        slot: u8,
        x: f64,
        healthy: f64,
        planet_tooth: u32,
        central_tooth: u32,
    ) -> f64 {
        match slot {
            SLOT_HEALTHY => healthy,
            SLOT_BOTH => self.pair(x, planet_tooth, central_tooth, healthy),
            i if i < SLOT_CENTRAL => self.planet[usize::from(i)].1.at(x, healthy),
            i => self.central[usize::from(i - SLOT_CENTRAL)].1.at(x, healthy),
        }
    }

    /// The pair's stiffness with the faults of its two teeth. Two faulted teeth in one
    /// pair add their compliance changes: 1/k = 1/k_a + 1/k_b − 1/k_0.
    /// Out of line (see [`FaultCurve::at`]).
    #[inline(never)]
    pub(crate) fn pair(&self, x: f64, planet_tooth: u32, central_tooth: u32, healthy: f64) -> f64 {
        let a = self.planet.iter().find(|f| f.0 == planet_tooth);
        let b = self.central.iter().find(|f| f.0 == central_tooth);
        match (a, b) {
            (None, None) => healthy,
            (Some(a), None) => a.1.at(x, healthy),
            (None, Some(b)) => b.1.at(x, healthy),
            (Some(a), Some(b)) => {
                let (ka, kb) = (a.1.at(x, healthy), b.1.at(x, healthy));
                if ka == 0.0 || kb == 0.0 || healthy == 0.0 {
                    0.0
                } else {
                    1.0 / (1.0 / ka + 1.0 / kb - 1.0 / healthy)
                }
            }
        }
    }
}
