//! The sweep, shards and merge, `reproduce --quick`, and their bad input.

mod common;

use common::{gearscope, stderr};
use gearscope::gearset::{GearSet, Sampling, SensorModel};
use gearscope::signal::BandChoice;
use gearscope::sweep::{Grid, Shard, SweepSettings, run_sweep};

fn short() -> SweepSettings {
    SweepSettings {
        duration_s: 0.6,
        analyze_from_s: 0.3,
        ..SweepSettings::paper()
    }
}

/// 2 × 2 grid of short runs: four rows in grid order (breakage-major), and the broken
/// tooth raises the RMS over the healthy gear at each speed.
#[test]
fn small_sweep_shape_order_and_fault_effect() {
    let gs = GearSet::load("yang2017").unwrap();
    let grid = Grid::new(vec![0.0, 1.0], vec![117.0, 237.0]).unwrap();
    let out = run_sweep(&gs, &grid, &short(), Shard::all(), 2, &|_| {}).unwrap();
    let (rows, failures) = (out.rows, out.failures);
    assert!(failures.is_empty(), "{failures:?}");
    let keys: Vec<(usize, f64, f64)> = rows
        .iter()
        .map(|r| (r.index, r.breakage, r.speed_rpm))
        .collect();
    assert_eq!(
        keys,
        vec![
            (0, 0.0, 117.0),
            (1, 0.0, 237.0),
            (2, 1.0, 117.0),
            (3, 1.0, 237.0)
        ]
    );
    for s in 0..2 {
        assert!(
            rows[2 + s].rms > rows[s].rms,
            "{:?} vs {:?}",
            rows[2 + s],
            rows[s]
        );
        // A 0.3-s window has 3.3-Hz bins: f_p lies within 2 bins of 3f_c (1.0 Hz away at
        // 237 rpm, 0.5 Hz at 117), so its amplitude is not reported as a number.
        assert!(rows[2 + s].env_fp.is_nan() && rows[s].env_fp.is_nan());
    }
    // Mean carrier speed: Table 3's 0.992 slip, already in 0.3–0.6 s (within 0.5 %).
    for r in &rows {
        assert!(
            (r.carrier_rpm_mean / r.speed_rpm - 0.992).abs() < 0.005,
            "{r:?}"
        );
    }
}

/// A point that fails (here: a speed outside the validated range, put in the grid
/// directly) does not lose the others.
#[test]
fn a_failed_point_does_not_lose_the_others() {
    let gs = GearSet::load("yang2017").unwrap();
    let grid = Grid {
        breakages: vec![0.5],
        speeds_rpm: vec![117.0, 2e6, 237.0],
    };
    let settings = SweepSettings {
        band: BandChoice::Fixed(1700.0, 2500.0),
        ..short()
    };
    let out = run_sweep(&gs, &grid, &settings, Shard::all(), 2, &|_| {}).unwrap();
    let (rows, failures) = (out.rows, out.failures);
    assert_eq!(rows.iter().map(|r| r.index).collect::<Vec<_>>(), vec![0, 2]);
    assert_eq!(failures.len(), 1);
    assert_eq!(failures[0].point.index, 1);
    assert!(
        failures[0].error.contains("--speed"),
        "{}",
        failures[0].error
    );
}

fn csv_rows(path: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(String::from)
        .collect()
}

/// Shards 0/2 and 1/2, merged, equal the unsharded sweep row for row (runs are
/// deterministic); JSON output has the documented keys.
#[test]
fn shard_and_merge_equal_the_unsharded_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let base = [
        "sweep",
        "--breakage",
        "0,1",
        "--speed",
        "117,237,317",
        "--duration",
        "0.5",
        "--analyze-from",
        "0.25",
    ];
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        let o = gearscope(&a);
        assert!(o.status.success(), "{a:?}: {}", stderr(&o));
    };
    let (all, s0, s1, merged, json) = (
        p("all.csv"),
        p("s0.csv"),
        p("s1.csv"),
        p("merged.csv"),
        p("all.json"),
    );
    run(&["--out", &all]);
    run(&["--shard", "0/2", "--out", &s0]);
    run(&["--shard", "1/2", "--out", &s1, "--jobs", "1"]);
    let o = gearscope(&["sweep", "merge", &s1, &s0, "--out", &merged]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        csv_rows(std::path::Path::new(&merged)),
        csv_rows(std::path::Path::new(&all))
    );
    assert_eq!(
        csv_rows(std::path::Path::new(&s0)).len(),
        1 + 3,
        "header + points 0, 2, 4"
    );
    let o = gearscope(&["sweep", "merge", &s0, &s1, "--out", &json]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let list = v.as_array().unwrap();
    assert_eq!(list.len(), 6);
    for key in [
        "breakage",
        "speed_rpm",
        "carrier_rpm_mean",
        "rms",
        "peak",
        "crest_factor",
        "kurtosis",
        "env_fp",
        "env_fp_minus_fc",
        "env_fp_plus_fc",
        "verdict",
        "contact_loss_max",
    ] {
        assert!(list[0].get(key).is_some(), "{key}");
    }
}

