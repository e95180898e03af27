//! Sensor models and sampling (issue 12): the planetary symmetry rule of McFadden & Smith
//! (1985) on the healthy, sequentially phased rig2017, for both sensors with antialiased
//! sampling; the aliasing that point sampling adds; what a broken planet tooth adds.

use gearscope::dynamics::{RunConfig, Sample, Simulation};
use gearscope::gearset::{GearSet, Kinematics, Sampling, SensorModel};
use gearscope::signal::line_amplitude;

/// rig2017 at 300 rpm with β = 2e-6 (stable there), both sensors, `sampling`.
fn rig(sampling: Sampling) -> GearSet {
    let mut gs = GearSet::load("rig2017").unwrap();
    gs.damping.beta_s = 2e-6;
    gs.sensor.model = SensorModel::Both;
    gs.sensor.sampling = sampling;
    gs
}

/// 3 s at 300 rpm; the samples after 1 s (the start-up dropped).
fn run(gs: &GearSet, breakage: f64) -> Vec<Sample> {
    let config = RunConfig::paper(300.0).with_breakage(0, 1, breakage);
    config.validate(gs).unwrap();
    let mut sim = Simulation::new(gs, &config);
    (0..120_000)
        .map(|_| sim.next_sample().unwrap())
        .filter(|s| s.time_s > 1.0)
        .collect()
}

/// The lines f_m + k f_c, k = -1..=2 (f_m at the model's mesh rate, f_c from the mean
/// carrier speed), of the ring sensor and the transfer path.
fn lines(gs: &GearSet, s: &[Sample]) -> [[f64; 4]; 2] {
    let rpm = s.iter().map(|x| x.carrier_speed_rpm).sum::<f64>() / s.len() as f64;
    let k = Kinematics::new(gs, rpm).at_model_mesh_rate(gs);
    let at = |f: fn(&Sample) -> f64| {
        // The lines are f_c = 5 Hz apart, ten resolutions of the 2-s window.
        let x: Vec<f64> = s.iter().map(f).collect();
        std::array::from_fn(|j| {
            line_amplitude(&x, 40_000.0, k.mesh_hz + (j as f64 - 1.0) * k.carrier_hz)
        })
    };
    [at(|x| x.signal_m_per_s2), at(|x| x.transfer_path_m_per_s2)]
}

#[test]
fn healthy_rig_obeys_the_symmetry_rule_when_antialiased() {
    // z_r = 67, N = 3: the allowed lines near f_m are 66 f_c = f_m − f_c and 69 f_c =
    // f_m + 2 f_c; f_m and f_m + f_c are forbidden. The requirement: forbidden
    // lines at least 20× below the allowed neighbours, here the stronger of the two (the
    // ring sensor hears 69 f_c only at 4e-7 m/s², as faintly as the forbidden lines;
    // measured: f_m 1.1e-6 against f_m − f_c 0.135 m/s²).
    let gs = rig(Sampling::Antialiased);
    let s = run(&gs, 0.0);
    for (name, [below, fm, above, allowed2]) in ["ring", "transfer path"].iter().zip(lines(&gs, &s))
    {
        eprintln!(
            "{name}: f_m-f_c {below:.4e}, f_m {fm:.4e}, f_m+f_c {above:.4e}, f_m+2f_c {allowed2:.4e}"
        );
        let allowed = below.max(allowed2);
        assert!(
            allowed > 1e-4,
            "{name}: the allowed lines are there: {below} {allowed2}"
        );
        assert!(
            fm * 20.0 < allowed && above * 20.0 < allowed,
            "{name}: forbidden f_m {fm:.3e}, f_m+f_c {above:.3e} vs allowed {allowed:.3e}"
        );
    }
}

#[test]
fn point_sampling_aliases_onto_the_mesh_lines() {
    // The paper's scheme (every 25th step, no filter) folds content near multiples of
    // 40 kHz onto the mesh lines: the forbidden f_m is then within a factor 10 of the
    // allowed f_m − f_c on the ring sensor (the issue measured 0.094 against 0.123 m/s²).
    let gs = rig(Sampling::Point);
    let s = run(&gs, 0.0);
    let [ring, tp] = lines(&gs, &s);
    eprintln!("point: ring {ring:?}, transfer path {tp:?}");
    let [below, fm, _, _] = ring;
    assert!(
        fm * 10.0 > below,
        "aliased f_m {fm:.3e} vs f_m-f_c {below:.3e}"
    );
}

