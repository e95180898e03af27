//! End-to-end tests of the headless commands: outputs, and bad input (exit status 2).

use std::path::Path;
use std::process::Output;

mod common;
use common::{gearscope, stderr};

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("JSON")
}

#[test]
fn frequencies_json_has_the_documented_keys() {
    let v = json(&gearscope(&["frequencies", "--speed", "237", "--json"]));
    // 237 rpm: f_c = 3.95 Hz, f_m = 96 f_c = 379.2 Hz, f_p = f_m/35, f_s = f_c (1 + 96/27).
    let f = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k} in {v}"));
    assert!((f("carrier_hz") - 3.95).abs() < 1e-12);
    assert!((f("mesh_hz") - 379.2).abs() < 1e-9);
    assert!((f("planet_hz") - 379.2 / 35.0).abs() < 1e-9);
    assert!((f("sun_hz") - 3.95 * (1.0 + 96.0 / 27.0)).abs() < 1e-9);
    assert!((f("ratio") - 4.555_555).abs() < 1e-6);
}

#[test]
fn modes_json_has_the_documented_keys() {
    let v = json(&gearscope(&["modes", "--json"]));
    let rot = v["rotational_hz"].as_array().unwrap();
    let trans = v["translational_hz"].as_array().unwrap();
    assert_eq!((rot.len(), trans.len()), (6, 6));
    assert!(v["planet_hz"].as_array().unwrap().is_empty());
    assert!((rot[1].as_f64().unwrap() - 1334.0).abs() < 0.1);
}

#[test]
fn stiffness_csv_has_header_and_rate() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("k.csv");
    let o = gearscope(&[
        "stiffness",
        "--speed",
        "77",
        "--breakage",
        "1",
        "--duration",
        "0.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,k_sp1_n_per_m,k_sp2_n_per_m,k_sp3_n_per_m,k_rp1_n_per_m,k_rp2_n_per_m,k_rp3_n_per_m"
    );
    // 0.1 s at 40 kHz; the broken sun mesh of planet 1 reaches zero, planet 2 never does.
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4000);
    assert!((rows[1][0] - 25e-6).abs() < 1e-9);
    assert!(rows.iter().any(|r| r[1] == 0.0));
    assert!(rows.iter().all(|r| r[2] > 3e8));
}

