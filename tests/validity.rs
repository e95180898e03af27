//! Model validity (issue 11): contact laws, the verdict of every run, parametric stability,
//! the fixed rig preset, honest line values and defaults that fit short runs.

mod common;

use common::{gearscope, stderr};
use gearscope::dynamics::{RunConfig, Simulation, Verdict, stability};
use gearscope::gearset::{BUILTIN, ContactModel, GearSet};
use gearscope::signal::Stats;
use gearscope::sweep::simulate_signal;

fn json_file(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A run at `rpm` with a broken tooth of size `p` on planet 1, tooth 1 (the paper's).
fn config(rpm: f64, p: f64) -> RunConfig {
    RunConfig::paper(rpm).with_breakage(0, 1, p)
}

/// Runs `gs` for `duration_s` from `from_s` on and returns the sensor RMS there and the
/// verdict.
fn run(
    gs: &GearSet,
    rpm: f64,
    p: f64,
    duration_s: f64,
    from_s: f64,
) -> (f64, gearscope::dynamics::Validity) {
    let run = simulate_signal(gs, &config(rpm, p), duration_s, from_s, |_| {}).unwrap();
    (Stats::of(&run.signal).rms, run.validity)
}

#[test]
fn rig2017_at_300_rpm_is_valid_and_settles_within_1_percent() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, summary) = (dir.path().join("rig.csv"), dir.path().join("rig.json"));
    let o = gearscope(&[
        "simulate",
        "--preset",
        "rig2017",
        "--speed",
        "300",
        "--out",
        csv.to_str().unwrap(),
        "--summary-json",
        summary.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("validity: valid"), "{}", stderr(&o));
    let j = json_file(&summary);
    assert_eq!(j["verdict"], "valid", "{j}");
    // Settled: the mean within 1 % of the set speed (the criterion).
    let ratio = j["speed_ratio"].as_f64().unwrap();
    assert!((ratio - 1.0).abs() < 0.01, "speed ratio {ratio}");
    for key in [
        "reasons",
        "carrier_rpm_mean",
        "speed_deviation_max",
        "reverses",
        "growth",
        "contact_loss_fraction",
        "contact_loss_max",
    ] {
        assert!(j.get(key).is_some(), "{key} missing in {j}");
    }
    assert_eq!(j["contact_loss_fraction"].as_array().unwrap().len(), 6);
}

#[test]
fn rig2017_with_the_printed_damping_is_invalid_and_exits_3() {
    // The rig's former Rayleigh pair (yang2017's, ζ ≈ 0.2 % at the first rotational mode).
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("rig.csv");
    let args = [
        "simulate",
        "--preset",
        "rig2017",
        "--speed",
        "300",
        "--alpha",
        "0.1256",
        "--beta",
        "2.12e-7",
        "--duration",
        "2",
        "--out",
        csv.to_str().unwrap(),
    ];
    let o = gearscope(&args);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("validity: invalid") && err.contains("carrier speed swings"),
        "{err}"
    );
    // The file is still written, and marked.
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        text.lines()
            .last()
            .unwrap()
            .starts_with("# validity: invalid: "),
        "{}",
        text.lines().last().unwrap()
    );
    let mut allowed = args.to_vec();
    allowed.push("--allow-invalid");
    let o = gearscope(&allowed);
    assert!(o.status.success(), "{}", stderr(&o));
    // And the stability analysis says why.
    let mut gs = GearSet::load("rig2017").unwrap();
    gs.damping.alpha_per_s = 0.1256;
    gs.damping.beta_s = 2.12e-7;
    let s = stability(&gs, 300.0, 1e-6).unwrap();
    assert!(!s.stable, "{s:?}");
}

#[test]
fn yang2017_is_stable_at_the_papers_seven_speeds() {
    let gs = GearSet::load("yang2017").unwrap();
    for rpm in [77.0, 117.0, 157.0, 197.0, 237.0, 277.0, 317.0] {
        let s = stability(&gs, rpm, 1e-6).unwrap();
        assert!(s.stable, "{rpm} rpm: {}", s.max_multiplier);
        // Damped: strictly inside the unit circle.
        assert!(s.max_multiplier < 1.0, "{rpm} rpm: {}", s.max_multiplier);
    }
}

#[test]
fn every_builtin_preset_is_stable_from_50_to_350_rpm() {
    for (name, _) in BUILTIN {
        let gs = GearSet::load(name).unwrap();
        for rpm in (50..=350).step_by(10) {
            let s = stability(&gs, f64::from(rpm), 1e-6).unwrap();
            assert!(s.stable, "{name} at {rpm} rpm: {}", s.max_multiplier);
        }
    }
}