fn assert_usage(args: &[&str], needle: &str) {
    let o = gearscope(args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    assert!(
        e.contains(needle) && !e.contains("panicked"),
        "{args:?}: `{needle}` not in {e}"
    );
}

#[test]
fn bad_lists_shards_and_merges_exit_2() {
    assert_usage(&["sweep", "--breakage", ""], "--breakage is empty");
    assert_usage(&["sweep", "--breakage", "0,1.5"], "1.5");
    assert_usage(&["sweep", "--breakage", "0,0.5,0.5"], "twice");
    assert_usage(&["sweep", "--speed", "77,-5"], "-5");
    assert_usage(&["sweep", "--speed", "77,x"], "`x`");
    assert_usage(&["sweep", "--shard", "2/2"], "2/2");
    assert_usage(&["sweep", "--shard", "0/0"], "0/0");
    assert_usage(&["sweep", "--shard", "a/b"], "a/b");
    assert_usage(&["sweep", "--analyze-from", "6"], "--analyze-from");
    assert_usage(&["sweep", "--out", "/tmp/x.txt"], "--out");
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let mk = |speeds: &str, out: &str| {
        let o = gearscope(&[
            "sweep",
            "--breakage",
            "0",
            "--speed",
            speeds,
            "--duration",
            "0.1",
            "--analyze-from",
            "0.05",
            "--out",
            out,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    };
    let (a, b) = (p("a.csv"), p("b.csv"));
    mk("117", &a);
    mk("237", &b);
    assert_usage(
        &["sweep", "merge", &a, &b, "--out", &p("m.csv")],
        "grids differ",
    );
    assert_usage(
        &["sweep", "merge", &a, &a, "--out", &p("m.csv")],
        "appears in",
    );
    let v4 = p("v4.csv");
    std::fs::write(
        &v4,
        std::fs::read_to_string(&a)
            .unwrap()
            .replace("# gearscope-sweep v3", "# gearscope-sweep v4"),
    )
    .unwrap();
    assert_usage(
        &["sweep", "merge", &a, &v4, "--out", &p("m.csv")],
        "format versions differ",
    );
    let junk = p("junk.csv");
    std::fs::write(&junk, "time_s,x\n0,1\n").unwrap();
    assert_usage(
        &["sweep", "merge", &junk, "--out", &p("m.csv")],
        "not a gearscope sweep file",
    );
}

/// Every point of a diverging preset fails: the sweep still finishes, writes the failures
/// into the file and exits 1.
#[test]
fn failing_points_are_reported_and_the_sweep_exits_1() {
    let dir = tempfile::tempdir().unwrap();
    let preset = common::diverging_preset(dir.path());
    let out = dir.path().join("w.csv");
    let o = gearscope(&[
        "sweep",
        "--preset",
        preset.to_str().unwrap(),
        "--breakage",
        "0",
        "--speed",
        "77,117",
        "--duration",
        "0.01",
        "--analyze-from",
        "0.005",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("2 of 2 points failed"));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(
        text.lines().filter(|l| l.starts_with("# failed:")).count(),
        2,
        "{text}"
    );
}

/// `reproduce --quick` writes every figure (valid PNGs), the sweep table and a report
/// whose every claim has a verdict.
#[test]
fn reproduce_quick_writes_every_figure_and_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let o = gearscope(&["reproduce", "--quick", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "fig3_mesh_stiffness.png",
        "fig4_5_stiffness_breakage.png",
        "fig6a_rms_vs_breakage.png",
        "fig6b_rms_vs_speed.png",
        "fig7_waveforms.png",
        "fig8_spectra.png",
        "fig9_envelope.png",
        "fig9_envelope_auto_band.png",
    ] {
        let bytes = std::fs::read(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(bytes.len() > 10_000 && bytes.starts_with(b"\x89PNG"), "{f}");
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let claims: Vec<&str> = report
        .lines()
        .filter(|l| {
            l.starts_with("| ")
                && l.split('|')
                    .nth(1)
                    .is_some_and(|c| c.trim().parse::<u32>().is_ok())
                && l.contains(", ")
        })
        .collect();
    assert!(claims.len() >= 20, "{report}");
    for c in &claims {
        let verdict = c.split('|').nth(6).unwrap().trim();
        assert!(
            verdict.starts_with("reproduced")
                || verdict.starts_with("differs")
                || verdict.starts_with("unresolved"),
            "{c}"
        );
    }
    assert!(report.contains("Table 2") && report.contains("Table 3"));
    assert!(out.join("sweep.csv").exists());
}

/// p = 0 and 1 at 237 rpm for 1.6 s (1.3 s analysed, 5 revolutions), with indicators.
fn indicator_sweep(gs: &GearSet) -> gearscope::sweep::SweepOutcome {
    let grid = Grid::new(vec![0.0, 1.0], vec![237.0]).unwrap();
    let settings = SweepSettings {
        duration_s: 1.6,
        indicators: true,
        ..short()
    };
    run_sweep(gs, &grid, &settings, Shard::all(), 2, &|_| {}).unwrap()
}

/// `rows` written as a sweep CSV and read back: the file's text and what was read.
fn round_trip(rows: &[gearscope::sweep::SweepRow]) -> (String, gearscope::sweep::SweepFile) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.csv");
    let file = gearscope::sweep::SweepFile {
        version: gearscope::sweep::FORMAT_VERSION,
        settings: "indicators=true".into(),
        grid: "g".into(),
        shard: "0/1".into(),
        rows: rows.to_vec(),
        failures: Vec::new(),
    };
    gearscope::sweep::write_csv(&path, &file).unwrap();
    (
        std::fs::read_to_string(&path).unwrap(),
        gearscope::sweep::read_csv(&path).unwrap(),
    )
}

/// `indicators`: every row gets the TSA's condition indicators. At 237 rpm over 1.3 s
/// (5 revolutions) the broken tooth raises NA4 (the residual's kurtosis) above the healthy
/// gear's; the CSV round-trips them (11 `tsa_*` columns before `fault`); a window of
/// 0.3 s (1.2 revolutions) gives NaN and a warning that names the reason.
#[test]
fn sweep_indicators() {
    let gs = GearSet::load("yang2017").unwrap();
    let grid = Grid::new(vec![0.0, 1.0], vec![237.0]).unwrap();
    let out = indicator_sweep(&gs);
    let na4: Vec<f64> = out.rows.iter().map(|r| r.indicators.unwrap().na4).collect();
    assert!(na4.iter().all(|v| v.is_finite()), "{na4:?}");
    assert!(
        na4[1] > na4[0],
        "NA4 healthy {} vs broken {}",
        na4[0],
        na4[1]
    );
    let (text, back) = round_trip(&out.rows);
    assert_eq!(back.rows.len(), 2);
    for (a, b) in back.rows.iter().zip(&out.rows) {
        let (ia, ib) = (
            a.indicators.unwrap().values(),
            b.indicators.unwrap().values(),
        );
        assert!(
            ia.iter()
                .zip(ib)
                .all(|(x, y)| (x - y).abs() <= 1e-12 * y.abs())
        );
    }
    assert!(text.contains(",tsa_rms,tsa_peak,"), "{text}");
    let short_run = SweepSettings {
        indicators: true,
        ..short()
    };
    let out = run_sweep(&gs, &grid, &short_run, Shard::all(), 2, &|_| {}).unwrap();
    assert!(out.rows[0].indicators.unwrap().fm4.is_nan());
    assert!(
        out.warnings
            .iter()
            .any(|w| w.contains("indicators not computed") && w.contains("revolutions")),
        "{:?}",
        out.warnings
    );
}

/// With the housing sensor (`transfer-path`) the sweep's indicators separate the planets
/// (McFadden at the preset's sensor angle, as `analyze --planet-separation`): 11 columns a
/// planet after the TSA's, planet 1's NA4 raised by its broken tooth above the healthy
/// run's planet 1 (5.6 against 2.3–2.5 in the guide's 5-s acceptance run, sweeps.md), and the CSV
/// round-trips them to the digits written (1e-12 relative).
#[test]
fn sweep_planet_indicators() {
    let mut gs = GearSet::load("yang2017").unwrap();
    gs.sensor.model = SensorModel::TransferPath;
    gs.sensor.sampling = Sampling::Antialiased;
    let out = indicator_sweep(&gs);
    for r in &out.rows {
        assert_eq!(r.planet_indicators.len(), 3);
        assert!(r.planet_indicators.iter().all(|i| i.na4.is_finite()));
    }
    let na4 = |row: usize| out.rows[row].planet_indicators[0].na4;
    println!("planet 1 NA4: healthy {:.3}, broken {:.3}", na4(0), na4(1));
    assert!(
        na4(1) > na4(0),
        "planet 1 NA4 healthy {} vs broken {}",
        na4(0),
        na4(1)
    );
    let (text, back) = round_trip(&out.rows);
    assert!(text.contains(",tsa_slf,planet1_rms,"), "{text}");
    assert!(text.contains(",planet3_slf,fault"), "{text}");
    for (a, b) in back.rows.iter().zip(&out.rows) {
        assert_eq!(a.planet_indicators.len(), 3);
        for (pa, pb) in a.planet_indicators.iter().zip(&b.planet_indicators) {
            for (x, y) in pa.values().iter().zip(pb.values()) {
                assert!((x - y).abs() <= 1e-12 * y.abs(), "{x} vs {y}");
            }
        }
    }
}

/// `--error` templates: a sweep over a pin error's size (no fault of its own) carries each
/// point's load shares. At size 0 the planets share equally (the shares' floor: 1e-9 of
/// numerical noise over the window); under the linear contact law the run is linear in
/// the error and ΣF is set by the drive torque, so planet 1's excess share L₁ − 1 doubles
/// with the error within 1 % (measured: 2.3491 at 10 µm, 4.6986 at 20 µm on yang2017);
/// the CSV round-trips the shares, and the settings line names the template.
#[test]
fn an_error_template_sweeps_the_errors_size_and_rows_carry_load_shares() {
    let gs = GearSet::load("yang2017").unwrap();
    let grid = Grid::of_error_sizes(vec![0.0, 10.0, 20.0], vec![237.0]).unwrap();
    let settings = SweepSettings {
        fault_template: None,
        error_templates: vec!["pin@planet1,tangential_um={}".into()],
        ..short()
    };
    settings.check_templates(&gs, &grid).unwrap();
    let out = run_sweep(&gs, &grid, &settings, Shard::all(), 2, &|_| {}).unwrap();
    assert!(out.failures.is_empty(), "{:?}", out.failures);
    let rows = out.rows;
    assert_eq!(rows[1].errors, "pin@planet1,tangential_um=10,radial_um=0");
    assert_eq!(rows[1].fault, "");
    for l in &rows[0].load_share {
        assert!((l - 1.0).abs() < 1e-9, "{:?}", rows[0].load_share);
    }
    let excess = |r: &gearscope::sweep::SweepRow| r.load_share[0] - 1.0;
    let ratio = excess(&rows[2]) / excess(&rows[1]);
    assert!((ratio - 2.0).abs() < 0.02, "{ratio}");
    assert_eq!(rows[2].k_gamma, Some(rows[2].load_share[0]));
    let (text, back) = round_trip(&rows);
    assert!(
        text.contains(",load_share_planet3,k_gamma,fault\n"),
        "{text}"
    );
    for (a, b) in rows.iter().zip(&back.rows) {
        assert_eq!(a.load_share, b.load_share);
        assert_eq!(a.k_gamma, b.k_gamma);
    }
    // A template without `{}` and a fault template's range are named with their option.
    let bad = SweepSettings {
        error_templates: vec!["pin@planet1,tangential_um=3".into()],
        ..settings.clone()
    };
    assert_eq!(bad.check_templates(&gs, &grid).unwrap_err().0, "--error");
    assert_usage(
        &[
            "sweep",
            "--error",
            "pin@planet1,tangential_um={}",
            "--size",
            "0,x",
        ],
        "`x`",
    );
    assert_usage(
        &[
            "sweep",
            "--error",
            "pin@planet9,tangential_um={}",
            "--size",
            "0,5",
        ],
        "planet9",
    );
}
