//! Manufacturing and assembly errors (issue 39): the excitation each error puts on the
//! meshes against the dynamic model's mesh vectors, linearity of the response, the
//! N-fold symmetry rule broken by a pin error and a run-out, and the CLI's specs.

use gearscope::dynamics::{Model, Sample};
use gearscope::gearset::errors::{self, add_specs};
use gearscope::gearset::{GearSet, Kinematics};
use gearscope::mesh::{MeshKind, MeshModel};
use gearscope::signal::line_amplitude;

mod common;

fn with_errors(preset: &str, specs: &[&str]) -> GearSet {
    let mut gs = GearSet::load(preset).unwrap();
    let specs: Vec<String> = specs.iter().map(|s| s.to_string()).collect();
    add_specs(&mut gs, &specs).unwrap();
    gs
}

/// The compression a displacement `d` of coordinates `idx` adds to mesh `j`: −w_j·d, from
/// the dynamic model's own mesh vectors (carrier frame).
fn pressed(model: &Model, j: usize, d: &[(usize, f64)]) -> f64 {
    let w = model.mesh_vectors[j].to_dense(model.dof);
    -d.iter().map(|&(i, x)| w[i] * x).sum::<f64>()
}

#[test]
fn each_error_presses_the_meshes_as_the_models_mesh_vectors_say() {
    let gs = with_errors(
        "yang2017",
        &[
            "pin@planet2,tangential_um=10,radial_um=-4",
            "runout@sun,amplitude_um=12,phase_deg=30",
        ],
    );
    let model = Model::new(&gs, gs.mass_matrix);
    let mesh = MeshModel::healthy(&gs);
    let ex = mesh.excitation().expect("errors give an excitation");
    let n = gs.planet_count();
    let zs = f64::from(gs.teeth.sun);
    let zp = f64::from(gs.teeth.planet);
    for spin in [0.0, -0.37, -2.9, -11.0] {
        for (kind, k0) in [(MeshKind::Sun, 0), (MeshKind::Ring, n)] {
            for p in 0..n {
                let j = k0 + p;
                let b = gearscope::dynamics::model::planet(p);
                let pin = if p == 1 {
                    pressed(&model, j, &[(b, -4e-6), (b + 1, 10e-6)])
                } else {
                    0.0
                };
                // The sun turns 2π(γ − o)/z_s relative to the carrier, γ − o = −φ z_p/2π.
                let th = -spin * zp / zs + 30f64.to_radians();
                let sun = if kind == MeshKind::Sun {
                    let s = gearscope::dynamics::model::SUN;
                    pressed(
                        &model,
                        j,
                        &[(s, 12e-6 * th.cos()), (s + 1, 12e-6 * th.sin())],
                    )
                } else {
                    0.0
                };
                let got = ex.at(kind, p, spin);
                // The table's linear interpolation: within 2e-5 of the run-out (readme of
                // `SAMPLES_PER_PITCH`), 1e-20 m of rounding for the constant.
                assert!(
                    (got - pin - sun).abs() < 2e-5 * 12e-6 + 1e-20,
                    "{kind:?} {p} at {spin}: {got:e} vs pin {pin:e} + run-out {sun:e}"
                );
            }
        }
    }
}

/// The ring sensor's lines at `f_hz`.
fn lines(s: &[Sample], f_hz: &[f64]) -> Vec<f64> {
    let x: Vec<f64> = s.iter().map(|x| x.signal_m_per_s2).collect();
    f_hz.iter()
        .map(|&f| line_amplitude(&x, 40_000.0, f))
        .collect()
}

/// The model's f_m and f_c at the run's mean carrier speed.
fn rates(gs: &GearSet, s: &[Sample]) -> Kinematics {
    let rpm = s.iter().map(|x| x.carrier_speed_rpm).sum::<f64>() / s.len() as f64;
    Kinematics::new(gs, rpm).at_model_mesh_rate(gs)
}