#[test]
fn separation_at_237_rpm_reports_its_contact_loss_and_rattles_with_the_papers_damping() {
    // With the paper's damping (ζ ≈ 0.3 % in the mesh modes) and no back flank (unlimited
    // free play), the planet with the broken tooth rattles: the verdict must say so.
    // The rattling is chaotic: two runs whose carrier-frame rotations differ by 1e-15
    // (libm's `sin_cos` and the turned pair of `kernel/rotation.rs`) are 1e-3 rpm apart
    // in carrier speed after 0.03 s and 10 rpm after 0.14 s; one swings 120–335 rpm for
    // the 3 s, the other reverses the carrier after 0.8 s and runs away (the load torque
    // −T_s (θ̇_c/Ω)² keeps its sign when the carrier turns backwards) until the state is
    // NaN at 1.0972 s (docs/guide/src/validity.md). Either way the run must not pass for a
    // result: an invalid verdict that names the swing, or the divergence error with its
    // time.
    let mut gs = GearSet::load("yang2017").unwrap();
    gs.mesh.contact.model = ContactModel::Separation;
    match simulate_signal(&gs, &config(237.0, 1.0), 3.0, 1.0, |_| {}) {
        Ok(r) => {
            let v = r.validity;
            assert_eq!(v.contact, "separation");
            assert_eq!(v.contact_loss_fraction.len(), 6);
            assert_eq!(v.verdict, Verdict::Invalid, "{:?}", v.reasons);
            assert!(v.reasons.iter().any(|r| r.contains("carrier speed swings")));
        }
        Err(e) => assert!(
            e.contains("diverged (NaN/Inf) at t = ") && e.contains("the gear set ran away"),
            "{e}"
        ),
    }
    // With realistic mesh damping (β = 2e-6 s: ζ ≈ 3 % at the mesh modes) the same run is
    // valid, in the reproduced Fig. 6's range (4.0–414 m/s², docs/reproduction/sweep.csv),
    // and loses contact in about a third of the steps (31.2 % at dt = 1 µs, 31.9 % at
    // 0.5 µs: the band allows for that and for the window).
    gs.damping.beta_s = 2e-6;
    let (rms, v) = run(&gs, 237.0, 1.0, 3.0, 1.0);
    assert_eq!(v.verdict, Verdict::Valid, "{:?}", v.reasons);
    assert!((4.0..=414.0).contains(&rms), "RMS {rms}");
    assert!(
        (0.25..=0.40).contains(&v.contact_loss_max),
        "{}",
        v.contact_loss_max
    );
}

#[test]
fn short_sweep_reports_nan_instead_of_three_equal_lines() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.json");
    let o = gearscope(&[
        "sweep",
        "--breakage",
        "0,1",
        "--speed",
        "77,237",
        "--duration",
        "1.2",
        "--analyze-from",
        "0.4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = json_file(&out);
    let row = rows
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["breakage"] == 1.0 && r["speed_rpm"] == 77.0)
        .unwrap();
    // 0.8 s window: 1.25 Hz; f_p and f_p ± f_c are 1.27 Hz apart at 77 rpm.
    for key in ["env_fp", "env_fp_minus_fc", "env_fp_plus_fc"] {
        assert!(row[key].is_null(), "{key} = {} in {row}", row[key]);
    }
    let err = stderr(&o);
    assert!(
        err.contains("not resolved") && err.contains("needs a resolution"),
        "{err}"
    );
    for r in rows.as_array().unwrap() {
        assert!(r["verdict"].is_string() && r["contact_loss_max"].is_number());
    }
}

#[test]
fn every_command_runs_at_50_ms_with_its_defaults() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let (csv, rrd, sw, st) = (p("a.csv"), p("a.rrd"), p("s.csv"), p("k.csv"));
    let runs: [&[&str]; 5] = [
        &[
            "simulate",
            "--speed",
            "237",
            "--duration",
            "0.05",
            "--out",
            &csv,
        ],
        &[
            "record",
            "--speed",
            "237",
            "--duration",
            "0.05",
            "--out",
            &rrd,
        ],
        &[
            "sweep",
            "--breakage",
            "0",
            "--speed",
            "237",
            "--duration",
            "0.05",
            "--out",
            &sw,
        ],
        &[
            "stiffness",
            "--speed",
            "237",
            "--duration",
            "0.05",
            "--out",
            &st,
        ],
        &["analyze", "--input", &csv],
    ];
    // `record` exists only with the `record` feature (Rerun).
    for args in runs
        .iter()
        .filter(|a| cfg!(feature = "record") || a[0] != "record")
    {
        let o = gearscope(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    }
    // 0.05 s is start-up only (t0 = 0.13 s at 237 rpm): a warning, never a silent valid.
    let o = gearscope(runs[0]);
    assert!(stderr(&o).contains("validity: warning"), "{}", stderr(&o));
    assert!(stderr(&o).contains("first 20 %"), "{}", stderr(&o));
}

