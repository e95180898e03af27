//! Time-varying mesh stiffness: the paper's parabola per tooth pair (Eqs. 2–14,
//! readings §6–7) or the energy method from tooth geometry (docs/guide/src/fault-models.md), tooth
//! numbering of every gear, sun/ring phasing and tooth faults on any tooth.
//!
//! The contact position X of a mesh is measured in angular pitches: a tooth pair is in
//! contact for 0 ≤ X ≤ e (e the contact ratio). For planet n both meshes are driven by
//! the planet's spin relative to the carrier, γ = −φ_n / (2π/z_p) plus a phase offset.

pub mod energy;
pub mod excitation;
mod fault_curves;
pub mod faults;
mod friction;
mod lanes;
mod model;
mod pair;
mod periodic;
mod phasing;
mod realism;

pub use excitation::{Excitation, ExcitationMemos};
pub use faults::{Fault, FaultError, FaultKind, Gear, ToothRef};
pub use friction::{FrictionMemos, FrictionTables};
pub use model::{MeshMemos, MeshModel, ToothMemo};
pub use pair::{PairCurve, PairStiffness, PairTable};
pub use periodic::{LineMemos, Positions, SAMPLES_PER_PITCH};
pub use phasing::MeshPhasing;
pub use realism::RealismMemos;

/// Which central gear a mesh is with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshKind {
    /// External mesh, sun–planet: the planet is the active gear (contact starts at its root).
    Sun,
    /// Internal mesh, ring–planet: the planet is passive in the carrier frame (contact
    /// starts at its tip).
    Ring,
}

/// The stiffness of a whole mesh (all pairs in contact) at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshState {
    /// k_m, N/m.
    pub stiffness_n_per_m: f64,
    /// n_mesh: tooth pairs geometrically in contact (a broken pair still counts).
    pub pairs_in_contact: u8,
    /// Contact position X of the newest pair, pitches in [0, 1).
    pub contact_position: f64,
    /// Planet tooth number (1-based) of the newest pair.
    pub newest_tooth: u32,
}

/// One tooth pair in contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairContact {
    /// Planet tooth number, 1-based (0 where teeth are not numbered).
    pub planet_tooth: u32,
    /// Tooth number of the sun or ring in this pair, 1-based (0 where not numbered).
    pub central_tooth: u32,
    /// Contact position along the path of contact, pitches in [0, ε].
    pub position: f64,
    /// This pair's stiffness, N/m (0 for the lost part of a broken tooth).
    pub stiffness_n_per_m: f64,
}