#[test]
fn simulate_writes_csv_and_wav_with_the_same_signal() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let wav = dir.path().join("run.wav");
    for out in [&csv, &wav] {
        let o = gearscope(&[
            "simulate",
            "--speed",
            "237",
            "--breakage",
            "0.5",
            "--duration",
            "0.05",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    assert!(
        header.starts_with("time_s,signal_m_per_s2,carrier_speed_rpm,k_sp1_n_per_m"),
        "{header}"
    );
    let signal: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(signal.len(), 2000);
    let mut reader = hound::WavReader::open(&wav).unwrap();
    assert_eq!(reader.spec().sample_rate, 40_000);
    let w: Vec<f32> = reader.samples::<f32>().map(Result::unwrap).collect();
    assert_eq!(w.len(), 2000);
    // f32 in the WAV: equal to single precision.
    for (a, b) in signal.iter().zip(&w) {
        assert!((a - f64::from(*b)).abs() <= 1e-6 * a.abs().max(1.0));
    }
}

fn assert_usage_error(args: &[&str], needles: &[&str]) {
    let o = gearscope(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    let e = stderr(&o);
    for n in needles {
        assert!(e.contains(n), "{args:?}: `{n}` not in {e}");
    }
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn bad_values_exit_2_naming_option_value_and_range() {
    let out = "/tmp/gearscope-never-written.csv";
    assert_usage_error(
        &[
            "simulate",
            "--speed",
            "237",
            "--breakage",
            "1.5",
            "--out",
            out,
        ],
        &["--breakage", "1.5", "[0, 1]"],
    );
    assert_usage_error(
        &["simulate", "--speed", "-3", "--out", out],
        &["--speed", "-3", "(0, 100000]"],
    );
    assert_usage_error(
        &["simulate", "--speed", "237", "--planet", "4", "--out", out],
        &["--planet", "4", "1..=3"],
    );
    assert_usage_error(
        &["simulate", "--speed", "237", "--tooth", "36", "--out", out],
        &["--tooth", "36", "1..=35"],
    );
    assert_usage_error(
        &["simulate", "--speed", "237", "--dt", "0", "--out", out],
        &["--dt", "0", "> 0"],
    );
    assert_usage_error(
        &[
            "simulate",
            "--speed",
            "237",
            "--duration",
            "nan",
            "--out",
            out,
        ],
        &["--duration", "nan"],
    );
    assert_usage_error(
        &[
            "simulate",
            "--speed",
            "237",
            "--sample-rate",
            "30000",
            "--out",
            out,
        ],
        &["--sample-rate", "30000", "whole number"],
    );
    assert_usage_error(
        &["simulate", "--speed", "237", "--out", "/tmp/x.txt"],
        &["--out", ".csv or .wav"],
    );
    assert_usage_error(
        &["simulate", "--speed", "237", "--out", "/no/such/dir/x.csv"],
        &["/no/such/dir"],
    );
    assert_usage_error(
        &["frequencies", "--speed", "237", "--preset", "nope"],
        &["nope", "yang2017"],
    );
    assert!(!Path::new(out).exists());
}

#[test]
fn bad_presets_name_file_field_and_reason() {
    let dir = tempfile::tempdir().unwrap();
    let base = gearscope::gearset::BUILTIN[0].1;
    let cases = [
        (
            base.replace("planet = 0.66", "planet = -0.66"),
            vec!["mass_kg.planet", "-0.66"],
        ),
        (
            base.replace("profile_shift = true\n", ""),
            vec!["teeth.ring", "profile_shift"],
        ),
        (
            base.replace("contact_ratio = 1.24", "contact_ratio = 2.7"),
            vec!["geometry.contact_ratio", "2.5"],
        ),
        (base.replace("sun = 0.4\n", ""), vec!["sun"]),
        (
            base.replace("count = 3", "count = 2"),
            vec!["planets.count", "3..=12"],
        ),
        (base.replace("[teeth]", "[teeth]\nbogus = 1"), vec!["bogus"]),
    ];
    for (i, (text, needles)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&path, text).unwrap();
        let mut n = needles.clone();
        let p = path.to_str().unwrap();
        n.push(p);
        assert_usage_error(&["modes", "--preset", p], &n);
    }
}

/// A preset whose drive torque overflows the state: the run stops with the time and step,
/// exits 1, and the samples written so far are flushed and marked incomplete.
#[test]
fn diverging_run_is_reported_and_output_marked_incomplete() {
    let dir = tempfile::tempdir().unwrap();
    let preset = common::diverging_preset(dir.path());
    for ext in ["csv", "wav"] {
        let out = dir.path().join(format!("wild.{ext}"));
        let o = gearscope(&[
            "simulate",
            "--preset",
            preset.to_str().unwrap(),
            "--speed",
            "1000",
            "--duration",
            "0.01",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains("t = ") && e.contains("step"), "{e}");
        assert!(!e.contains("panicked"), "{e}");
        if ext == "csv" {
            let t = std::fs::read_to_string(&out).unwrap();
            assert!(
                t.lines().last().unwrap().starts_with("# incomplete:"),
                "{t}"
            );
        } else {
            assert!(hound::WavReader::open(&out).is_ok());
            assert!(gearscope::io::incomplete_marker(&out).exists());
        }
    }
}

/// Ctrl-C (SIGINT) stops a long run cleanly: exit 130, everything written so far is
/// flushed and marked incomplete, and a WAV stays valid.
#[test]
fn interrupted_run_keeps_its_output() {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["csv", "wav"] {
        let out = dir.path().join(format!("long.{ext}"));
        let o = common::interrupt_after(
            &[
                "simulate",
                "--speed",
                "237",
                "--duration",
                "120",
                "--out",
                out.to_str().unwrap(),
            ],
            1500,
        );
        assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
        assert!(stderr(&o).contains("interrupted at t = "), "{}", stderr(&o));
        if ext == "csv" {
            let t = std::fs::read_to_string(&out).unwrap();
            let last = t.lines().last().unwrap();
            assert!(last.starts_with("# incomplete: interrupted"), "{last}");
            assert!(
                t.lines().count() > 1000,
                "samples were written before the signal"
            );
        } else {
            let r = hound::WavReader::open(&out).unwrap();
            assert!(r.len() > 1000);
            assert!(gearscope::io::incomplete_marker(&out).exists());
        }
    }
}

#[test]
fn a_reader_that_stops_early_is_not_a_crash() {
    // `gearscope presets | head -0`: the read end is closed before the program writes
    // (dropped right after the spawn; the program needs milliseconds to start). It used
    // to panic on the broken pipe (status 101); now it ends quietly with status 0.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .arg("presets")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("runs");
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}
