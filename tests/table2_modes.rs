//! Paper validation: Table 2 (natural frequencies), the rigid mode and J_lss (Eq. 17).

use gearscope::dynamics::{Model, natural_frequencies};
use gearscope::gearset::{GearSet, MassMatrixVariant};
use nalgebra::DVector;

const TABLE2_ROT: [f64; 6] = [0.0, 1334.0, 1891.3, 2662.8, 8045.4, 11822.3];
const TABLE2_TRANS: [f64; 6] = [743.2, 1102.7, 1896.5, 2276.5, 6989.0, 9651.7];

fn assert_close(got: &[f64], want: &[f64], rel: f64, abs: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: {got:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g - w).abs() <= rel * w + abs,
            "{what}: got {g}, want {w} (rel {rel}, abs {abs})"
        );
    }
}

/// Case C of readings §5 reproduces all 12 values to 0.002 %; the issue asks for 0.01 %.
/// The 0.05 Hz absolute part covers the table's own rounding to 0.1 Hz on the small modes.
#[test]
fn yang2017_reproduces_table2_within_0_01_percent() {
    let gs = GearSet::load("yang2017").unwrap();
    let r = natural_frequencies(&gs, gs.mass_matrix, 0.0).unwrap();
    assert_close(&r.rotational_hz, &TABLE2_ROT, 1e-4, 0.05, "rotational");
    assert_close(
        &r.translational_hz,
        &TABLE2_TRANS,
        1e-4,
        0.05,
        "translational",
    );
    assert!(r.planet_hz.is_empty(), "N = 3 has no planet modes");
}

/// The frequencies are invariant to the carrier angle and to the flank sign (§14.1).
#[test]
fn frequencies_do_not_depend_on_carrier_angle_or_flank() {
    let mut gs = GearSet::load("yang2017").unwrap();
    let base = natural_frequencies(&gs, gs.mass_matrix, 0.0).unwrap();
    for sign in [-1.0, 1.0] {
        gs.flank_sign = sign;
        for angle in [0.3, 1.7, 4.0, 123.4] {
            let r = natural_frequencies(&gs, gs.mass_matrix, angle).unwrap();
            // 1e-9 relative: only round-off differs between the rotated problems.
            assert_close(&r.rotational_hz, &base.rotational_hz, 1e-9, 1e-6, "rot");
            assert_close(
                &r.translational_hz,
                &base.translational_hz,
                1e-9,
                1e-6,
                "trans",
            );
        }
    }
}

/// Table 1 taken literally (k_rτ = 1e10, r_bp = 50.2 mm) gives rotational modes
/// 0, 1378, 1894, 7105, 11822, 66935 Hz (readings §5, values rounded to 1 Hz).
#[test]
fn printed_preset_misses_table2_as_the_notes_say() {
    let gs = GearSet::load("yang2017-printed").unwrap();
    let r = natural_frequencies(&gs, gs.mass_matrix, 0.0).unwrap();
    assert_close(
        &r.rotational_hz,
        &[0.0, 1378.0, 1894.0, 7105.0, 11822.0, 66935.0],
        0.0,
        1.0,
        "printed",
    );
}

/// The consistent mass matrix gives the LP99 frequencies (readings §3): rotational
/// mode 2 at 1475.75 Hz and mode 5 at 7462.8 Hz. 0.1 %: LP99's own data (k_ru r_br² =
/// 1.89e7 N m/rad, r_c = 88.4 mm) differ slightly from yang2017's.
#[test]
fn consistent_mass_matrix_gives_lp99_rotational_modes() {
    let gs = GearSet::load("yang2017").unwrap();
    let r = natural_frequencies(&gs, MassMatrixVariant::Consistent, 0.0).unwrap();
    assert!(
        (r.rotational_hz[1] - 1475.75).abs() < 1e-3 * 1475.75,
        "{:?}",
        r.rotational_hz
    );
    assert!(
        (r.rotational_hz[4] - 7462.8).abs() < 1e-3 * 7462.8,
        "{:?}",
        r.rotational_hz
    );
    // Translational modes are untouched by the cross terms (θ_c = 0 in them).
    assert_close(
        &r.translational_hz,
        &TABLE2_TRANS,
        1e-4,
        0.05,
        "translational",
    );
}

/// J_lss = φᵀMφ = 0.12422 kg m² for case C (readings §14.2, given to 5 digits).
#[test]
fn rigid_mode_inertia_matches_eq17() {
    let gs = GearSet::load("yang2017").unwrap();
    let j = Model::new(&gs, gs.mass_matrix).rigid_inertia_kg_m2(&gs);
    assert!((j - 0.12422).abs() < 5e-6, "J = {j}");
    let printed = GearSet::load("yang2017-printed").unwrap();
    let jp = Model::new(&printed, printed.mass_matrix).rigid_inertia_kg_m2(&printed);
    assert!((jp - 0.12415).abs() < 5e-6, "J (r_bp = 50.2 mm) = {jp}");
}

/// Rigid rotation lies in K's null space at any carrier angle and mesh stiffness:
/// θ_s/θ_c = 4.5530 and φ_n/θ_c = −r_br/r_bp = −2.7418 with r_bp = 50.15 mm (§4). Relative to ‖K‖‖φ‖, round-off is ~1e-16.
#[test]
fn rigid_rotation_is_in_the_null_space_of_k() {
    let gs = GearSet::load("yang2017").unwrap();
    let model = Model::new(&gs, gs.mass_matrix);
    let phi = DVector::from_vec(model.rigid_mode(&gs));
    assert!(
        (phi[8] - 4.5530).abs() < 5e-5 && (phi[11] + 2.7418).abs() < 5e-5,
        "{phi}"
    );
    for (angle, k) in [(0.0, 5e8), (2.1, 3.1e8), (40.0, 0.0)] {
        let kmat = model.stiffness_fixed_frame(&[k, 4e8, 6e8, 7e8, k, 1e8], angle);
        let residual = (&kmat * &phi).norm() / (kmat.norm() * phi.norm());
        assert!(residual < 1e-12, "angle {angle}: residual {residual}");
    }
}