/// The lines `frequencies` lists for `spec` on yang2017 at the run's mean speed, their
/// amplitude healthy, with the error and with it doubled.
fn error_lines(spec: &str, doubled: &str) -> (Vec<String>, [Vec<f64>; 3]) {
    let healthy_gs = GearSet::load("yang2017").unwrap();
    let healthy = common::run_237(&healthy_gs, 3.0);
    let k = rates(&healthy_gs, &healthy);
    let gs = with_errors("yang2017", &[spec]);
    let listed = errors::lines(&gs.errors[0], &gs, &k);
    let f: Vec<f64> = listed.iter().map(|l| l.hz).collect();
    let amps = [
        lines(&healthy, &f),
        lines(&common::run_237(&gs, 3.0), &f),
        lines(
            &common::run_237(&with_errors("yang2017", &[doubled]), 3.0),
            &f,
        ),
    ];
    for (i, l) in listed.iter().enumerate() {
        eprintln!(
            "{spec}: {:<20} {:>9.3} Hz  healthy {:.3e}  error {:.3e}  doubled {:.3e}",
            l.label, l.hz, amps[0][i], amps[1][i], amps[2][i]
        );
    }
    (listed.into_iter().map(|l| l.label).collect(), amps)
}

/// Each listed line at least 100× its healthy level, and the `linear` ones (the error's
/// strongest) doubled within 2 % when the error doubles: the linear law, the response
/// linear in the error but for the stiffness following the planet spin, which the error
/// moves a little (measured: × 2.00; the weaker lines, second order in the error, × 2.1).
fn check(labels: &[String], [healthy, once, twice]: &[Vec<f64>; 3], linear: &[&str]) {
    for (i, label) in labels.iter().enumerate() {
        assert!(
            once[i] > 100.0 * healthy[i],
            "{label}: {:.3e} vs healthy {:.3e}",
            once[i],
            healthy[i]
        );
        if linear.contains(&label.as_str()) {
            let ratio = twice[i] / once[i];
            assert!(
                (ratio - 2.0).abs() < 0.04,
                "{label}: doubling gives × {ratio}"
            );
        }
    }
}

#[test]
fn a_pin_error_breaks_the_n_fold_rule_and_its_sidebands_scale_with_it() {
    // yang2017: z_r = 96 ≡ 0 (mod 3), so f_m is allowed and f_m ± f_c, f_m ± 2 f_c are
    // forbidden for identical, equally spaced planets (measured: ≈ 2e-7 and 4e-8 m/s²
    // against f_m's 6.2e-4; with 10 µm, 2.0e-2 and 3e-5).
    let (labels, amps) = error_lines(
        "pin@planet1,tangential_um=10",
        "pin@planet1,tangential_um=20",
    );
    assert_eq!(labels.len(), 4);
    check(&labels, &amps, &["f_m - f_c", "f_m + f_c"]);
}

#[test]
fn a_sun_run_out_raises_the_lines_frequencies_lists() {
    // f_m ± f_rel (f_rel = f_m/z_s) and their ± f_c shifts; the strongest are
    // f_m ± (f_rel + f_c) = f_m ± f_s, the sun's own rotation seen from the fixed sensor
    // (measured 1.5e-2 and 1.8e-2 m/s² for 11 µm, against 6e-9 to 2e-8 healthy).
    let (labels, amps) = error_lines("runout@sun,amplitude_um=11", "runout@sun,amplitude_um=22");
    assert_eq!(labels.len(), 6);
    check(&labels, &amps, &["f_m - f_rel - f_c", "f_m + f_rel + f_c"]);
}

#[test]
fn bad_error_specs_exit_2_naming_the_spec_and_the_allowed_values() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.csv");
    let out = out.to_str().unwrap();
    for (cmd, spec, needle) in [
        (
            "simulate",
            "runout@moon,amplitude_um=12",
            "unknown gear `moon`",
        ),
        (
            "simulate",
            "pin@planet4,tangential_um=1",
            "allowed planet1..planet3",
        ),
        (
            "record",
            "runout@sun,amplitude_um=5000",
            "amplitude_um = 5000 is outside [0, 1000]",
        ),
        ("stiffness", "pitch@ring,errors_um=[1,2]", "96 values"),
        (
            "simulate",
            "wobble@sun,amplitude_um=1",
            "allowed runout, pin, pitch, profile",
        ),
    ] {
        let args = [
            cmd,
            "--speed",
            "237",
            "--duration",
            "0.01",
            "--error",
            spec,
            "--out",
            out,
        ];
        let o = common::gearscope(&args);
        let e = common::stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{cmd} {spec}: {e}");
        assert!(e.contains(needle) && e.contains(spec), "{cmd} {spec}: {e}");
    }
}