#[test]
fn a_broken_planet_tooth_adds_sidebands_at_every_carrier_multiple() {
    // A tooth on one planet breaks the 1/N-revolution symmetry: the forbidden f_m and
    // f_m + f_c come back, each at least 100× its healthy value (measured here: ring
    // f_m 1.1e-6 → 2.6e-3, f_m + f_c 1.0e-7 → 0.24; transfer path 5.4e-6 → 0.12 and
    // 6.0e-6 → 1.7 m/s²), and f_m + f_c within 5× of f_m − f_c.
    let gs = rig(Sampling::Antialiased);
    let healthy = lines(&gs, &run(&gs, 0.0));
    let broken = lines(&gs, &run(&gs, 1.0));
    for ((name, h), b) in ["ring", "transfer path"].iter().zip(healthy).zip(broken) {
        eprintln!("broken {name}: {b:?} (healthy {h:?})");
        assert!(
            b[1] > 100.0 * h[1] && b[2] > 100.0 * h[2],
            "{name}: {b:?} vs {h:?}"
        );
        assert!(b[2] * 5.0 > b[0], "{name}: {b:?}");
    }
}

mod common;

#[test]
fn bad_sensor_and_profile_values_exit_2_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.csv");
    let out = out.to_str().unwrap();
    for (args, needle) in [
        (vec!["--speed-profile", "0:77,0:100"], "times must increase"),
        (vec!["--speed-profile", "0:77,5:0"], "(0, 100000]"),
        (vec!["--speed-profile", "0:-77"], "(0, 100000]"),
        (vec!["--speed", "237", "--sensor-angle", "360"], "[0, 360)"),
        (vec!["--speed", "237", "--sensor-angle", "-5"], "[0, 360)"),
        (vec!["--speed", "237", "--sensor-width", "70"], "(0, 60]"),
        (
            vec!["--speed", "237", "--speed-profile", "0:77,1:100"],
            "cannot be used with",
        ),
        (
            vec!["--speed", "237", "--sampling", "smooth"],
            "antialiased",
        ),
        (
            vec!["--speed", "237", "--mesh-force", "viscous"],
            "total, elastic",
        ),
    ] {
        let mut all = vec!["simulate", "--duration", "0.01", "--out", out];
        all.extend(&args);
        let o = common::gearscope(&all);
        let e = common::stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains(needle), "{args:?}: {e}");
    }
}

#[test]
fn simulate_writes_both_sensors_and_follows_a_profile() {
    // --sensor both: both columns; the carrier follows a 230 → 250 rpm ramp (the start-up
    // from rest takes ~0.1 s, so the speed reached is checked on the last 0.1 s).
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.csv");
    let o = common::gearscope(&[
        "simulate",
        "--speed-profile",
        "0:230,0.6:250",
        "--duration",
        "0.6",
        "--sensor",
        "both",
        "--sampling",
        "antialiased",
        "--allow-invalid",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let header = text.lines().next().unwrap();
    assert!(
        header.starts_with("time_s,signal_m_per_s2,transfer_path_m_per_s2,carrier_speed_rpm,"),
        "{header}"
    );
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 24_000);
    let late: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] > 0.5).collect();
    let mean_rpm = late.iter().map(|r| r[3]).sum::<f64>() / late.len() as f64;
    // The set speed over 0.5–0.6 s averages 248.3 rpm; the paper's carrier runs 0.8 %
    // below its set speed (Table 3), and a ramp adds a small lag: within 2 %.
    assert!((mean_rpm / 248.33 - 1.0).abs() < 0.02, "{mean_rpm}");
    assert!(late.iter().all(|r| r[1].is_finite() && r[2].is_finite()));
}

#[test]
fn campbell_draws_a_run_up_and_lists_its_crossings() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("up.csv");
    let png = dir.path().join("c.png");
    let o = common::gearscope(&[
        "simulate",
        "--speed-profile",
        "0:230,0.8:246",
        "--duration",
        "0.8",
        "--allow-invalid",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let o = common::gearscope(&[
        "campbell",
        "--input",
        csv.to_str().unwrap(),
        "--segment",
        "2048",
        "--json",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // 7 f_m meets the 2662.8 Hz mode at 60 · 2662.78 / (7 · 96) = 237.7 rpm, inside the
    // speeds the ramp reaches (the printed Table 2 value, to the model's 0.002 %).
    let hit = j["crossings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["order"] == 7 && (c["mode_hz"].as_f64().unwrap() - 2662.8).abs() < 1.0)
        .unwrap_or_else(|| panic!("{j}"));
    assert!(
        (hit["speed_rpm"].as_f64().unwrap() - 237.74).abs() < 0.05,
        "{hit}"
    );
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000);
    // No speed column: a clear error, status 2.
    let plain = dir.path().join("plain.csv");
    std::fs::write(&plain, "time_s,x\n0,1\n0.001,2\n").unwrap();
    let o = common::gearscope(&[
        "campbell",
        "--input",
        plain.to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        common::stderr(&o).contains("carrier_speed_rpm"),
        "{}",
        common::stderr(&o)
    );
}
