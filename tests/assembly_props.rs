//! Invariants of the assembled matrices (property tests).

use gearscope::dynamics::Model;
use gearscope::gearset::{GearSet, MassMatrixVariant};
use nalgebra::{DMatrix, SymmetricEigen};
use proptest::prelude::*;

fn min_eigen_relative(k: &DMatrix<f64>) -> f64 {
    let eig = SymmetricEigen::new(k.clone());
    let max = eig.eigenvalues.iter().fold(0.0_f64, |m, &l| m.max(l.abs()));
    eig.eigenvalues.iter().fold(f64::MAX, |m, &l| m.min(l)) / max
}

proptest! {
    /// K(q) is symmetric and positive semi-definite for any carrier angle and any
    /// non-negative mesh stiffnesses; −1e-12 relative allows the round-off of the
    /// eigen-solver on the rigid mode.
    #[test]
    fn stiffness_is_symmetric_psd(
        angle in -1000.0f64..1000.0,
        k in prop::collection::vec(0.0f64..8e8, 6),
        sign in prop::bool::ANY,
    ) {
        let mut gs = GearSet::load("yang2017").unwrap();
        gs.flank_sign = if sign { 1.0 } else { -1.0 };
        let model = Model::new(&gs, gs.mass_matrix);
        let kmat = model.stiffness_fixed_frame(&k, angle);
        let asym = (&kmat - kmat.transpose()).norm() / kmat.norm();
        prop_assert!(asym < 1e-14, "asymmetry {}", asym);
        prop_assert!(min_eigen_relative(&kmat) > -1e-12);
    }

    /// Both mass matrices are symmetric positive definite for any planet count.
    #[test]
    fn mass_is_symmetric_positive_definite(n in 3usize..8, consistent in prop::bool::ANY) {
        let text = gearscope::gearset::BUILTIN[0].1.replace("count = 3", &format!("count = {n}"));
        let gs = GearSet::from_toml(&text, "test").unwrap();
        let variant = if consistent { MassMatrixVariant::Consistent } else { MassMatrixVariant::Diagonal };
        let m = Model::new(&gs, variant).mass;
        prop_assert_eq!(m.nrows(), 3 * (n + 3));
        prop_assert!((&m - m.transpose()).norm() == 0.0);
        prop_assert!(m.clone().cholesky().is_some());
    }
}

/// With N = 4 planets the modal analysis finds planet modes (central members at rest).
#[test]
fn four_planets_have_planet_modes() {
    let text = gearscope::gearset::BUILTIN[0]
        .1
        .replace("count = 3", "count = 4");
    let gs = GearSet::from_toml(&text, "test").unwrap();
    let r = gearscope::dynamics::natural_frequencies(&gs, gs.mass_matrix, 0.0).unwrap();
    // 21 DOF: 6 rotational + 2 × 6 translational + 3 planet modes (N − 3 = 1 per planet DOF type).
    let total = r.rotational_hz.len() + 2 * r.translational_hz.len() + r.planet_hz.len();
    assert_eq!(total, 21, "{r:?}");
    assert_eq!(r.planet_hz.len(), 3, "{r:?}");
}
