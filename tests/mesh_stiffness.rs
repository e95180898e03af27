//! Paper validation: time-varying mesh stiffness (Eqs. 2–14, Figs. 3–5; readings §6, §14).

use gearscope::gearset::GearSet;
use gearscope::mesh::{Fault, MeshKind, MeshModel};
use proptest::prelude::*;

const TAU: f64 = std::f64::consts::TAU;

fn model(p: f64) -> MeshModel {
    let gs = GearSet::load("yang2017").unwrap();
    MeshModel::new(&gs, &[Fault::planet_break(0, 1, p)]).unwrap()
}

/// Planet spin (rad) that puts the contact position γ at `gamma` pitches.
fn spin(gamma: f64) -> f64 {
    -gamma * TAU / 35.0
}

/// Mean of k_m over one tooth period is k_mean = 5e8 (Eq. 4 read as k_C = k_max).
/// 1e-6: the midpoint rule with 100 000 points on a piecewise parabola.
#[test]
fn mean_mesh_stiffness_is_5e8() {
    let m = model(0.0);
    for kind in [MeshKind::Sun, MeshKind::Ring] {
        let n = 100_000;
        let mean: f64 = (0..n)
            .map(|i| {
                m.mesh(kind, 0, spin((i as f64 + 0.5) / n as f64))
                    .stiffness_n_per_m
            })
            .sum::<f64>()
            / n as f64;
        assert!((mean - 5e8).abs() < 1e-6 * 5e8, "{kind:?}: mean {mean}");
    }
}

/// Healthy ranges: sun 3.97e8–7.12e8, ring 3.95e8–6.89e8 (readings §6, 3 digits;
/// the ring maximum is 6.8845e8, which the notes round up, hence 0.006e8).
#[test]
fn healthy_ranges() {
    let m = model(0.0);
    for (kind, lo, hi) in [
        (MeshKind::Sun, 3.97e8, 7.12e8),
        (MeshKind::Ring, 3.95e8, 6.89e8),
    ] {
        let ks: Vec<f64> = (0..20_000)
            .map(|i| m.mesh(kind, 0, spin(i as f64 / 20_000.0)).stiffness_n_per_m)
            .collect();
        let (mn, mx) = ks
            .iter()
            .fold((f64::MAX, 0.0_f64), |(a, b), &k| (a.min(k), b.max(k)));
        assert!(
            (mn - lo).abs() < 0.006e8 && (mx - hi).abs() < 0.006e8,
            "{kind:?}: {mn:e}..{mx:e}"
        );
    }
}

/// Width (pitches) over which the whole mesh has zero stiffness, sampled at 1e-5 pitch
/// around the broken tooth's passage (sun: γ in [0, 2); ring: γ in [17, 19)).
fn zero_width(m: &MeshModel, kind: MeshKind, start: f64) -> f64 {
    let step = 1e-5;
    (0..200_000)
        .filter(|&i| {
            m.mesh(kind, 0, spin(start + i as f64 * step))
                .stiffness_n_per_m
                == 0.0
        })
        .count() as f64
        * step
}

/// Zero-stiffness stretch 1 − max((1−p)e, e − 1) when p > 1 − 1/e (§14.4), for both
/// meshes (the ring-mesh mirror rule gives the same width). Tolerance: 2 sampling steps.
#[test]
fn zero_stiffness_stretch_widths() {
    let e: f64 = 1.24;
    for p in [0.0, 0.1, 0.19, 0.2, 0.5, 0.7, 0.8, 0.9, 1.0] {
        let want = if p > 1.0 - 1.0 / e {
            1.0 - ((1.0 - p) * e).max(e - 1.0)
        } else {
            0.0
        };
        let m = model(p);
        for (kind, start) in [(MeshKind::Sun, 0.0), (MeshKind::Ring, 17.0)] {
            let got = zero_width(&m, kind, start);
            assert!(
                (got - want).abs() <= 2e-5,
                "p = {p}, {kind:?}: {got} vs {want}"
            );
        }
    }
    // The notes' quoted values.
    assert!((zero_width(&model(0.2), MeshKind::Sun, 0.0) - 0.008).abs() < 2e-5);
    assert!((zero_width(&model(0.5), MeshKind::Sun, 0.0) - 0.38).abs() < 2e-5);
    assert!((zero_width(&model(1.0), MeshKind::Sun, 0.0) - 0.76).abs() < 2e-5);
}