#[test]
fn frequencies_and_stiffness_show_the_errors_and_a_preset_carries_them() {
    let o = common::gearscope(&[
        "frequencies",
        "--speed",
        "237",
        "--json",
        "--error",
        "pin@planet1,tangential_um=10",
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let lines = v["error_lines"].as_array().unwrap();
    let labels: Vec<&str> = lines.iter().map(|l| l["label"].as_str().unwrap()).collect();
    assert_eq!(
        labels,
        ["f_m - 2 f_c", "f_m - f_c", "f_m + f_c", "f_m + 2 f_c"]
    );
    // f_m + f_c at the model's mesh rate (379.0503 Hz at 237 rpm) plus f_c = 3.95 Hz.
    assert!(
        (lines[2]["hz"].as_f64().unwrap() - 383.0003).abs() < 1e-3,
        "{lines:?}"
    );

    let dir = tempfile::tempdir().unwrap();
    let preset = dir.path().join("pins.toml");
    let text = std::fs::read_to_string("assets/presets/yang2017.toml").unwrap();
    std::fs::write(
        &preset,
        format!("{text}\n[[errors]]\nkind = \"pin\"\ngear = \"planet2\"\ntangential_um = 3.0\n"),
    )
    .unwrap();
    let csv = dir.path().join("k.csv");
    let o = common::gearscope(&[
        "stiffness",
        "--preset",
        preset.to_str().unwrap(),
        "--speed",
        "237",
        "--duration",
        "0.001",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut rows = text.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    assert_eq!(
        header[7..],
        [
            "e_sp1_um", "e_sp2_um", "e_sp3_um", "e_rp1_um", "e_rp2_um", "e_rp3_um"
        ]
    );
    let row: Vec<f64> = rows
        .next()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    // Planet 2's meshes pressed by T cos α = 3 µm × cos 24.6° (yang2017's α), the others not.
    let expected = 3.0 * 24.6f64.to_radians().cos();
    for (j, e) in row[7..].iter().enumerate() {
        let want = if j % 3 == 1 { expected } else { 0.0 };
        // The column's 6 decimals.
        assert!((e - want).abs() < 1e-6, "mesh {j}: {e} vs {want}");
    }
}

#[test]
fn a_sweep_carries_the_errors_to_every_point() {
    let dir = tempfile::tempdir().unwrap();
    let out = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let sweep = |extra: &[&str], file: &str| {
        let f = out(file);
        let mut args = vec![
            "sweep",
            "--size",
            "0",
            "--speed",
            "237",
            "--duration",
            "0.3",
            "--analyze-from",
            "0.1",
            "--jobs",
            "1",
            "--out",
            &f,
        ];
        args.extend(extra);
        let o = common::gearscope(&args);
        (
            o.status.code(),
            common::stderr(&o),
            std::fs::read_to_string(&f).unwrap_or_default(),
        )
    };
    let (code, e, perfect) = sweep(&[], "a.csv");
    assert_eq!(code, Some(0), "{e}");
    let (code, e, pinned) = sweep(&["--error", "pin@planet1,tangential_um=0.05"], "b.csv");
    assert_eq!(code, Some(0), "{e}");
    // The same grid, other numbers: the error reached the run.
    assert_eq!(perfect.lines().count(), pinned.lines().count());
    assert_ne!(perfect, pinned);
    let (code, e, _) = sweep(&["--error", "pin@sun,tangential_um=1"], "c.csv");
    assert_eq!(code, Some(2), "{e}");
    assert!(e.contains("sits on a planet"), "{e}");
}
