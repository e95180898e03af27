//! Recordings as regression baselines: deterministic `.rrd` files and `gearscope compare`
//! on recordings and CSV outputs.

mod common;

use std::path::{Path, PathBuf};

use common::{gearscope, stderr};
use gearscope::compare::{self, Tolerance};

const RUN: [&str; 8] = [
    "--speed",
    "237",
    "--duration",
    "0.1",
    "--analyze-from",
    "0.05",
    "--animation-rate",
    "500",
];

fn record(dir: &Path, name: &str, breakage: &str) -> PathBuf {
    let out = dir.join(name);
    let mut args = vec![
        "record",
        "--breakage",
        breakage,
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(&RUN);
    let o = gearscope(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    out
}

fn compare_json(a: &Path, b: &Path, extra: &[&str]) -> (i32, serde_json::Value) {
    let mut args = vec![
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--json",
    ];
    args.extend_from_slice(extra);
    let o = gearscope(&args);
    let code = o.status.code().expect("exits");
    let json = serde_json::from_slice(&o.stdout).unwrap_or(serde_json::Value::Null);
    (code, json)
}

/// The same command twice gives recordings whose content, read back with the dataframe
/// API, is equal value for value and text for text (every entity, component, row and
/// time, row ids and the wall-clock properties left out as Rerun's comparison leaves
/// them); `gearscope compare` says so with exit 0 and zero tolerance.
#[test]
fn identical_runs_give_identical_recordings() {
    let dir = tempfile::tempdir().unwrap();
    let a = record(dir.path(), "a.rrd", "1");
    let b = record(dir.path(), "b.rrd", "1");
    let ta = compare::rrd::read(&a).unwrap();
    let tb = compare::rrd::read(&b).unwrap();
    // Everything the recorder writes is there: the signal, 6 stiffness series, the
    // gearbox transforms, the analysis and the run's documents.
    for (entity, _) in ta.series.keys() {
        assert!(
            !entity.starts_with("/__"),
            "properties are left out: {entity}"
        );
    }
    let has = |e: &str| ta.series.keys().any(|(x, _)| x == e);
    for e in [
        "/signal/ring_accel",
        "/mesh/sun_planet_1/stiffness",
        "/gearbox/planet_1",
        "/gearbox/contacts",
        "/analysis/spectrogram",
        "/run/parameters",
        "/run/validity",
    ] {
        assert!(has(e), "{e} missing from {:?}", ta.series.keys());
    }
    // 0.1 s at 40 kHz: 4000 signal rows.
    let sig = ta
        .series
        .iter()
        .find(|((e, _), _)| e == "/signal/ring_accel")
        .unwrap()
        .1;
    assert_eq!(sig.rows(), 4000);
    assert_eq!(ta.series, tb.series, "the two recordings' contents differ");
    assert_eq!(ta.parameters, tb.parameters);
    assert_eq!(ta.parameters["faults"], tb.parameters["faults"]);
    assert!(ta.parameters["recording id"].starts_with("gearscope-"));
    let (code, json) = compare_json(&a, &b, &["--rtol", "0"]);
    assert_eq!(code, 0, "{json}");
    assert_eq!(json["matches"], true);
    assert_eq!(json["series_differing"], 0);
}

/// p = 0.9 against p = 1: exit 1, `signal/ring_accel` named with its largest difference
/// (the break changes the signal by far more than 1e-9 relative), the faults named among
/// the differing parameters, and both verdicts given.
#[test]
fn a_changed_fault_is_found_and_located() {
    let dir = tempfile::tempdir().unwrap();
    let a = record(dir.path(), "p1.rrd", "1");
    let b = record(dir.path(), "p09.rrd", "0.9");
    let (code, json) = compare_json(&a, &b, &[]);
    assert_eq!(code, 1, "{json}");
    assert_eq!(json["matches"], false);
    let sig = json["series"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["entity"] == "/signal/ring_accel")
        .expect("signal/ring_accel compared");
    assert_eq!(sig["status"], "differs");
    assert_eq!(sig["rows_baseline"], 4000);
    let d = &sig["max_abs_diff"];
    let value = d["value"].as_f64().unwrap();
    // The largest difference is the difference of the two values it points at.
    let (b0, n0) = (d["baseline"].as_f64().unwrap(), d["new"].as_f64().unwrap());
    assert!((value - (n0 - b0).abs()).abs() <= 1e-12 * value, "{d}");
    assert!(value > 1e-3, "{d}");
    // Its time is on the 25-µs sample grid of the run.
    let t = d["key"].as_f64().unwrap();
    assert!((0.0..=0.1 + 1e-12).contains(&t), "{t}");
    assert!(((t * 40_000.0).round() - t * 40_000.0).abs() < 1e-6, "{t}");
    let params = json["parameters_differing"].as_array().unwrap();
    assert!(params.iter().any(|p| p["name"] == "faults"), "{params:?}");
    assert!(json["validity_baseline"].is_string() && json["validity_new"].is_string());
    // The text report names the series and the size of its largest difference.
    let o = gearscope(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let text = String::from_utf8_lossy(&o.stdout);
    let line = text
        .lines()
        .find(|l| l.contains("/signal/ring_accel"))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(
        line.starts_with("differs") && line.contains("largest |Δ|"),
        "{line}"
    );
    // A tolerance wider than every difference makes the numbers match; the texts (run
    // parameters, analysis) still differ.
    let tol = Tolerance {
        rtol: 0.0,
        atol: 1e30,
    };
    let r = compare::compare(
        &compare::rrd::read(&a).unwrap(),
        &compare::rrd::read(&b).unwrap(),
        tol,
    );
    let sig = r
        .series
        .iter()
        .find(|s| s.entity == "/signal/ring_accel")
        .unwrap();
    assert_eq!(sig.values_differing, 0);
    assert_eq!(sig.status, compare::Status::Match);
    assert!(!r.matches);
}

/// CSV outputs: two equal `simulate` runs match (exit 0); sweeps of other grids differ in
/// their parameters and rows (exit 1).
#[test]
fn csv_outputs_are_compared_column_by_column() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n);
    for name in ["a.csv", "b.csv"] {
        let o = gearscope(&[
            "simulate",
            "--speed",
            "237",
            "--breakage",
            "1",
            "--duration",
            "0.02",
            "--out",
            p(name).to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let (code, json) = compare_json(&p("a.csv"), &p("b.csv"), &["--rtol", "0"]);
    assert_eq!(code, 0, "{json}");
    // 9 columns of 800 rows.
    assert_eq!(json["series_compared"], 9);
    let t = json["series"].as_array().unwrap();
    assert!(t.iter().all(|s| s["rows_new"] == 800), "{json}");
    for (name, speeds) in [("s1.csv", "237"), ("s2.csv", "197")] {
        let o = gearscope(&[
            "sweep",
            "--breakage",
            "0,1",
            "--speed",
            speeds,
            "--duration",
            "0.1",
            "--out",
            p(name).to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let (code, json) = compare_json(&p("s1.csv"), &p("s2.csv"), &[]);
    assert_eq!(code, 1, "{json}");
    let params = json["parameters_differing"].as_array().unwrap();
    assert!(
        params
            .iter()
            .any(|x| x["name"] == "speeds_rpm" && x["baseline"] == "237" && x["new"] == "197"),
        "{params:?}"
    );
    assert!(
        json["validity_baseline"]
            .as_str()
            .unwrap()
            .starts_with("valid ")
    );
    let speed = t_series(&json, "speed_rpm");
    assert_eq!(speed["status"], "differs");
    assert_eq!(speed["max_abs_diff"]["value"], 40.0);
}

fn t_series<'a>(json: &'a serde_json::Value, column: &str) -> &'a serde_json::Value {
    json["series"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["component"] == column)
        .unwrap_or_else(|| panic!("no column {column}"))
}

/// Unreadable and incompatible files exit 2 and say why.
#[test]
fn unreadable_or_incompatible_files_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = record(dir.path(), "a.rrd", "0");
    let csv = dir.path().join("a.csv");
    std::fs::write(&csv, "time_s,x\n0,1\n").unwrap();
    let junk = dir.path().join("junk.rrd");
    std::fs::write(&junk, "not a recording").unwrap();
    // The same recording with its header's version bytes set to 0.35.0.
    let mut bytes = std::fs::read(&rrd).unwrap();
    bytes[4..8].copy_from_slice(&[0, 35, 0, 0]);
    let old = dir.path().join("old.rrd");
    std::fs::write(&old, bytes).unwrap();
    let missing = dir.path().join("missing.csv");
    for (a, b, says) in [
        (&rrd, &csv, "one is a recording (.rrd), the other a CSV"),
        (&rrd, &junk, "junk.rrd"),
        (&rrd, &old, "Rerun 0.36.3 and Rerun 0.35.0"),
        (&csv, &missing, "missing.csv"),
    ] {
        let o = gearscope(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains(says), "{}", stderr(&o));
    }
}
