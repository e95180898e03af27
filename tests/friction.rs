//! Tooth friction (issue 39): the pitch-point step of the friction torque, the friction
//! forces' work against the rolling kinematics' sliding, their directions against the
//! mesh vectors, μ = 0 bit-identical, the N-fold rule kept with friction, and the CLI's
//! and the preset's checks.

use gearscope::dynamics::Model;
use gearscope::gearset::{GearSet, Kinematics};
use gearscope::mesh::{MeshKind, MeshModel};
use gearscope::signal::line_amplitude;

mod common;

fn with_friction(preset: &str, mu: f64, smoothing_pitch: f64) -> GearSet {
    let mut gs = GearSet::load(preset).unwrap();
    gs.friction.coeff = mu;
    gs.friction.smoothing_pitch = smoothing_pitch;
    gs
}

/// The planet spin φ at which mesh (`kind`, `p`) is at contact position γ (pitches).
fn spin_at(mesh: &MeshModel, gs: &GearSet, kind: MeshKind, p: usize, gamma: f64) -> f64 {
    let ph = mesh.phasing();
    let o = match kind {
        MeshKind::Sun => ph.sun_offset_pitch[p],
        MeshKind::Ring => ph.ring_offset_pitch[p],
    };
    -std::f64::consts::TAU * (gamma - o) / f64::from(gs.teeth.planet)
}

#[test]
fn the_friction_torque_steps_by_two_mu_tan_alpha_at_the_pitch_point() {
    // yang2017 (the paper's parabola, ε = 1.24): the pitch point in the middle of a pair's
    // contact, X = 0.62, inside the single-pair zone [0.24, 1]; a pair at X lies at γ = X
    // (mod 1), no other pair in contact. Its sun torque per unit normal force is C
    // (`mesh::FrictionTables`), μ λ a with the arm a = r_bs tan α + σ p_b (X − 0.62).
    let gs = with_friction("yang2017", 0.06, 0.02);
    let mesh = MeshModel::healthy(&gs);
    let fr = mesh.friction().expect("μ > 0 gives friction tables");
    let torque = |x: f64| {
        let spin = spin_at(&mesh, &gs, MeshKind::Sun, 0, x);
        assert_eq!(
            mesh.contacts(MeshKind::Sun, 0, spin).len(),
            1,
            "single pair"
        );
        fr.at(MeshKind::Sun, 0, spin)[1]
    };
    // 0.1 pitch either side: tanh(0.1/0.02) = 1 − 9e-5; the arm's linear change cancels
    // in the sum of the two sides (the tables interpolate a line exactly).
    let x_pitch = gs.contact_ratio / 2.0;
    let step = (torque(x_pitch + 0.1) - torque(x_pitch - 0.1)).abs() / gs.sun_base_radius_m;
    // The notes' 4.37 % is for α = 20°; yang2017's operating angle is 24.6°.
    assert!((2.0 * 0.06 * 20f64.to_radians().tan() - 0.0437).abs() < 5e-5);
    let expected = 2.0 * 0.06 * gs.pressure_angle_rad.tan();
    assert!(
        (step / expected - 1.0).abs() < 2e-4,
        "step {step} vs 2μ tan α = {expected}"
    );
    // The ring mesh's planet torque steps the same way, by 2μ r_bp tan α.
    let planet = |x: f64| {
        let spin = spin_at(&mesh, &gs, MeshKind::Ring, 0, x);
        fr.at(MeshKind::Ring, 0, spin)[2]
    };
    let step = (planet(x_pitch + 0.1) - planet(x_pitch - 0.1)).abs() / gs.planet_base_radius_m;
    assert!((step / expected - 1.0).abs() < 2e-4, "ring mesh: {step}");
}

