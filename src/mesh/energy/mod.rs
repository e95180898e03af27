//! Mesh stiffness from tooth geometry by the potential-energy method (issue 10,
//! `docs/guide/src/fault-models.md` §1–4, convention P): the single-pair stiffness of the
//! sun–planet (external) and planet–ring (internal) meshes over their paths of contact,
//! tabulated for the stepper.
//!
//! 1/k_pair = 1/k_h + Σ_teeth (1/k_b + 1/k_s + 1/k_a + 1/k_f) (§4.1), each tooth at its own
//! contact point; the ring's foundation compliance is the preset's constant (0: rigid rim,
//! §3.3). Contact position X (pitches) follows the paper model's direction (readings
//! A6): in the sun mesh X = 0 is at the planet's root, in the ring mesh at its tip.

mod compliance;
mod foundation;
mod profile;

pub use compliance::{CrackSection, ExternalBeam, InternalBeam, Material};
pub use foundation::Foundation;
pub use profile::{ExternalProfile, InternalProfile};

use super::MeshKind;
use super::pair::PairTable;
use crate::gearset::{ActivePath, GearSet, ToothParams};

/// Table intervals over a pair's contact (linear interpolation between them; the pair
/// curve is smooth, so 512 intervals interpolate it to ~1e-5).
pub const TABLE_INTERVALS: usize = 512;

/// One external gear's tooth: beam, foundation and profile.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalTooth {
    /// The tooth as a cantilever beam (bending, shear, axial).
    pub beam: ExternalBeam,
    /// The gear body under it (Sainsot's fillet-foundation term).
    pub foundation: Foundation,
}

impl ExternalTooth {
    /// Tooth compliance at roll length `roll_m` with `beam` in place of the healthy one
    /// (a crack) and the beam's load on `width_factor` of the face width, m/N.
    fn compliance(&self, beam: Option<&ExternalBeam>, roll_m: f64, width_factor: f64) -> f64 {
        let beam = beam.unwrap_or(&self.beam);
        let a = beam.profile.force_angle(roll_m);
        beam.compliance(a) / width_factor + self.foundation.compliance(a)
    }
}

/// How a tooth pair departs from healthy (faults in the energy model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairMods<'a> {
    /// The planet tooth's beam (cracked), if not the healthy one.
    pub planet: Option<&'a ExternalBeam>,
    /// The sun tooth's beam (cracked), sun mesh only.
    pub sun: Option<&'a ExternalBeam>,
    /// The share of the face width that carries load (1 − w/L inside a spall, §6.2): it
    /// divides the Hertz and beam compliances of both teeth, not the foundations.
    pub width_factor: f64,
}

impl Default for PairMods<'_> {
    fn default() -> Self {
        Self {
            planet: None,
            sun: None,
            width_factor: 1.0,
        }
    }
}

/// The energy-method model of one stage.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyStage {
    /// The tooth geometry and material of the preset's `[tooth]`.
    pub tooth: ToothParams,
    /// Linearised Hertz compliance of a pair, m/N.
    pub hertz_m_per_n: f64,
    /// A sun tooth.
    pub sun: ExternalTooth,
    /// A planet tooth.
    pub planet: ExternalTooth,
    /// A ring tooth (its rim rigid, fault-models §3.3).
    pub ring: InternalBeam,
    /// The sun–planet mesh's active path of contact.
    pub sun_path: ActivePath,
    /// The ring–planet mesh's active path of contact.
    pub ring_path: ActivePath,
    mat: Material,
}

impl EnergyStage {
    /// The model of `gs`, if it has a `[tooth]` table.
    pub fn new(gs: &GearSet) -> Option<Self> {
        let t = gs.tooth?;
        let a0 = gs.pressure_angle_rad;
        let z = gs.teeth;
        let mat = Material::of(&t);
        let external = |zz: u32, bore: f64| ExternalTooth {
            beam: ExternalBeam::new(ExternalProfile::new(&t, zz, a0), mat, None),
            foundation: Foundation::new(&t, zz, a0, bore),
        };
        let (cs, cp, cr) = (
            t.circles(z.sun, false, a0),
            t.circles(z.planet, false, a0),
            t.circles(z.ring, true, a0),
        );
        Some(Self {
            tooth: t,
            hertz_m_per_n: Material::hertz_compliance_m_per_n(&t),
            sun: external(z.sun, t.sun_bore_radius_m),
            planet: external(z.planet, t.planet_bore_radius_m),
            ring: InternalBeam::new(InternalProfile::new(&t, z.ring, a0), mat),
            sun_path: t.external_path(&cs, &cp, a0),
            ring_path: t.internal_path(&cp, &cr, a0),
            mat,
        })
    }

