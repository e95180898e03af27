//! Validation of the energy-method mesh stiffness and its faults against the independent
//! implementation quoted in `docs/guide/src/fault-models.md` §7 (convention P).

use gearscope::gearset::{BUILTIN, GearSet};
use gearscope::mesh::{Fault, MeshKind, MeshModel};

const TAU: f64 = std::f64::consts::TAU;

/// The notes' stage: sun 27, planet 35, ring 97 (4 planets so that it assembles), m = 2 mm,
/// L = 20 mm, 35-mm bores, and the exact cutter radius c*/(1 − sin 20°) the notes use.
fn notes_stage() -> GearSet {
    let text = BUILTIN
        .iter()
        .find(|(n, _)| *n == "energy-demo")
        .unwrap()
        .1
        .replace("sun = 28", "sun = 27")
        .replace("ring = 98", "ring = 97")
        .replace("count = 3", "count = 4")
        .replace(
            "cutter_tip_radius_coeff = 0.38",
            "cutter_tip_radius_coeff = 0.37995080",
        );
    GearSet::from_toml(&text, "notes-stage").unwrap()
}

/// Mesh stiffness of planet 1's `kind` mesh at `n` equally spaced contact positions over
/// `periods` mesh periods from γ = `from` (the notes' 1000 points per period).
fn series(m: &MeshModel, kind: MeshKind, from: f64, periods: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|i| {
            let gamma = from + periods * i as f64 / n as f64;
            m.mesh(kind, 0, -gamma * TAU / 35.0).stiffness_n_per_m
        })
        .collect()
}

fn stats(v: &[f64]) -> (f64, f64, f64) {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let max = v.iter().copied().fold(f64::MIN, f64::max);
    let min = v.iter().copied().fold(f64::MAX, f64::min);
    (mean, max, min)
}

fn close(got: f64, want: f64, rel: f64, what: &str) {
    assert!(
        (got - want).abs() <= rel * want,
        "{what}: {got:.5e} vs {want:.5e} (tolerance {rel})"
    );
}

#[test]
fn healthy_mesh_stiffness_matches_the_reference() {
    // fault-models §7.3: sun 27 / planet 35 mean 4.6052e8, max 5.4604e8, min 3.0883e8;
    // planet 35 / ring 97 mean 7.2146e8, max 7.9933e8, min 4.4483e8, ε = 1.8337. The
    // tolerance, 0.3 %, covers the 512-interval table's interpolation and the sampling
    // of the extremes next to the zone jumps (the notes: < 0.01 % for the sampling).
    let gs = notes_stage();
    let m = MeshModel::healthy(&gs);
    let (mean, max, min) = stats(&series(&m, MeshKind::Sun, 0.0, 1.0, 1000));
    close(mean, 4.6052e8, 3e-3, "sun mean");
    close(max, 5.4604e8, 3e-3, "sun max");
    close(min, 3.0883e8, 3e-3, "sun min");
    let (mean_r, max_r, min_r) = stats(&series(&m, MeshKind::Ring, 0.0, 1.0, 1000));
    eprintln!(
        "sun 27/35: mean {mean:.5e} max {max:.5e} min {min:.5e}; ring 35/97: mean {mean_r:.5e} max {max_r:.5e} min {min_r:.5e}; ratio {:.4}",
        mean_r / mean
    );
    close(mean_r, 7.2146e8, 3e-3, "ring mean");
    close(max_r, 7.9933e8, 3e-3, "ring max");
    close(min_r, 4.4483e8, 3e-3, "ring min");
    close(
        m.curve(MeshKind::Ring).contact_ratio(),
        1.8337,
        1e-4,
        "ring contact ratio",
    );
    // The model's own mean (used by the modal analysis) is the same integral.
    close(
        m.mean_stiffness_n_per_m(MeshKind::Sun),
        4.6052e8,
        3e-3,
        "table mean",
    );
    // Ring–planet is stiffer than sun–planet for the same planet: +57 % (rigid rim).
    close(mean_r / mean, 1.5666, 5e-3, "ring / sun");
    // Single-pair stiffness at 5 points from the start to the end of the path, as
    // tabulated (sun 27 / planet 35); X = 0 is the planet's root, the sun's tip, i.e. the
    // end s_E of the notes' path, so the list runs backwards. 0.2 %: interpolation.
    let e = m.curve(MeshKind::Sun).contact_ratio();
    let want = [2.1054e8, 2.8668e8, 3.1456e8, 2.8431e8, 2.1026e8];
    for (i, w) in want.iter().enumerate() {
        close(
            m.curve(MeshKind::Sun).at(e * i as f64 / 4.0),
            *w,
            2e-3,
            "sun single pair",
        );
    }
    let want_r = [2.5126e8, 3.7928e8, 4.5126e8, 4.2877e8, 3.3785e8];
    let er = m.curve(MeshKind::Ring).contact_ratio();
    for (i, w) in want_r.iter().enumerate() {
        close(
            m.curve(MeshKind::Ring).at(er * i as f64 / 4.0),
            *w,
            2e-3,
            "ring single pair",
        );
    }
}

