//! `simulate --check-convergence`: the same run at dt/2 against the run (issue 42's
//! convergence check), on the cases of the table.

mod common;

/// The summary JSON of a 2-s run at 237 rpm analysed from 1 s (the window),
/// with `--check-convergence` and `extra`.
fn convergence(extra: &[&str]) -> (serde_json::Value, String) {
    let dir = tempfile::tempdir().unwrap();
    let (out, json) = (dir.path().join("x.csv"), dir.path().join("s.json"));
    let (out, json) = (out.to_str().unwrap(), json.to_str().unwrap());
    let mut args = vec![
        "simulate",
        "--speed",
        "237",
        "--duration",
        "2",
        "--analyze-from",
        "1",
        "--check-convergence",
        "--allow-invalid",
        "--summary-json",
        json,
        "--out",
        out,
    ];
    args.extend(extra);
    let o = common::gearscope(&args);
    let e = common::stderr(&o);
    assert!(o.status.success(), "{e}");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    (j, e)
}

/// yang2017 healthy, linear law: halving the paper's 1 µs moves the RMS and the five
/// strongest lines by less than the 1 % tolerance (the table: +0.64 % RMS and
/// 0.9 % lines from 1 µs to 0.25 µs, so about two thirds of that from 1 to 0.5 µs at first
/// order), so it is converged and the verdict is unchanged; the `backlash` case (50 µm,
/// p = 1: −9.2 % RMS from 1 to 0.25 µs) is not, and the verdict warns with the numbers.
#[test]
fn the_linear_healthy_run_converges_and_the_backlash_run_does_not() {
    let (healthy, _) = convergence(&[]);
    let c = &healthy["convergence"];
    assert_eq!(c["dt_s"].as_f64(), Some(5e-7));
    assert!(c["rms_change"].as_f64().unwrap().abs() < 0.01, "{c}");
    assert!(c["lines_change_max"].as_f64().unwrap() < 0.01, "{c}");
    assert_eq!(c["converged"], true);
    assert_eq!(c["lines_hz"].as_array().unwrap().len(), 5);
    let (rattle, e) = convergence(&[
        "--contact",
        "backlash",
        "--backlash-um",
        "50",
        "--breakage",
        "1",
    ]);
    let c = &rattle["convergence"];
    assert_eq!(c["converged"], false, "{c}");
    assert!(
        c["rms_change"].as_f64().unwrap().abs() > 0.01
            || c["lines_change_max"].as_f64().unwrap() > 0.01
    );
    assert_ne!(rattle["verdict"], "valid");
    assert!(
        e.contains("NOT converged") && e.contains("not converged in the step"),
        "{e}"
    );
}

/// `record` and `sweep` run the same check as `simulate`: on one case (p = 1, 0.5 s,
/// analysed from 0.1 s) all three report the same numbers, to the bit (the same runs and
/// the same window: nothing of the check is command-specific); the sweep's CSV carries
/// them as columns that `sweep merge` reads back (without `lines_hz`, which only the JSON
/// has), and its row's verdict has the warning where the case did not converge.
#[test]
fn record_and_sweep_check_the_same_numbers_as_simulate() {
    let dir = tempfile::tempdir().unwrap();
    let path = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let case = [
        "--speed",
        "237",
        "--duration",
        "0.5",
        "--analyze-from",
        "0.1",
    ];
    let run = |cmd: &str, out: &str, json: &str| {
        let mut args = vec![cmd];
        args.extend(case);
        args.extend([
            "--breakage",
            "1",
            "--check-convergence",
            "--summary-json",
            json,
            "--out",
            out,
        ]);
        let o = common::gearscope(&args);
        assert!(o.status.success(), "{}", common::stderr(&o));
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
        j["convergence"].clone()
    };
    let simulated = run("simulate", &path("s.csv"), &path("s.json"));
    let recorded = run("record", &path("r.rrd"), &path("r.json"));
    assert_eq!(simulated, recorded);
    let number = |c: &serde_json::Value, k: &str| c[k].as_f64().unwrap();
    assert!(number(&simulated, "rms_change").is_finite(), "{simulated}");
    let mut args = vec!["sweep", "--size", "1", "--check-convergence"];
    args.extend(case);
    let csv = path("sweep.csv");
    args.extend(["--out", &csv]);
    let o = common::gearscope(&args);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.contains("check_convergence=true"), "{text}");
    assert!(
        text.contains(",conv_dt_s,rms_change,lines_change_max,converged,fault"),
        "{text}"
    );
    let merged = path("merged.json");
    let o = common::gearscope(&["sweep", "merge", &csv, "--out", &merged]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let rows: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&merged).unwrap()).unwrap();
    let swept = &rows[0]["convergence"];
    for k in ["dt_s", "rms_change", "lines_change_max"] {
        assert_eq!(
            number(swept, k),
            number(&simulated, k),
            "{k}: {swept} vs {simulated}"
        );
    }
    assert_eq!(swept["converged"], simulated["converged"]);
    if simulated["converged"] == false {
        assert_ne!(rows[0]["verdict"], "valid");
    }
}

/// `record --stiffness-only` has no dynamics to check: the two options conflict (exit 2).
#[test]
fn a_stiffness_only_recording_has_no_convergence_to_check() {
    let o = common::gearscope(&[
        "record",
        "--speed",
        "237",
        "--stiffness-only",
        "--check-convergence",
        "--out",
        "/tmp/never.rrd",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(common::stderr(&o).contains("--check-convergence"));
}
