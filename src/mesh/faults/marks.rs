//! Where a fault is drawn: a polyline in its gear's own frame (the recorder and the
//! explorer draw it under that gear's transform).

use super::{Fault, FaultKind, Gear};
use crate::gearset::GearSet;
use crate::gearset::geometry::{GearShapes, central_tooth_angle_rad, planet_tooth_angle_rad};

/// A fault's drawing: the gear, the polyline (m, gear frame) and a label.
#[derive(Debug, Clone, PartialEq)]
pub struct FaultMark {
    /// The gear the faulted tooth is on.
    pub gear: Gear,
    /// The drawing's polyline, m, in the gear's own frame.
    pub points_m: Vec<[f64; 2]>,
    /// Its label (tooth and fault).
    pub label: String,
}

impl Fault {
    /// The drawing of this fault on `gs`: a break as its truncated tooth, a crack as a line
    /// from the root, a spall as a notch in the flank.
    pub fn mark(&self, gs: &GearSet) -> FaultMark {
        let shapes = GearShapes::of(gs);
        let (shape, centre) = match self.at.gear {
            Gear::Sun => (
                shapes.sun,
                central_tooth_angle_rad(gs.teeth.sun, self.at.tooth),
            ),
            Gear::Ring => (
                shapes.ring,
                central_tooth_angle_rad(gs.teeth.ring, self.at.tooth),
            ),
            Gear::Planet(p) => (shapes.planet, planet_tooth_angle_rad(gs, p, self.at.tooth)),
        };
        let points_m = match self.kind {
            FaultKind::Break(b) => shape.tooth(centre, b.size),
            FaultKind::Crack(c) => shape.crack_line(centre, c.depth, c.angle_deg.to_radians()),
            FaultKind::Spall(s) => {
                shape.spall_notch(centre, s.start, s.start + s.length, s.depth_mm * 1e-3)
            }
        };
        FaultMark {
            gear: self.at.gear,
            points_m,
            label: self.spec(),
        }
    }
}