#[test]
fn a_root_crack_lowers_the_engaged_stiffness_as_tabulated() {
    // fault-models §7.4 (planet tooth, ν = 45°): minimum of each mesh during the cracked
    // tooth's engagement, for q/q_ref = 0.25 … 1. 0.5 %: table interpolation plus the
    // minimum's sampling over a revolution at 1000 points per period (the notes' rate:
    // the minimum sits at a zone change, so coarser sampling overstates it).
    let gs = notes_stage();
    let healthy = MeshModel::healthy(&gs);
    let h_sun = series(&healthy, MeshKind::Sun, 0.0, 35.0, 35_000);
    let h_ring = series(&healthy, MeshKind::Ring, 0.0, 35.0, 35_000);
    let table = [
        (0.25, 3.0232e8, 4.3469e8),
        (0.5, 2.8493e8, 4.0950e8),
        (0.75, 2.5830e8, 3.7284e8),
        (1.0, 2.1603e8, 3.1641e8),
    ];
    let mut last = (f64::MAX, f64::MAX);
    for (q, sun_min, ring_min) in table {
        let f = Fault::parse(&format!("crack@planet1#1,depth={q}")).unwrap();
        let m = MeshModel::new(&gs, &[f]).unwrap();
        let s = series(&m, MeshKind::Sun, 0.0, 35.0, 35_000);
        let r = series(&m, MeshKind::Ring, 0.0, 35.0, 35_000);
        eprintln!(
            "crack {q}: sun min {:.5e}, ring min {:.5e}",
            stats(&s).2,
            stats(&r).2
        );
        close(stats(&s).2, sun_min, 5e-3, &format!("sun min at q = {q}"));
        close(stats(&r).2, ring_min, 5e-3, &format!("ring min at q = {q}"));
        // Monotonic in depth, and never stiffer than the healthy tooth anywhere.
        assert!(stats(&s).2 < last.0 && stats(&r).2 < last.1, "q = {q}");
        last = (stats(&s).2, stats(&r).2);
        for (a, b) in s.iter().zip(&h_sun).chain(r.iter().zip(&h_ring)) {
            assert!(*a <= b * (1.0 + 1e-12));
        }
        // Healthy exactly while the cracked tooth is out of mesh: its sun engagement
        // spans ε ≈ 1.66 of the 35 periods, so most samples are untouched.
        let same = s.iter().zip(&h_sun).filter(|(a, b)| a == b).count();
        assert!(
            same > 35_000 * 32 / 35,
            "q = {q}: {same} of 35001 samples healthy"
        );
    }
}

