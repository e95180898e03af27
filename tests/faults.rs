//! Tooth faults on the command line: specs, their errors, the fault frequencies, and a
//! sweep over a fault template.

mod common;

use common::{gearscope, stderr};

#[test]
fn bad_fault_specs_exit_2_naming_the_spec_and_the_allowed_values() {
    for (args, needle) in [
        (vec!["--fault", "dent@sun#1"], "allowed break, crack, spall"),
        (
            vec!["--fault", "break@moon#1,size=1"],
            "allowed sun, ring, planet1..planetN",
        ),
        (vec!["--fault", "break@sun#40,size=1"], "1..=27"),
        (
            vec!["--fault", "break@planet1#1,size=2"],
            "size = 2 is outside [0, 1]",
        ),
        (vec!["--fault", "crack@planet1#1,depth=0.5"], "energy"),
        (
            vec![
                "--fault",
                "break@sun#3,size=1",
                "--fault",
                "spall@sun#3,start=0,length=0.5,width=0.5",
            ],
            "one fault per tooth",
        ),
    ] {
        let mut a = vec![
            "stiffness",
            "--speed",
            "237",
            "--duration",
            "0.01",
            "--out",
            "/tmp/gearscope-x.csv",
        ];
        a.extend(args.iter().copied());
        let o = gearscope(&a);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{a:?}: {e}");
        assert!(e.contains(needle) && e.contains("--fault"), "{a:?}: {e}");
    }
    // The energy model needs a [tooth] table.
    let o = gearscope(&[
        "stiffness",
        "--speed",
        "237",
        "--out",
        "/tmp/gearscope-x.csv",
        "--stiffness-model",
        "energy",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("[tooth]"), "{}", stderr(&o));
}

#[test]
fn frequencies_give_the_central_gears_fault_rates() {
    // yang2017 at 237 rpm: f_c = 3.95 Hz, f_sf = N (f_s - f_c) = 3 · 96/27 · f_c = 42.13 Hz,
    // f_rf = N f_c = 11.85 Hz (tooth counts: exact to rounding).
    let o = gearscope(&["frequencies", "--speed", "237", "--json"]);
    assert!(o.status.success());
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let fc = 237.0 / 60.0;
    let sf = j["sun_fault_hz"].as_f64().unwrap();
    let rf = j["ring_fault_hz"].as_f64().unwrap();
    assert!((sf - 3.0 * 96.0 / 27.0 * fc).abs() < 1e-9, "{sf}");
    assert!((rf - 3.0 * fc).abs() < 1e-9, "{rf}");
    assert!((j["sun_hz"].as_f64().unwrap() - fc - sf / 3.0).abs() < 1e-9);
}

#[test]
fn stiffness_shows_a_sun_fault_in_every_sun_mesh_and_the_energy_model_differs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("k.csv");
    let o = gearscope(&[
        "stiffness",
        "--preset",
        "energy-demo",
        "--speed",
        "237",
        "--duration",
        "0.1",
        "--fault",
        "break@sun#1,size=1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    // 0.1 s is 1.38 relative sun turns (f_s - f_c = 13.8 Hz): each sun mesh (columns
    // 1..=3) loses all stiffness at least once, each ring mesh (4..=6) never.
    for col in 1..=3 {
        assert!(rows.iter().any(|r| r[col] == 0.0), "sun mesh {col}");
    }
    for col in 4..=6 {
        assert!(rows.iter().all(|r| r[col] > 1e8), "ring mesh {col}");
    }
}

#[test]
fn a_sweep_over_a_crack_template_has_fault_and_size_columns() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.csv");
    let o = gearscope(&[
        "sweep",
        "--preset",
        "energy-demo",
        "--fault",
        "crack@planet1#1,depth={}",
        "--size",
        "0,0.5",
        "--speed",
        "237",
        "--duration",
        "0.3",
        "--analyze-from",
        "0.1",
        "--band",
        "auto",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let f = gearscope::sweep::read_csv(&out).unwrap();
    assert_eq!(f.rows.len(), 2);
    assert_eq!(f.rows[1].size, 0.5);
    assert_eq!(f.rows[1].fault, "crack@planet1#1,depth=0.5,angle_deg=45");
    assert!(
        f.settings.contains("fault=crack@planet1#1,depth={}"),
        "{}",
        f.settings
    );
    // A template without `{}` is refused before anything runs.
    let o = gearscope(&[
        "sweep",
        "--preset",
        "energy-demo",
        "--fault",
        "crack@planet1#1,depth=0.5",
        "--size",
        "0,0.5",
        "--speed",
        "237",
        "--duration",
        "0.3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("{}"), "{}", stderr(&o));
}

#[test]
fn gallery_quick_writes_every_case() {
    let dir = tempfile::tempdir().unwrap();
    let o = gearscope(&["gallery", "--quick", "--out", dir.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    for (file, _, _, _) in gearscope::report::gallery::CASES {
        let png = dir.path().join(format!("{file}.png"));
        assert!(
            std::fs::metadata(&png)
                .map(|m| m.len() > 10_000)
                .unwrap_or(false),
            "{file}"
        );
    }
    let md = std::fs::read_to_string(dir.path().join("gallery.md")).unwrap();
    let rows: Vec<&str> = md.lines().filter(|l| l.starts_with("| [")).collect();
    assert_eq!(rows.len(), 12);
    // Issue 40: each envelope band lies above the mesh frequency (f_m = 387.1 Hz at
    // 237 rpm: below it the kurtogram picked the planets' passing, 1-312 Hz), and the
    // table says where each fault shows. The quick runs' 0.8-s window (1.25 Hz) does not
    // resolve f_p = 11.04 Hz from 3 f_c = 11.85 Hz: no value is claimed, the note says
    // what window would (the full runs' is `gallery_shows_a_broken_tooth_in_the_envelope`).
    for r in &rows {
        let band = r.split(" | ").nth(4).unwrap();
        let lo: f64 = band.split('–').next().unwrap().parse().unwrap();
        assert!(lo >= 387.0, "{band}: {r}");
    }
    let broken = rows.iter().find(|r| r.contains("(break100.png)")).unwrap();
    assert!(broken.contains("| unresolved: f_p too near"), "{broken}");
    assert!(
        md.contains("f_p is not resolved from 2f_p-3f_c and 3f_c")
            && md.contains("an analysed window of at least 2.54 s"),
        "{md}"
    );
    assert!(md.contains("| where the fault shows |"));
    // The realistic cases' spectra beside energy-demo's.
    let spectra = dir.path().join("realistic_spectra.png");
    assert!(std::fs::metadata(&spectra).is_ok_and(|m| m.len() > 10_000));
}

/// With the full runs (4 s analysed: 0.25 Hz, which resolves f_p from 3 f_c), a broken
/// planet tooth's f_p line stands out of the healthy twin's in the envelope spectrum
/// (measured ×709 in docs/gallery; at least the table's 2× here), and the table says so.
#[test]
fn gallery_shows_a_broken_tooth_in_the_envelope() {
    use gearscope::report::gallery::{
        CASES, VISIBLE_RATIO, analyse_case, healthy_case, markdown, simulate_case,
    };
    let dir = tempfile::tempdir().unwrap();
    let case = *CASES.iter().find(|c| c.0 == "break100").unwrap();
    let twin = CASES[healthy_case(case.2).unwrap()];
    let run = simulate_case(case, false, |_| ()).unwrap();
    let healthy = simulate_case(twin, false, |_| ()).unwrap();
    let line = analyse_case(dir.path(), case, &run, Some(&healthy)).unwrap();
    let f = line
        .fault_line
        .as_ref()
        .expect("a planet fault has its f_p line");
    let ratio = f.ratio().expect("resolved at 0.25 Hz");
    assert!(ratio >= VISIBLE_RATIO, "{ratio}");
    let md = markdown(std::slice::from_ref(&line), false);
    assert!(md.contains("| the envelope spectrum: f_p ×"), "{md}");
}

fn energy_demo_text() -> String {
    gearscope::gearset::BUILTIN
        .iter()
        .find(|(n, _)| *n == "energy-demo")
        .unwrap()
        .1
        .to_string()
}

#[test]
fn tooth_geometry_checks_what_a_preset_also_gives() {
    use gearscope::gearset::GearSet;
    let gs = GearSet::load("energy-demo").unwrap();
    // m (z_s + z_p)/2 = 63 mm; base radius m z cos 20° / 2.
    assert!((gs.carrier_radius_m - 0.063).abs() < 1e-12);
    assert!((gs.sun_base_radius_m - 0.028 * 20f64.to_radians().cos()).abs() < 1e-12);
    let agree = energy_demo_text().replace(
        "\n[geometry]\n",
        "\n[geometry]\ncarrier_radius_mm = 63.03\n",
    );
    assert!(GearSet::from_toml(&agree, "x").is_ok());
    let e = GearSet::from_toml(
        &energy_demo_text().replace("\n[geometry]\n", "\n[geometry]\ncarrier_radius_mm = 64\n"),
        "x",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("64") && e.contains("63.000000") && e.contains("0.1 %"),
        "{e}"
    );
    let e = GearSet::from_toml(&energy_demo_text().replace("count = 3", "count = 4"), "x")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("126/4") && e.contains("cannot be assembled"),
        "{e}"
    );
    let e = GearSet::from_toml(&energy_demo_text().replace("sun = 35.0", "sun = 60.0"), "x")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bore_diameter_mm.sun") && e.contains("root diameter"),
        "{e}"
    );
}

#[test]
fn preset_faults_join_every_run() {
    let dir = tempfile::tempdir().unwrap();
    let preset = dir.path().join("faulty.toml");
    let text = energy_demo_text()
        + "\n[[faults]]\nkind = \"crack\"\ngear = \"planet2\"\ntooth = 4\ndepth = 0.5\n";
    std::fs::write(&preset, text).unwrap();
    let gs = gearscope::gearset::GearSet::load(preset.to_str().unwrap()).unwrap();
    assert_eq!(
        gs.fault_specs,
        vec!["crack@planet2#4,depth=0.5".to_string()]
    );
    // With the shorthand breakage on top, and the same tooth twice refused.
    let out = dir.path().join("k.csv");
    let ok = gearscope(&[
        "stiffness",
        "--preset",
        preset.to_str().unwrap(),
        "--speed",
        "237",
        "--duration",
        "0.01",
        "--breakage",
        "0.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok.status.success(), "{}", stderr(&ok));
    let twice = gearscope(&[
        "stiffness",
        "--preset",
        preset.to_str().unwrap(),
        "--speed",
        "237",
        "--duration",
        "0.01",
        "--fault",
        "break@planet2#4,size=1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(twice.status.code(), Some(2));
    assert!(
        stderr(&twice).contains("one fault per tooth"),
        "{}",
        stderr(&twice)
    );
}
