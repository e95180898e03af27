//! Tooth friction's direction and moment arms as functions of each mesh's contact
//! position γ, tabulated once per run ([`crate::gearset::Friction`]; ARCHITECTURE.md,
//! "Excitations and split steps"). Formulation of Vaishya & Singh (J. Sound Vib. 248:671,
//! 2001) and He, Gunda & Singh (J. Sound Vib. 301:927, 2007), realism notes §2.1: each
//! pair i in contact carries the normal load N_i = F k_i/k (its share of the mesh force
//! F: every pair of a mesh has the same deflection) and the Coulomb force μ λ_i N_i,
//! perpendicular to the line of action at the contact point, whose moment about each
//! gear's centre is μ λ_i N_i times that gear's arm: the distance along the line of
//! action from the gear's base-circle tangent point to the contact.
//!
//! The kinematics (derived in the carrier frame, where the sliding velocity is the same
//! as in any frame): a pair at contact position X (pitches from the start of its contact)
//! is σ p_b (X − X_pitch) from the pitch point along the line of action, p_b the base
//! pitch, σ the flank sign; so
//! - sun mesh: sun arm r_bs tan α + σ p_b (X − X_pitch), planet arm r_bp tan α − σ p_b
//!   (X − X_pitch) (together the tangent points' distance); the sun slides against the
//!   planet with the sign of −(X − X_pitch) in the model's running direction (γ rising);
//! - ring mesh: planet arm r_bp tan α + σ p_b (X − X_pitch), ring arm that plus the
//!   tangent points' distance r_c sin α (the ring's arm, notes §2.1), sliding with the
//!   sign of +(X − X_pitch).
//!
//! The sign is regularised as tanh((X − X_pitch)/w) (the key `friction_smoothing_pitch`),
//! and follows the model's running direction: a reversal of the planets' spin is not
//! modelled. Each mesh's friction is then μ F times three numbers of γ:
//! S = Σ (k_i/k) λ_i (the net direction of the translations' force), and the net arms
//! C = σ_c Σ (k_i/k) λ_i a_c,i and P = σ Σ (k_i/k) λ_i a_p,i of the central gear and the
//! planet (σ_c = σ for the sun, −σ for the ring), μ and the signs folded in; the dynamic
//! model spreads them on the coordinates (`dynamics::Model::friction_vectors`).

use super::MeshKind;
use super::model::{MeshModel, contact_gamma};
use super::periodic::{self, LineMemos, PeriodicTable, Positions};
use crate::gearset::GearSet;

/// What the step's friction lookup keeps between steps for M meshes ([`LineMemos`] of
/// the three numbers S, C, P).
pub type FrictionMemos<const M: usize> = LineMemos<M, 3>;

/// The three numbers of one mesh, tabulated over the period of its pattern of pairs: one
/// pitch for a healthy mesh, lcm(z_c, z_p) pitches where a fault changes some pair's share.
#[derive(Debug, Clone, PartialEq)]
struct MeshFriction {
    table: PeriodicTable<3>,
}

/// Every mesh's friction numbers, in the 2N order (sun–planet 1..N, then ring–planet).
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionTables {
    planet_teeth: f64,
    meshes: Vec<MeshFriction>,
    offsets_pitch: Vec<f64>,
}

/// One pair's kinematics in a mesh: the pitch point's position and the arms' rates.
#[derive(Debug, Clone, Copy)]
struct PairKinematics {
    /// X_pitch, pitches.
    pitch_point: f64,
    /// w, pitches.
    smoothing: f64,
    /// Sign of the central gear's sliding against the planet per sign of X − X_pitch.
    slide_sign: f64,
    /// The central gear's and the planet's arms at the pitch point, m.
    arms_at_pitch_m: (f64, f64),
    /// The central gear's and the planet's arms' change per pitch of X, m (± σ p_b).
    arm_rates_m: (f64, f64),
    /// The signs σ_c and σ that fold the arms into C and P.
    fold: (f64, f64),
}

impl PairKinematics {
    fn new(gs: &GearSet, model: &MeshModel, kind: MeshKind) -> Self {
        let f = gs.friction;
        let (sigma, alpha) = (gs.flank_sign, gs.pressure_angle_rad);
        let tan_a = alpha.tan();
        let base_pitch_m =
            std::f64::consts::TAU * gs.planet_base_radius_m / f64::from(gs.teeth.planet);
        let planet_arm = gs.planet_base_radius_m * tan_a;
        let pitch_point = f.pitch_point_pitch.unwrap_or_else(|| match &model.energy {
            Some(st) => {
                let path = match kind {
                    MeshKind::Sun => &st.sun_path,
                    MeshKind::Ring => &st.ring_path,
                };
                // `EnergyStage::rolls`: the first gear's roll is s_E − X p_b.
                let first_roll = match kind {
                    MeshKind::Sun => gs.sun_base_radius_m * tan_a,
                    MeshKind::Ring => planet_arm,
                };
                (path.end_m - first_roll) / path.base_pitch_m
            }
            None => model.curve(kind).contact_ratio() / 2.0,
        });
        match kind {
            MeshKind::Sun => Self {
                pitch_point,
                smoothing: f.smoothing_pitch,
                slide_sign: -1.0,
                arms_at_pitch_m: (gs.sun_base_radius_m * tan_a, planet_arm),
                arm_rates_m: (sigma * base_pitch_m, -sigma * base_pitch_m),
                fold: (sigma, sigma),
            },
            MeshKind::Ring => Self {
                pitch_point,
                smoothing: f.smoothing_pitch,
                slide_sign: 1.0,
                arms_at_pitch_m: (planet_arm + gs.carrier_radius_m * alpha.sin(), planet_arm),
                arm_rates_m: (sigma * base_pitch_m, sigma * base_pitch_m),
                fold: (-sigma, sigma),
            },
        }
    }