/// Impulse timing (Fig. 3, §7, §14.6): the broken tooth meets the sun at γ = 0, 35, 70 …
/// and the ring at γ = 17, 52, …, i.e. ring losses lag sun losses by 17/35 of the
/// planet's tooth period; other planets are unaffected.
#[test]
fn sun_and_ring_impulse_timing() {
    let m = model(1.0);
    let zero_starts = |kind: MeshKind| -> Vec<f64> {
        let step = 1e-3;
        let mut starts = Vec::new();
        let mut prev = 1.0;
        for i in 0..(80.0 / step) as usize {
            let g = i as f64 * step;
            let k = m.mesh(kind, 0, spin(g)).stiffness_n_per_m;
            if k == 0.0 && prev > 0.0 {
                starts.push(g);
            }
            prev = k;
        }
        starts
    };
    // Sun: zero from X = max((1−p)e, e−1) = 0.24 of the broken pair's contact.
    let sun = zero_starts(MeshKind::Sun);
    assert_eq!(sun.len(), 3, "{sun:?}");
    for (s, want) in sun.iter().zip([0.24, 35.24, 70.24]) {
        assert!((s - want).abs() < 2e-3, "sun {sun:?}");
    }
    // Ring: the broken pair enters at γ = 17 and is zero from X = e − 1 = 0.24 on.
    let ring = zero_starts(MeshKind::Ring);
    assert_eq!(ring.len(), 2, "{ring:?}");
    for (s, want) in ring.iter().zip([17.24, 52.24]) {
        assert!((s - want).abs() < 2e-3, "ring {ring:?}");
    }
    for g in [0.5, 17.5] {
        assert!(m.mesh(MeshKind::Sun, 1, spin(g)).stiffness_n_per_m > 3e8);
    }
}

proptest! {
    /// Breakage only removes stiffness: 0 ≤ k_broken ≤ k_healthy, and a broken
    /// stiffness differs from the healthy one only while the broken tooth is in mesh.
    #[test]
    fn breakage_only_removes_stiffness(gamma in -200.0f64..200.0, p in 0.0f64..=1.0) {
        let healthy = model(0.0);
        let broken = model(p);
        for kind in [MeshKind::Sun, MeshKind::Ring] {
            let h = healthy.mesh(kind, 0, spin(gamma));
            let b = broken.mesh(kind, 0, spin(gamma));
            prop_assert!(b.stiffness_n_per_m >= 0.0);
            prop_assert!(b.stiffness_n_per_m <= h.stiffness_n_per_m * (1.0 + 1e-12));
            prop_assert_eq!(h.pairs_in_contact, b.pairs_in_contact);
            let first = if kind == MeshKind::Sun { 0.0 } else { 17.0 };
            let phase = (gamma - first).rem_euclid(35.0);
            if phase > 1.24 + 1e-9 && phase < 35.0 - 1e-9 {
                prop_assert_eq!(b.stiffness_n_per_m, h.stiffness_n_per_m);
            }
        }
    }

    /// The healthy stiffness is periodic in one pitch, between the pair extremes, with one
    /// or two pairs in contact (e = 1.24), and tooth numbers stay in 1..=z_p.
    #[test]
    fn healthy_stiffness_is_periodic_and_bounded(gamma in -500.0f64..500.0, shift in -20i32..20) {
        let m = model(0.0);
        for kind in [MeshKind::Sun, MeshKind::Ring] {
            let a = m.mesh(kind, 0, spin(gamma));
            let b = m.mesh(kind, 0, spin(gamma + f64::from(shift)));
            prop_assert!((a.stiffness_n_per_m - b.stiffness_n_per_m).abs() <= 1e-6 * a.stiffness_n_per_m);
            prop_assert!((1..=2).contains(&a.pairs_in_contact));
            prop_assert!(a.stiffness_n_per_m >= 2.79e8 && a.stiffness_n_per_m <= 7.13e8);
            prop_assert!((1..=35).contains(&a.newest_tooth));
        }
    }
}
