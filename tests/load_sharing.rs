//! Load sharing between the planets (issue 39): a floating sun centres itself among three
//! planets whatever their pin errors, four planets share unequally, a supported sun's
//! shares move linearly with a pin error, the run's mean agrees with the quasi-static
//! solution, and the command's JSON.

use gearscope::dynamics::load_sharing::quasi_static;
use gearscope::gearset::GearSet;
use gearscope::gearset::errors::add_specs;

mod common;

fn gear_set(preset: &str, floating_sun: bool, specs: &[&str]) -> GearSet {
    let mut gs = GearSet::load(preset).unwrap();
    if floating_sun {
        gs.bearings_n_per_m.0.sun = 0.0;
    }
    let specs: Vec<String> = specs.iter().map(|s| s.to_string()).collect();
    add_specs(&mut gs, &specs).unwrap();
    gs
}

#[test]
fn a_floating_sun_shares_equally_among_three_planets_whatever_the_pins() {
    let gs = gear_set(
        "yang2017",
        true,
        &[
            "pin@planet1,tangential_um=0.2,radial_um=-0.1",
            "pin@planet3,tangential_um=-0.15",
        ],
    );
    let (_, share) = quasi_static(&gs, 237.0).unwrap();
    eprintln!("floating sun, N = 3: {share:?}");
    // Three forces 120° apart balance the sun only when equal (the 1e-3).
    for l in &share.load_share {
        assert!((l - 1.0).abs() < 1e-3, "{share:?}");
    }
    // Not a trivial pass: the same pins with the sun on its bearing share unequally.
    let held = gear_set(
        "yang2017",
        false,
        &[
            "pin@planet1,tangential_um=0.2,radial_um=-0.1",
            "pin@planet3,tangential_um=-0.15",
        ],
    );
    let (_, held) = quasi_static(&held, 237.0).unwrap();
    assert!(held.k_gamma > 1.01, "{held:?}");
}

#[test]
fn four_planets_on_a_floating_sun_do_not_share_equally() {
    // yang2017 with a fourth planet and a 28-tooth sun ((28 + 96)/4 = 31: four equally
    // spaced planets assemble).
    let text = std::fs::read_to_string("assets/presets/yang2017.toml").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("four.toml");
    let text = text
        .replacen("count = 3 ", "count = 4 ", 1)
        .replacen("sun = 27", "sun = 28", 1);
    std::fs::write(&path, &text).unwrap();
    let gs = gear_set(
        path.to_str().unwrap(),
        true,
        &["pin@planet1,tangential_um=1"],
    );
    assert_eq!(gs.planet_count(), 4);
    let (_, share) = quasi_static(&gs, 237.0).unwrap();
    eprintln!("floating sun, N = 4: {share:?}");
    assert!(share.k_gamma > 1.05, "{share:?}");
    let healthy = gear_set(path.to_str().unwrap(), true, &[]);
    let (_, h) = quasi_static(&healthy, 237.0).unwrap();
    assert!((h.k_gamma - 1.0).abs() < 1e-9, "{h:?}");
}

#[test]
fn shares_move_linearly_with_a_pin_error_and_the_run_agrees() {
    let share = |t: f64| {
        let spec = format!("pin@planet1,tangential_um={t}");
        quasi_static(&gear_set("yang2017", false, &[&spec]), 237.0)
            .unwrap()
            .1
            .load_share
    };
    let (zero, once, twice) = (share(0.0), share(0.05), share(0.1));
    for n in 0..3 {
        let (d1, d2) = (once[n] - zero[n], twice[n] - zero[n]);
        // A linear solve: linear to rounding.
        assert!(
            (d2 - 2.0 * d1).abs() < 1e-9 * d1.abs().max(1e-12),
            "planet {n}: {d1} {d2}"
        );
    }
    assert!(once[0] > 1.01, "the pinned planet carries more: {once:?}");
    // The command: quasi-static and over a run (the run's mean sun-mesh forces at the
    // same load, within 1 % of the static shares: the mean of the dynamic response is
    // the static one but for the stiffness variation's own mean effect).
    let o = common::gearscope(&[
        "load-sharing",
        "--speed",
        "237",
        "--error",
        "pin@planet1,tangential_um=0.05",
        "--duration",
        "1",
        "--json",
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let q: Vec<f64> = v["load_share"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let m: Vec<f64> = v["run"]["load_share_mean"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    eprintln!(
        "quasi-static {q:?}, run mean {m:?}, k_gamma {}",
        v["k_gamma"]
    );
    for n in 0..3 {
        assert!((q[n] - once[n]).abs() < 1e-12);
        assert!(
            (m[n] / q[n] - 1.0).abs() < 0.01,
            "planet {n}: run {} vs static {}",
            m[n],
            q[n]
        );
    }
    assert_eq!(
        v["k_gamma"].as_f64().unwrap(),
        q.iter().copied().fold(f64::MIN, f64::max)
    );
}

#[test]
fn a_floating_sun_runs_modes_simulate_and_load_sharing() {
    let text = std::fs::read_to_string("assets/presets/yang2017.toml").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("floating.toml");
    let text = text.replacen("sun = 1e8", "sun = 0.0", 1);
    assert!(text.contains("sun = 0.0"));
    std::fs::write(&path, &text).unwrap();
    let p = path.to_str().unwrap();
    let out = dir.path().join("x.csv");
    for args in [
        vec!["modes", "--preset", p],
        vec![
            "simulate",
            "--preset",
            p,
            "--speed",
            "237",
            "--duration",
            "0.2",
            "--out",
            out.to_str().unwrap(),
        ],
        vec![
            "load-sharing",
            "--preset",
            p,
            "--error",
            "pin@planet2,radial_um=0.1",
        ],
    ] {
        let o = common::gearscope(&args);
        assert!(o.status.success(), "{args:?}: {}", common::stderr(&o));
    }
}

/// `simulate --summary-json` carries the run's load shares for a gear set with errors
/// (the mean shares sum to N: they are N F_n / ΣF, to rounding), and a perfect gear set's
/// summary is as before (no `load_share` key).
#[test]
fn the_summary_json_carries_the_load_shares_of_a_realistic_run() {
    let dir = tempfile::tempdir().unwrap();
    let path = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let run = |extra: &[&str]| {
        let (out, json) = (path("x.csv"), path("s.json"));
        let mut args = vec![
            "simulate",
            "--speed",
            "237",
            "--duration",
            "0.6",
            "--analyze-from",
            "0.3",
            "--summary-json",
            &json,
            "--out",
            &out,
        ];
        args.extend(extra);
        let o = common::gearscope(&args);
        assert!(o.status.success(), "{}", common::stderr(&o));
        let text = std::fs::read_to_string(&json).unwrap();
        serde_json::from_str::<serde_json::Value>(&text).unwrap()
    };
    let j = run(&["--error", "pin@planet1,tangential_um=2"]);
    let mean: Vec<f64> = j["load_share"]["mean"]["load_share"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(mean.len(), 3);
    assert!(mean[0] > 1.05, "{mean:?}");
    assert!((mean.iter().sum::<f64>() - 3.0).abs() < 1e-9, "{mean:?}");
    assert!(j["load_share"]["peak"]["k_gamma"].as_f64().unwrap() > 0.0);
    assert!(run(&[]).get("load_share").is_none());
}