#[test]
fn a_spall_removes_its_share_of_the_face_width() {
    // fault-models §7.5: spall on the planet flank meeting the sun over roll lengths
    // 10.419–13.362 mm, w = 4 mm of 20: pair stiffness inside 0.892–0.894 of healthy
    // (default rule), mesh minimum 2.7598e8. The flank fractions follow from the planet's
    // roll lengths in this mesh, 7.1599 (root end of the path) to 16.9500 mm (tip).
    let gs = notes_stage();
    let (lo, hi) = (7.1599, 16.9500);
    let (start, end) = ((10.419 - lo) / (hi - lo), (13.362 - lo) / (hi - lo));
    let spec = format!(
        "spall@planet1#1,start={start:.5},length={:.5},width=0.2",
        end - start
    );
    let m = MeshModel::new(&gs, &[Fault::parse(&spec).unwrap()]).unwrap();
    let healthy = MeshModel::healthy(&gs);
    let s = series(&m, MeshKind::Sun, 0.0, 35.0, 35_000);
    eprintln!("spall: mesh min {:.5e}", stats(&s).2);
    close(stats(&s).2, 2.7598e8, 3e-3, "mesh min with the spall");
    // Inside the spall, tooth 1's pair against the healthy pair.
    let e = healthy.curve(MeshKind::Sun).contact_ratio();
    for f in [start + 0.01, (start + end) / 2.0, end - 0.01] {
        let x = f * e;
        let phi = -x * TAU / 35.0;
        let faulty = m.contacts(MeshKind::Sun, 0, phi);
        let pair = faulty.iter().find(|c| c.planet_tooth == 1).unwrap();
        let ratio = pair.stiffness_n_per_m / healthy.curve(MeshKind::Sun).at(x);
        eprintln!("spall: pair ratio {ratio:.4} at {f:.3}");
        assert!((0.891..=0.895).contains(&ratio), "ratio {ratio} at {f}");
    }
    // Wider spalls lower the engaged minimum further; a full-width one loses the contact
    // (zero pair stiffness inside it), the limit of fault-models §6.2.
    let at = |w: f64| {
        let spec = format!(
            "spall@planet1#1,start={start:.5},length={:.5},width={w}",
            end - start
        );
        MeshModel::new(&gs, &[Fault::parse(&spec).unwrap()]).unwrap()
    };
    let mins: Vec<f64> = [0.2, 0.5, 0.8]
        .iter()
        .map(|&w| stats(&series(&at(w), MeshKind::Sun, 0.0, 35.0, 35_000)).2)
        .collect();
    assert!(mins[0] > mins[1] && mins[1] > mins[2], "{mins:?}");
    let full = at(1.0);
    let x = (start + end) / 2.0 * e;
    let pair = full.contacts(MeshKind::Sun, 0, -x * TAU / 35.0);
    assert_eq!(
        pair.iter()
            .find(|c| c.planet_tooth == 1)
            .unwrap()
            .stiffness_n_per_m,
        0.0
    );
    // The ring mesh does not see a spall on the sun flank.
    assert_eq!(
        series(&m, MeshKind::Ring, 0.0, 35.0, 3500),
        series(&healthy, MeshKind::Ring, 0.0, 35.0, 3500)
    );
}

#[test]
fn zero_size_faults_are_the_healthy_model_bit_for_bit() {
    let gs = GearSet::load("energy-demo").unwrap();
    let healthy = MeshModel::healthy(&gs);
    let zero = MeshModel::new(
        &gs,
        &[
            Fault::parse("crack@planet1#1,depth=0").unwrap(),
            Fault::parse("spall@sun#2,start=0.2,length=0.3,width=0").unwrap(),
            Fault::parse("break@ring#5,size=0").unwrap(),
        ],
    )
    .unwrap();
    assert!(zero.faults.is_empty());
    for kind in [MeshKind::Sun, MeshKind::Ring] {
        for p in 0..3 {
            for i in 0..2000 {
                let phi = -(i as f64) * 0.0137;
                assert_eq!(
                    zero.mesh(kind, p, phi).stiffness_n_per_m.to_bits(),
                    healthy.mesh(kind, p, phi).stiffness_n_per_m.to_bits()
                );
            }
        }
    }
}

/// Contact positions γ (mesh periods, rigid kinematics) where a mesh first falls below
/// the healthy one, over `periods` from 0, at `per_period` samples a period.
fn fault_onsets(
    m: &MeshModel,
    healthy: &MeshModel,
    kind: MeshKind,
    planet: usize,
    periods: f64,
    z_p: f64,
) -> Vec<f64> {
    let per_period = 200.0;
    let n = (periods * per_period) as usize;
    let mut out = Vec::new();
    let mut inside = false;
    for i in 0..n {
        let g = i as f64 / per_period;
        let phi = -g * TAU / z_p;
        let low = m.mesh(kind, planet, phi).stiffness_n_per_m
            < healthy.mesh(kind, planet, phi).stiffness_n_per_m - 1.0;
        if low && !inside {
            out.push(g);
        }
        inside = low;
    }
    out
}