    /// (λ, the central gear's arm, the planet's arm) of a pair at contact position `x`.
    fn at(&self, x: f64) -> (f64, f64, f64) {
        let d = x - self.pitch_point;
        let lambda = self.slide_sign * (d / self.smoothing).tanh();
        let ((c, p), (rc, rp)) = (self.arms_at_pitch_m, self.arm_rates_m);
        (lambda, c + rc * d, p + rp * d)
    }
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 { a } else { gcd(b, a % b) }
}

impl FrictionTables {
    /// The friction numbers of `gs` on `model` (its pair curves, faults and phasing), or
    /// None where μ = 0.
    pub fn new(gs: &GearSet, model: &MeshModel) -> Option<Self> {
        if !gs.friction.is_on() {
            return None;
        }
        let mu = gs.friction.coeff;
        let zp = gs.teeth.planet;
        let mut meshes = Vec::new();
        let mut offsets_pitch = Vec::new();
        for kind in [MeshKind::Sun, MeshKind::Ring] {
            let kin = PairKinematics::new(gs, model, kind);
            let zc = match kind {
                MeshKind::Sun => gs.teeth.sun,
                MeshKind::Ring => gs.teeth.ring,
            };
            for p in 0..gs.planet_count() {
                let offset = match kind {
                    MeshKind::Sun => model.phasing().sun_offset_pitch[p],
                    MeshKind::Ring => model.phasing().ring_offset_pitch[p],
                };
                let period = if model.is_faulted(kind, p) {
                    zc / gcd(zc, zp) * zp
                } else {
                    1
                };
                let numbers = |gamma: f64| -> [f64; 3] {
                    let spin = -std::f64::consts::TAU * (gamma - offset) / f64::from(zp);
                    let pairs = model.contacts(kind, p, spin);
                    let k: f64 = pairs.iter().map(|c| c.stiffness_n_per_m).sum();
                    if k <= 0.0 {
                        return [0.0; 3];
                    }
                    let mut out = [0.0; 3];
                    for c in &pairs {
                        let w = c.stiffness_n_per_m / k;
                        let (lambda, arm_c, arm_p) = kin.at(c.position);
                        out[0] += w * lambda;
                        out[1] += w * lambda * arm_c;
                        out[2] += w * lambda * arm_p;
                    }
                    [
                        mu * out[0],
                        mu * kin.fold.0 * out[1],
                        mu * kin.fold.1 * out[2],
                    ]
                };
                meshes.push(MeshFriction {
                    table: PeriodicTable::new(period, numbers),
                });
                offsets_pitch.push(offset);
            }
        }
        Some(Self {
            planet_teeth: f64::from(zp),
            meshes,
            offsets_pitch,
        })
    }

    /// Takes the meshes' phase offsets, pitches: the sun meshes', then the ring meshes'
    /// (the Floquet analysis shifts them; the tables are functions of γ, unchanged).
    pub(super) fn set_offsets(&mut self, (sun, ring): (&[f64], &[f64])) {
        for (dst, &o) in self.offsets_pitch.iter_mut().zip(sun.iter().chain(ring)) {
            *dst = o;
        }
    }

    /// The lookup's planet teeth and mesh offsets (pitches).
    pub(super) fn lookup(&self) -> (f64, &[f64]) {
        (self.planet_teeth, &self.offsets_pitch)
    }

    /// The lines of mesh j's three numbers at sample number `b`.
    pub(super) fn line(&self, j: usize, b: f64) -> [(f64, f64); 3] {
        self.meshes[j].table.line(b)
    }

    /// S, C and P of every mesh (`out[0]`, `[1]`, `[2]`; C and P in m) at the planet
    /// spins `mesh_spin_rad` (as the stiffness lanes take them), with each mesh's lines
    /// kept in `memos` ([`Self::at`]'s values, the same bits).
    #[inline(always)]
    pub fn lanes<const M: usize>(
        &self,
        at: Positions<'_, M>,
        memos: &mut FrictionMemos<M>,
        out: &mut [[f64; M]; 3],
    ) {
        periodic::lanes(self.lookup(), at, memos, |j, b| self.line(j, b), out);
    }

    /// (S, C, P) of mesh (`kind`, `planet`) at planet spin `planet_spin_rad`.
    pub fn at(&self, kind: MeshKind, planet: usize, planet_spin_rad: f64) -> [f64; 3] {
        let j = usize::from(kind == MeshKind::Ring) * (self.meshes.len() / 2) + planet;
        let gamma = contact_gamma(self.planet_teeth, self.offsets_pitch[j], planet_spin_rad);
        periodic::at(gamma, |b| self.line(j, b))
    }
}