    /// Contact ratio of a mesh.
    pub fn contact_ratio(&self, kind: MeshKind) -> f64 {
        self.path(kind).contact_ratio()
    }

    fn path(&self, kind: MeshKind) -> &ActivePath {
        match kind {
            MeshKind::Sun => &self.sun_path,
            MeshKind::Ring => &self.ring_path,
        }
    }

    /// Roll lengths (planet, central gear) of a contact at position `x_pitch`, m.
    pub fn rolls(&self, kind: MeshKind, x_pitch: f64) -> (f64, f64) {
        let p = self.path(kind);
        match kind {
            // s from the sun's tangent point; X = 0 at s_E (the planet's root).
            MeshKind::Sun => {
                let s = p.end_m - x_pitch * p.base_pitch_m;
                (p.tangent_distance_m - s, s)
            }
            // s from the planet's tangent point; X = 0 at s_E (the planet's tip).
            MeshKind::Ring => {
                let s = p.end_m - x_pitch * p.base_pitch_m;
                (s, s + p.tangent_distance_m)
            }
        }
    }

    /// Single-pair stiffness at contact position `x_pitch` in [0, ε], N/m.
    pub fn pair_stiffness(&self, kind: MeshKind, x_pitch: f64, mods: &PairMods) -> f64 {
        let w = mods.width_factor;
        if w <= 0.0 {
            return 0.0;
        }
        let (sp, sc) = self.rolls(kind, x_pitch);
        let planet = self.planet.compliance(mods.planet, sp, w);
        let central = match kind {
            MeshKind::Sun => self.sun.compliance(mods.sun, sc, w),
            MeshKind::Ring => {
                self.ring.compliance(self.ring.profile.force_angle(sc)) / w
                    + self.tooth.ring_foundation_compliance_m_per_n
            }
        };
        1.0 / (self.hertz_m_per_n / w + planet + central)
    }

    /// The pair stiffness tabulated over [0, ε] (`TABLE_INTERVALS` intervals).
    pub fn table(&self, kind: MeshKind, mods: &PairMods) -> PairTable {
        let e = self.contact_ratio(kind);
        let values = (0..=TABLE_INTERVALS)
            .map(|i| self.pair_stiffness(kind, e * i as f64 / TABLE_INTERVALS as f64, mods))
            .collect();
        PairTable::new(e, values)
    }

    /// A planet or sun tooth with a root crack of `depth_fraction` of q_ref (§6.1: mouth
    /// at the base circle, h_q = x_m (1 − q/q_ref)). Returns the beam and the crack's
    /// mouth (y_m, x_m), m.
    pub fn cracked(&self, sun: bool, depth_fraction: f64) -> (ExternalBeam, (f64, f64)) {
        let healthy = if sun {
            &self.sun.beam
        } else {
            &self.planet.beam
        };
        let mouth = ExternalBeam::crack_mouth(&healthy.profile);
        let beam = ExternalBeam::new(
            healthy.profile,
            self.mat,
            Some(CrackSection {
                mouth_y_m: mouth.0,
                remaining_half_thickness_m: mouth.1 * (1.0 - depth_fraction),
            }),
        );
        (beam, mouth)
    }

    /// Warnings about the model's validity for this stage (Sainsot's fit extrapolated).
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        for (name, t) in [("sun", &self.sun), ("planet", &self.planet)] {
            let out = t.foundation.out_of_band();
            if !out.is_empty() {
                w.push(format!(
                    "{name} fillet-foundation coefficients extrapolate Sainsot's fit: {} (fault-models §2.4)",
                    out.join(", ")
                ));
            }
        }
        w
    }
}