#[test]
fn a_sun_tooth_meets_the_planets_in_turn() {
    // A broken sun tooth is engaged by planet 1, 2, … once per relative sun revolution
    // each, 1/N of it apart: the onsets over two revolutions fall every z_s/N mesh
    // periods (γ counts mesh periods). 0.05 periods of slack: the 1/200 sampling.
    for preset in ["yang2017", "energy-demo"] {
        let gs = GearSet::load(preset).unwrap();
        let (zs, zp, n) = (
            f64::from(gs.teeth.sun),
            f64::from(gs.teeth.planet),
            gs.planet_count(),
        );
        let healthy = MeshModel::healthy(&gs);
        let m = MeshModel::new(&gs, &[Fault::parse("break@sun#1,size=1").unwrap()]).unwrap();
        let mut onsets = Vec::new();
        for p in 0..n {
            let o = fault_onsets(&m, &healthy, MeshKind::Sun, p, 2.0 * zs, zp);
            assert_eq!(o.len(), 2, "{preset}: planet {} onsets {o:?}", p + 1);
            assert!((o[1] - o[0] - zs).abs() < 0.05, "{preset}: {o:?}");
            onsets.extend(o);
            // The ring meshes are untouched.
            assert!(fault_onsets(&m, &healthy, MeshKind::Ring, p, 2.0 * zs, zp).is_empty());
        }
        onsets.sort_by(f64::total_cmp);
        for w in onsets.windows(2) {
            assert!(
                (w[1] - w[0] - zs / n as f64).abs() < 0.05,
                "{preset}: onsets {onsets:?} not z_s/N = {} apart",
                zs / n as f64
            );
        }
    }
}

#[test]
fn a_ring_tooth_meets_each_planet_once_a_carrier_revolution_at_its_offset() {
    // A ring tooth is engaged once per carrier revolution (z_r mesh periods) by each
    // planet, planet n earlier than planet 1 by its angle ψ_n: by z_r ψ_n / 2π periods
    // (mod z_r).
    for preset in ["yang2017", "energy-demo"] {
        let gs = GearSet::load(preset).unwrap();
        let (zr, zp) = (f64::from(gs.teeth.ring), f64::from(gs.teeth.planet));
        let healthy = MeshModel::healthy(&gs);
        let m = MeshModel::new(&gs, &[Fault::parse("break@ring#10,size=1").unwrap()]).unwrap();
        let first = fault_onsets(&m, &healthy, MeshKind::Ring, 0, 2.0 * zr, zp);
        assert_eq!(first.len(), 2, "{preset}: {first:?}");
        assert!((first[1] - first[0] - zr).abs() < 0.05);
        for (p, psi) in gs.planet_angles_rad.iter().enumerate().skip(1) {
            let o = fault_onsets(&m, &healthy, MeshKind::Ring, p, 2.0 * zr, zp);
            assert_eq!(o.len(), 2, "{preset}: planet {} {o:?}", p + 1);
            let lead = (first[0] - o[0]).rem_euclid(zr);
            assert!(
                (lead - zr * psi / TAU).abs() < 0.05,
                "{preset}: planet {} leads by {lead} periods, expected {}",
                p + 1,
                zr * psi / TAU
            );
            assert!(fault_onsets(&m, &healthy, MeshKind::Sun, p, 2.0 * zr, zp).is_empty());
        }
    }
}

#[test]
fn sun_planet_stiffness_is_within_the_issues_bounds_of_ross() {
    // ROSS 2.3.0 (`GearElementTVMS`/`Mesh`, petrobras/ross; `scripts/ross_check.py`) for
    // the same 27/35 pair, m = 2 mm, L = 20 mm, 35-mm bores, sun driving: mean 4.4902e8,
    // max 5.3234e8, min 3.0341e8 N/m (its 40/80 pair, 3.6622e8, matches the notes' R
    // column exactly). Issue 10 asks for 10 % on the mean and 15 % on the extremes; the
    // notes predict P 1–5 % above R, which is what is checked, with 0.5 % of slack.
    let m = MeshModel::healthy(&notes_stage());
    let (mean, max, min) = stats(&series(&m, MeshKind::Sun, 0.0, 1.0, 1000));
    for (got, ross, bound) in [
        (mean, 4.4902e8, 0.10),
        (max, 5.3234e8, 0.15),
        (min, 3.0341e8, 0.15),
    ] {
        let d = got / ross - 1.0;
        assert!(
            d.abs() <= bound && (-0.015..=0.055).contains(&d),
            "{got:e} vs ROSS {ross:e}: {d:+.4}"
        );
    }
}