#[cfg(feature = "record")]
#[test]
fn record_accepts_a_short_run_with_its_default_window() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("r.rrd");
    let o = gearscope(&[
        "record",
        "--speed",
        "237",
        "--duration",
        "0.3",
        "--out",
        rrd.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("analysing from 0.06 s"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn contact_laws_only_switch_the_stiffness_off_and_backlash_needs_a_width() {
    use gearscope::mesh::MeshKind;
    // Start-up of the p = 1 run: the zero-stiffness stretches let the teeth part.
    for model in [ContactModel::Separation, ContactModel::Backlash] {
        let mut gs = GearSet::load("yang2017").unwrap();
        gs.mesh.contact.model = model;
        gs.mesh.contact.sun_backlash_m = 20e-6;
        gs.mesh.contact.ring_backlash_m = 20e-6;
        let config = config(237.0, 1.0);
        let mut sim = Simulation::new(&gs, &config);
        let (mut opened, mut other, mut checks) = (0, 0, 0);
        while sim.time_s() < 0.5 {
            let s = sim.next_sample().unwrap();
            let q = sim.state().displacement.to_vec();
            for (j, &kj) in s.mesh_stiffness_n_per_m().iter().enumerate() {
                let (kind, p) = if j < 3 {
                    (MeshKind::Sun, j)
                } else {
                    (MeshKind::Ring, j - 3)
                };
                // The geometric stiffness at the state the step ended in (the step used the
                // one at its predictor: they differ only where a pair enters or leaves in
                // between, a few steps in a thousand at most).
                let geometric = sim.mesh_model().stiffness(kind, p, q[9 + 3 * p + 2]);
                checks += 1;
                if kj == 0.0 && geometric > 0.0 {
                    opened += 1;
                } else if (kj - geometric).abs() > 1e-4 * geometric {
                    // The parabola moves by ~1e-7 between predictor and end; more than
                    // 1e-4 is a pair entering or leaving in between (or a bug).
                    other += 1;
                }
            }
        }
        // Only on or off: never a stiffness of its own.
        assert!(
            other * 1000 <= checks,
            "{model:?}: {other} of {checks} changed"
        );
        assert!(opened > 0, "{model:?}: no mesh ever opened");
    }
    let o = gearscope(&[
        "simulate",
        "--speed",
        "237",
        "--contact",
        "backlash",
        "--duration",
        "0.01",
        "--out",
        "/tmp/never.csv",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("backlash_um"), "{}", stderr(&o));
}

/// The issue's `separation` runs that end in NaN (p = 1, 237 rpm: at 0.91 s with dt =
/// 0.25 µs, at 1.27 s with 2.5 µs) say why: the gear set ran away — every mesh open and
/// the carrier thousands of rpm from its set speed (turned backwards, the load torque
/// −T_s (θ̇_c/Ω)² keeps its sign and drives it on) — physics, not the step. The run is
/// chaotic (the time it ends depends on the last bit of every step), so a build whose
/// run stays finite over the window must at least be invalid; one that ends in NaN must
/// name the run-away, never the step.
#[test]
fn a_separation_run_that_ends_in_nan_names_the_run_away() {
    let mut gs = GearSet::load("yang2017").unwrap();
    gs.mesh.contact.model = ContactModel::Separation;
    for (dt_s, duration_s) in [(2.5e-7, 1.0), (2.5e-6, 1.4)] {
        let config = RunConfig {
            dt_s,
            ..config(237.0, 1.0)
        };
        match simulate_signal(&gs, &config, duration_s, 0.2, |_| {}) {
            Ok(r) => assert_eq!(r.validity.verdict, Verdict::Invalid, "dt {dt_s}"),
            Err(e) => assert!(
                e.contains("the gear set ran away (physics, not the step)")
                    && e.contains("every mesh was open"),
                "dt {dt_s}: {e}"
            ),
        }
    }
}