#[test]
fn friction_dissipates_what_the_rolling_kinematics_slide() {
    // energy-demo (the geometry's own pitch point and arms, ε = 1.66 and 1.83, pairs
    // sharing the load as their stiffnesses): turning the train rigidly (θ̇_c = 1), the
    // friction forces' power at unit mesh force must be −μ Σ_i (k_i/k) |λ_i| |v_i|, v_i
    // the sliding speed of pair i from the rolling kinematics alone: sun mesh
    // r_br p_b (1/r_bs + 1/r_bp) |X − X_pitch|, ring mesh p_b (r_br − r_bp)/r_bp
    // |X − X_pitch| — every sign and arm of the tables and directions at once.
    let (mu, w) = (0.08, 0.05);
    let gs = with_friction("energy-demo", mu, w);
    let mesh = MeshModel::healthy(&gs);
    let model = Model::new(&gs, gs.mass_matrix);
    let fr = mesh.friction().unwrap();
    let qdot = model.rigid_mode(&gs);
    let n = gs.planet_count();
    let (rbs, rbp, rbr) = (
        gs.sun_base_radius_m,
        gs.planet_base_radius_m,
        gs.ring_base_radius_m,
    );
    let pb = std::f64::consts::TAU * rbp / f64::from(gs.teeth.planet);
    let st = mesh.energy.as_ref().unwrap();
    let tan_a = gs.pressure_angle_rad.tan();
    let pitch = [
        (st.sun_path.end_m - rbs * tan_a) / st.sun_path.base_pitch_m,
        (st.ring_path.end_m - rbp * tan_a) / st.ring_path.base_pitch_m,
    ];
    let mut checked = 0;
    for (kind, k0, rate) in [
        (MeshKind::Sun, 0, rbr * pb * (1.0 / rbs + 1.0 / rbp)),
        (MeshKind::Ring, n, pb * (rbr - rbp) / rbp),
    ] {
        let x_pitch = pitch[usize::from(kind == MeshKind::Ring)];
        for p in 0..n {
            let j = k0 + p;
            let idx = model.mesh_vectors[j].idx;
            for s in 0..64 {
                // At the tables' samples (no interpolation), but the one where a pair
                // enters: its value there is either side's, as rounding puts the spin.
                let gamma = 3.0 + s as f64 / 64.0;
                let spin = spin_at(&mesh, &gs, kind, p, gamma);
                let count = |g: f64| {
                    mesh.contacts(kind, p, spin_at(&mesh, &gs, kind, p, g))
                        .len()
                };
                if count(gamma - 1e-9) != count(gamma + 1e-9) {
                    continue;
                }
                let [_, c, pp] = fr.at(kind, p, spin);
                // The rotations: C on the central member, −C on the carrier, P on the
                // planet (the translations do not move in the rigid mode).
                let power = c * qdot[idx[2]] - c * qdot[idx[3]] + pp * qdot[idx[6]];
                let pairs = mesh.contacts(kind, p, spin);
                let k: f64 = pairs.iter().map(|c| c.stiffness_n_per_m).sum();
                let expected: f64 = -mu
                    * pairs
                        .iter()
                        .map(|c| {
                            let d = c.position - x_pitch;
                            c.stiffness_n_per_m / k * (d / w).tanh().abs() * rate * d.abs()
                        })
                        .sum::<f64>();
                assert!(
                    (power - expected).abs() <= 1e-9 * expected.abs() + 1e-15,
                    "{kind:?} {p} at γ = {gamma}: power {power:e} vs {expected:e}"
                );
                assert!(power <= 0.0, "friction dissipates: {power:e}");
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 6 * 63);
}

/// Entry `i` of the sparse vector `v` (0 where absent).
fn entry(v: &gearscope::dynamics::model::SparseVec, i: usize) -> f64 {
    (0..v.len)
        .filter(|&k| v.idx[k] == i)
        .map(|k| v.val[k])
        .sum()
}

#[test]
fn the_friction_forces_do_the_virtual_work_of_forces_at_the_contacts() {
    // energy-demo (consistent geometry: r_c cos α = r_bs + r_bp = r_br − r_bp). For a
    // virtual displacement δq of every coordinate, the generalised friction force of a
    // pair (the kernel's spreading of S, C and P, `dynamics::kernel::friction`) must do
    // the work of the pair's two forces ∓f n at its contact point P, moved with each body:
    // δP = δr + δθ ẑ × (P − O), the planet's centre moved by ζ e_ψ + (η + r_c θ_c) e_ψ+90°
    // and turned by θ_c + φ, P located from the base circles' tangent points and the
    // arms, n ⟂ the line of action. Planet 2, at contact positions 19/64 and 58/64 (table
    // samples: no interpolation).
    let gs = with_friction("energy-demo", 0.06, 0.02);
    let mesh = MeshModel::healthy(&gs);
    let model = Model::new(&gs, gs.mass_matrix);
    let fr = mesh.friction().unwrap();
    let n = gs.planet_count();
    let (sigma, alpha) = (gs.flank_sign, gs.pressure_angle_rad);
    let rc = gs.carrier_radius_m;
    let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
    let e = |a: f64| [a.cos(), a.sin()];
    let dq: Vec<f64> = (0..model.dof)
        .map(|i| ((i * 7 + 3) % 11) as f64 - 5.0)
        .collect();
    let p = 1;
    let psi = gs.planet_angles_rad[p];
    let b = gearscope::dynamics::model::planet(p);
    for (kind, j) in [(MeshKind::Sun, p), (MeshKind::Ring, n + p)] {
        for gamma in [19.0 / 64.0, 58.0 / 64.0] {
            let spin = spin_at(&mesh, &gs, kind, p, gamma);
            let [s, c, pp] = fr.at(kind, p, spin);
            // The kernel's spreading, per unit normal force.
            let w = &model.mesh_vectors[j];
            let dir = model.friction_directions[j];
            let got = s * (dir[0] * dq[w.idx[0]] + dir[1] * dq[w.idx[1]])
                + s * (dir[2] * dq[w.idx[4]] + dir[3] * dq[w.idx[5]])
                + c * (dq[w.idx[2]] - dq[w.idx[3]])
                + pp * dq[w.idx[6]];
            // The geometry: the central member's centre at the origin (its δr in the
            // carrier frame's axes), the planet's at r_c e_ψ.
            let central = w.idx[0];
            let dr_c = [dq[central], dq[central + 1]];
            let dth_c = dq[central + 2];
            let dth_carrier = dq[gearscope::dynamics::model::CARRIER + 2];
            let (er, et) = (e(psi), e(psi + std::f64::consts::FRAC_PI_2));
            let dr_p = [
                dq[b] * er[0] + (dq[b + 1] + rc * dth_carrier) * et[0],
                dq[b] * er[1] + (dq[b + 1] + rc * dth_carrier) * et[1],
            ];
            let dth_p = dth_carrier + dq[b + 2];
            let o_p = [rc * psi.cos(), rc * psi.sin()];
            let beta = match kind {
                MeshKind::Sun => psi - sigma * alpha,
                MeshKind::Ring => psi + sigma * alpha,
            };
            let (nn, d) = (e(beta), e(beta + std::f64::consts::FRAC_PI_2));
            let rb_c = match kind {
                MeshKind::Sun => gs.sun_base_radius_m,
                MeshKind::Ring => gs.ring_base_radius_m,
            };
            let mut expected = 0.0;
            let pairs = mesh.contacts(kind, p, spin);
            let k: f64 = pairs.iter().map(|c| c.stiffness_n_per_m).sum();
            for pair in &pairs {
                // The central gear's arm (`mesh::friction`'s kinematics): the contact at
                // T_c + σ a d (sun, a from the sun's tangent point towards the planet's)
                // or T_c − σ a d (ring).
                let x_pitch = {
                    let st = mesh.energy.as_ref().unwrap();
                    let path = if kind == MeshKind::Sun {
                        &st.sun_path
                    } else {
                        &st.ring_path
                    };
                    let first = if kind == MeshKind::Sun {
                        gs.sun_base_radius_m
                    } else {
                        gs.planet_base_radius_m
                    };
                    (path.end_m - first * alpha.tan()) / path.base_pitch_m
                };
                let dx = pair.position - x_pitch;
                let pb =
                    std::f64::consts::TAU * gs.planet_base_radius_m / f64::from(gs.teeth.planet);
                let (arm, along, lambda) = match kind {
                    MeshKind::Sun => (
                        gs.sun_base_radius_m * alpha.tan() + sigma * pb * dx,
                        sigma,
                        -(dx / 0.02).tanh(),
                    ),
                    MeshKind::Ring => (
                        gs.ring_base_radius_m * alpha.tan() + sigma * pb * dx,
                        -sigma,
                        (dx / 0.02).tanh(),
                    ),
                };
                let at = [
                    rb_c * nn[0] + along * arm * d[0],
                    rb_c * nn[1] + along * arm * d[1],
                ];
                let f = 0.06 * lambda * pair.stiffness_n_per_m / k;
                // The central gear's point and the planet's.
                let from_c = at;
                let from_p = [at[0] - o_p[0], at[1] - o_p[1]];
                let turn = |th: f64, r: [f64; 2]| [-th * r[1], th * r[0]];
                let dp_c = turn(dth_c, from_c);
                let dp_p = turn(dth_p, from_p);
                let moved_c = [dr_c[0] + dp_c[0], dr_c[1] + dp_c[1]];
                let moved_p = [dr_p[0] + dp_p[0], dr_p[1] + dp_p[1]];
                expected += -f * dot(nn, moved_c) + f * dot(nn, moved_p);
            }
            assert!(
                (got - expected).abs() < 1e-9 * expected.abs().max(1e-6),
                "{kind:?} at γ = {gamma}: {got:e} vs {expected:e}"
            );
            assert!(expected.abs() > 1e-4, "a real check: {expected:e}");
            // And the directions: perpendicular to the line of action, unit forces.
            let wc = [entry(w, central), entry(w, central + 1)];
            assert!(dot([dir[0], dir[1]], wc).abs() < 1e-15);
            assert!((dot([dir[0], dir[1]], [dir[0], dir[1]]) - 1.0).abs() < 1e-15);
        }
    }
}

#[test]
fn identical_planets_keep_the_n_fold_rule_with_friction() {
    // yang2017, z_r = 96 ≡ 0 (mod 3): f_m allowed, f_m ± f_c and f_m ± 2 f_c forbidden
    // (tests/errors.rs: ≈ 2e-7 and 4e-8 m/s² without friction, against f_m's 6.2e-4).
    // Friction keeps the planets identical: the forbidden lines stay at that floor
    // (within 10×, the floor's own spread between runs), while f_m moves by more than
    // 1 % (measured: see the message). μ = 0.03: at 0.06 yang2017's lightly damped stage
    // is unstable at 237 rpm (Floquet: |multiplier| 1.041 a mesh period, the guide's
    // friction section), and the growing motion breaks the symmetry from rounding.
    let healthy = GearSet::load("yang2017").unwrap();
    let rubbing = with_friction("yang2017", 0.03, 0.02);
    let amps = |gs: &GearSet| {
        let s = common::run_237(gs, 3.0);
        let rpm = s.iter().map(|x| x.carrier_speed_rpm).sum::<f64>() / s.len() as f64;
        let k = Kinematics::new(gs, rpm).at_model_mesh_rate(gs);
        let x: Vec<f64> = s.iter().map(|x| x.signal_m_per_s2).collect();
        let (fm, fc) = (k.mesh_hz, k.carrier_hz);
        [fm, fm - fc, fm + fc, fm - 2.0 * fc, fm + 2.0 * fc]
            .map(|f| line_amplitude(&x, 40_000.0, f))
    };
    let (a0, a1) = (amps(&healthy), amps(&rubbing));
    eprintln!("frictionless {a0:?}\nμ = 0.03     {a1:?}");
    let change = (a1[0] / a0[0] - 1.0).abs();
    assert!(change > 0.01, "f_m moved by {change}");
    let floor = a0[1..].iter().cloned().fold(0.0, f64::max);
    for (i, &a) in a1[1..].iter().enumerate() {
        assert!(
            a < 10.0 * floor && a < 1e-3 * a1[0],
            "forbidden line {i}: {a:.3e} (floor {floor:.3e}, f_m {:.3e})",
            a1[0]
        );
    }
}

#[test]
fn friction_zero_is_bit_identical_and_bad_values_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = |name: &str, extra: &[&str]| {
        let path = dir.path().join(name);
        let mut args = vec![
            "simulate",
            "--preset",
            "energy-demo",
            "--speed",
            "237",
            "--duration",
            "0.05",
            "--error",
            "runout@sun,amplitude_um=5",
            "--out",
            path.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let o = common::gearscope(&args);
        assert!(o.status.success(), "{}", common::stderr(&o));
        std::fs::read(path).unwrap()
    };
    let (none, zero, some) = (
        out("none.csv", &[]),
        out("zero.csv", &["--friction", "0"]),
        out("some.csv", &["--friction", "0.06"]),
    );
    assert!(none == zero, "--friction 0 changed the run");
    assert!(none != some, "--friction 0.06 changed nothing");
    for (value, shown) in [("0.7", "[0, 0.5]"), ("-0.1", "[0, 0.5]"), ("nan", "NaN")] {
        let o = common::gearscope(&[
            "simulate",
            "--preset",
            "yang2017",
            "--speed",
            "237",
            "--duration",
            "0.01",
            "--out",
            "/dev/null",
            "--friction",
            value,
        ]);
        assert_eq!(o.status.code(), Some(2), "--friction {value}");
        let err = common::stderr(&o);
        assert!(
            err.contains("friction_coeff") && err.contains(shown),
            "--friction {value}: {err}"
        );
    }
    // A preset's key, checked the same way.
    let text = include_str!("../assets/presets/yang2017.toml")
        .replace("[mesh]", "[mesh]\nfriction_smoothing_pitch = 0.9");
    let err = GearSet::from_toml(&text, "test").unwrap_err().to_string();
    assert!(
        err.contains("mesh.friction_smoothing_pitch") && err.contains("(0, 0.5]"),
        "{err}"
    );
}
