//! Modal analysis at mean mesh stiffness (Table 2; readings §5, A17).

use nalgebra::{DMatrix, SymmetricEigen};
use serde::Serialize;

use super::model::{self, Model};
use crate::gearset::{GearSet, MassMatrixVariant};
use crate::mesh::MeshKind;

/// How a mode moves the central members.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ModeClass {
    /// Central members rotate and do not translate.
    Rotational,
    /// Central members translate and do not rotate (these come in degenerate pairs).
    Translational,
    /// Central members stay still; only planets move (N > 3).
    Planet,
}

/// Natural frequencies, ascending within each class.
#[derive(Debug, Clone, Serialize)]
pub struct ModalResult {
    /// Rotational modes, Hz (the rigid mode is the first, 0 Hz).
    pub rotational_hz: Vec<f64>,
    /// Translational modes, Hz, each degenerate pair listed once.
    pub translational_hz: Vec<f64>,
    /// Planet modes, Hz.
    pub planet_hz: Vec<f64>,
    /// J_lss = φᵀMφ of the rigid mode (θ_c = 1), kg m².
    pub rigid_inertia_kg_m2: f64,
    /// Every eigenvalue as a frequency with its class, Hz, ascending (pairs repeated).
    pub all: Vec<(f64, ModeClass)>,
}

/// Errors of the eigen-analysis.
#[derive(Debug, thiserror::Error)]
pub enum ModalError {
    /// The mass matrix has a non-positive eigenvalue.
    #[error("the mass matrix is not positive definite")]
    MassNotPositiveDefinite,
}

/// Natural frequencies of `gs` at mean mesh stiffness, at carrier angle
/// `carrier_angle_rad` (the result does not depend on it).
pub fn natural_frequencies(
    gs: &GearSet,
    variant: MassMatrixVariant,
    carrier_angle_rad: f64,
) -> Result<ModalResult, ModalError> {
    let model = Model::new(gs, variant);
    let n = gs.planet_count();
    // The paper model's mean is the preset's k_mean; the energy model's its table mean.
    let mesh = crate::mesh::MeshModel::healthy(gs);
    let mut mesh_k = vec![mesh.mean_stiffness_n_per_m(MeshKind::Sun); n];
    mesh_k.extend(std::iter::repeat_n(
        mesh.mean_stiffness_n_per_m(MeshKind::Ring),
        n,
    ));
    let k = model.stiffness_fixed_frame(&mesh_k, carrier_angle_rad);
    let (freqs, shapes) = generalized_eigen(&k, &model.mass)?;

    let mut all = Vec::with_capacity(freqs.len());
    for (j, &f) in freqs.iter().enumerate() {
        all.push((
            f,
            classify(
                &model,
                &shapes.column(j).iter().copied().collect::<Vec<_>>(),
            ),
        ));
    }
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    let pick = |class: ModeClass| -> Vec<f64> {
        let mut out: Vec<f64> = Vec::new();
        for &(f, c) in &all {
            if c != class {
                continue;
            }
            // A degenerate pair is listed once.
            let repeated = class == ModeClass::Translational
                && out
                    .last()
                    .is_some_and(|&last| (f - last).abs() <= 1e-6 * f.max(1.0));
            if !repeated {
                out.push(f);
            }
        }
        out
    };
    Ok(ModalResult {
        rotational_hz: pick(ModeClass::Rotational),
        translational_hz: pick(ModeClass::Translational),
        planet_hz: pick(ModeClass::Planet),
        rigid_inertia_kg_m2: model.rigid_inertia_kg_m2(gs),
        all,
    })
}

/// Solves K φ = ω² M φ; returns frequencies (Hz, negative round-off clamped to 0) and
/// M-orthonormal mode shapes (columns).
#[allow(clippy::type_complexity)]
fn generalized_eigen(
    k: &DMatrix<f64>,
    m: &DMatrix<f64>,
) -> Result<(Vec<f64>, DMatrix<f64>), ModalError> {
    let chol = m
        .clone()
        .cholesky()
        .ok_or(ModalError::MassNotPositiveDefinite)?;
    let l = chol.l();
    let l_inv = l
        .clone()
        .try_inverse()
        .ok_or(ModalError::MassNotPositiveDefinite)?;
    let a = &l_inv * k * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = SymmetricEigen::new(a);
    // Round-off leaves the rigid mode at ±1e-16 of the largest eigenvalue: snap it to 0.
    let lam_max = eig.eigenvalues.iter().fold(0.0_f64, |m, &l| m.max(l.abs()));
    let freqs = eig
        .eigenvalues
        .iter()
        .map(|&lam| {
            if lam.abs() <= 1e-12 * lam_max {
                0.0
            } else {
                lam.max(0.0).sqrt() / std::f64::consts::TAU
            }
        })
        .collect();
    let shapes = l_inv.transpose() * eig.eigenvectors;
    Ok((freqs, shapes))
}

/// Classifies a mode by the kinetic-energy shares of the central members' translations
/// and rotations.
fn classify(model: &Model, phi: &[f64]) -> ModeClass {
    let m = &model.mass;
    let energy = |idx: &[usize]| -> f64 { idx.iter().map(|&i| m[(i, i)] * phi[i] * phi[i]).sum() };
    let total: f64 = (0..model.dof).map(|i| m[(i, i)] * phi[i] * phi[i]).sum();
    let trans = energy(&[
        model::CARRIER,
        model::CARRIER + 1,
        model::RING,
        model::RING + 1,
        model::SUN,
        model::SUN + 1,
    ]);
    let rot = energy(&[model::CARRIER + 2, model::RING + 2, model::SUN + 2]);
    let tol = 1e-8 * total;
    if trans <= tol && rot <= tol {
        ModeClass::Planet
    } else if trans <= tol {
        ModeClass::Rotational
    } else if rot <= tol {
        ModeClass::Translational
    } else if trans < rot {
        // Mixed shapes arise only for unequally spaced planets; report by dominance.
        ModeClass::Rotational
    } else {
        ModeClass::Translational
    }
}
