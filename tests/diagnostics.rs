//! The angle-domain diagnostics (issue 13) against signals whose answer is known: order
//! tracking on a run-up, TSA noise rejection, FM4 of Gaussian noise, and planet
//! separation of a tone heard from one planet only; and `analyze`'s options end to end
//! (the broken planet named on a simulated run, bad input exits 2).

use std::f64::consts::TAU;

use gearscope::signal::angle::CarrierAngle;
use gearscope::signal::diagnose::{DiagnosticsOptions, SeparationOptions, diagnose};
use gearscope::signal::indicators::Indicators;
use gearscope::signal::orders::OrderResampler;
use gearscope::signal::separation::SeparationWindow;
use gearscope::signal::tsa::{TsaOrders, TsaParts, average};
use gearscope::signal::{Analyzer, BandChoice};

mod common;
use common::{analyze_json, gearscope, noise, stderr};

fn options(spr: usize) -> DiagnosticsOptions {
    DiagnosticsOptions {
        order_band: BandChoice::Fixed(60.0, 130.0),
        envelope_max_order: 20.0,
        peaks: 5,
        ..DiagnosticsOptions::all(spr, 96, Vec::new())
    }
}

/// The run-up: 60 → 300 rpm in 4 s (f_c = 1 + t Hz, 12 revolutions), a unit sine
/// at order 96, 40 kHz. Its order spectrum peaks at order 96.0 ± 0.05 with an amplitude
/// within 2 % of 1, from the speed channel and from a 60-pulse tach alike (in time the
/// line sweeps 96–480 Hz: a plain spectrum smears it over 384 Hz).
#[test]
fn run_up_order_spectrum() {
    let fs = 40_000.0;
    let n = (4.0 * fs) as usize;
    let theta = |t: f64| t + 0.5 * t * t;
    let x: Vec<f64> = (0..n)
        .map(|i| (TAU * 96.0 * theta(i as f64 / fs)).sin())
        .collect();
    let rpm: Vec<f64> = (0..n).map(|i| 60.0 * (1.0 + i as f64 / fs)).collect();
    let tach: Vec<f64> = (0..n)
        .map(|i| (TAU * 60.0 * theta(i as f64 / fs)).cos())
        .collect();
    let angles = [
        CarrierAngle::from_speed_rpm(&rpm, fs).unwrap(),
        CarrierAngle::from_tach(&tach, fs, 60).unwrap(),
    ];
    for (angle, from) in angles.iter().zip(["speed", "tach"]) {
        let d = diagnose(
            &mut Analyzer::default(),
            &OrderResampler::default(),
            &x,
            angle,
            &options(768),
        )
        .unwrap();
        let top = &d.order_spectrum_peaks[0];
        assert!(
            (top.order - 96.0).abs() <= 0.05,
            "{from}: peak at order {}",
            top.order
        );
        assert!(
            (top.amplitude - 1.0).abs() <= 0.02,
            "{from}: amplitude {}",
            top.amplitude
        );
        assert!(d.revolutions >= 10, "{from}: {} revolutions", d.revolutions);
        println!(
            "run-up, angle from {from}: peak at order {:.4}, amplitude {:.5}, {} revolutions",
            top.order, top.amplitude, d.revolutions
        );
    }
}

/// TSA of 50 revolutions of a periodic signal plus white noise of equal RMS: the noise
/// left in the average is ≥ 6× below the noise in the order-tracked signal (√50 ≈ 7.1
/// expected), and the average is the periodic signal to within that residue.
#[test]
fn tsa_rejects_noise() {
    let (fs, rpm) = (10_000.0, 600.0);
    let n = (5.3 * fs) as usize;
    let angle = CarrierAngle::constant(rpm, n, fs).unwrap();
    let periodic = |r: f64| (TAU * 20.0 * r).sin() + 0.5 * (TAU * 41.0 * r).cos();
    let clean: Vec<f64> = angle.revs.iter().map(|&r| periodic(r)).collect();
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    let sigma = rms(&clean);
    let w = noise(n, sigma, 99);
    let resampler = OrderResampler::default();
    let spr = 1000;
    let tracked_noise = resampler.resample(&w, &angle, spr as f64).unwrap();
    let (whole_noise, revs) = tracked_noise.whole_revolutions();
    assert!(revs >= 50, "{revs} revolutions");
    let whole_noise = &whole_noise[..50 * spr];
    let noisy: Vec<f64> = clean.iter().zip(&w).map(|(a, b)| a + b).collect();
    let tracked = resampler.resample(&noisy, &angle, spr as f64).unwrap();
    let (whole, _) = tracked.whole_revolutions();
    let tsa = average(&whole[..50 * spr], spr).unwrap();
    let err: Vec<f64> = tsa
        .iter()
        .enumerate()
        .map(|(j, v)| v - periodic(j as f64 / spr as f64))
        .collect();
    let gain = rms(whole_noise) / rms(&err);
    println!("TSA of 50 revolutions: noise RMS lowered {gain:.3}×");
    assert!(gain >= 6.0, "noise lowered {gain:.2}×");
    assert!(
        gain < 9.0,
        "noise lowered {gain:.2}×: more than averaging can give"
    );
}

/// FM4 (the difference signal's kurtosis) of Gaussian noise is 3 ± 0.2 (its standard
/// error for 8192 samples is √(24/8192) = 0.054).
#[test]
fn fm4_of_gaussian_noise() {
    let parts = TsaParts::of(noise(8192, 1.0, 5), TsaOrders::standard(96));
    let ind = Indicators::of(&parts, 96);
    println!("Gaussian noise: FM4 {:.4}, NA4 {:.4}", ind.fm4, ind.na4);
    assert!((ind.fm4 - 3.0).abs() <= 0.2, "FM4 {}", ind.fm4);
    assert!((ind.na4 - 3.0).abs() <= 0.2, "NA4 {}", ind.na4);
}

/// NA4 over a run history (`na4_records`): a mesh tone plus an impulse once a revolution
/// whose amplitude grows with time (0.2 + t, 600 rpm, 42 revolutions in 4 records of 10).
/// Each record's kurtosis stays about the same; NA4 normalises by the variance averaged
/// over the records so far, so it grows with the fault: with variances ∝ a² = 0.49, 2.9,
/// 7.3, 13.7 the fourth record reads ≈ 13.7² / 6.1² ≈ 5× the first. Asked for more records
/// than 3-revolution ones fit, it is an error naming the allowed count.
#[test]
fn na4_grows_over_a_run_history() {
    let (fs, rpm) = (10_000.0, 600.0);
    let n = (4.2 * fs) as usize;
    let angle = CarrierAngle::constant(rpm, n, fs).unwrap();
    let w = noise(n, 0.01, 7);
    let x: Vec<f64> = angle
        .revs
        .iter()
        .zip(&w)
        .enumerate()
        .map(|(i, (&r, e))| {
            let a = 0.2 + i as f64 / fs;
            (TAU * 96.0 * r).sin() + a * (-((r.fract() - 0.25) / 0.005).powi(2)).exp() + e
        })
        .collect();
    let o = DiagnosticsOptions {
        na4_records: 4,
        ..options(1000)
    };
    let run = |o: &DiagnosticsOptions| {
        diagnose(
            &mut Analyzer::default(),
            &OrderResampler::default(),
            &x,
            &angle,
            o,
        )
    };
    let d = run(&o).unwrap();
    println!(
        "NA4 over 4 records of {} revolutions: {:?}",
        d.revolutions_per_record, d.na4_run
    );
    assert_eq!(d.na4_run.len(), 4);
    assert_eq!(d.revolutions_per_record, d.revolutions / 4);
    assert!(d.na4_run.windows(2).all(|p| p[1] > p[0]), "{:?}", d.na4_run);
    let growth = d.na4_run[3] / d.na4_run[0];
    assert!((3.0..8.0).contains(&growth), "NA4 grew {growth:.2}×");
    let too_many = DiagnosticsOptions {
        na4_records: d.revolutions,
        ..o
    };
    let e = run(&too_many).unwrap_err();
    assert!(e.to_string().contains("allowed 1..="), "{e}");
}

/// Three planets, a sensor at 90°; each planet's ring mesh is a tone at the mesh order
/// heard through a Hann path around the sensor, and planet 2 alone has an impulse once
/// per planet revolution; white noise (σ = 0.05) is added everywhere. Separated, planet
/// 2's average has an FM4 more than twice the others' (theirs is the averaged noise's,
/// near 3).
#[test]
fn separation_finds_the_faulty_planet() {
    let (fs, rpm, z_r, z_p) = (20_000.0, 300.0, 30.0, 13u32);
    let n = (8.0 * fs) as usize;
    let angle = CarrierAngle::constant(rpm, n, fs).unwrap();
    let psi: Vec<f64> = (0..3).map(|p| p as f64 * TAU / 3.0).collect();
    let sensor = 90f64.to_radians();
    let gain = |pos: f64| {
        let turns = (pos - sensor) / TAU;
        let d = (turns - turns.round()) * TAU;
        if d.abs() < TAU / 6.0 {
            (1.5 * d).cos().powi(2)
        } else {
            0.0
        }
    };
    let hiss = noise(n, 0.05, 11);
    let x: Vec<f64> = angle
        .revs
        .iter()
        .zip(&hiss)
        .map(|(&r, &h)| {
            psi.iter()
                .enumerate()
                .map(|(p, &ps)| {
                    let mesh_count = z_r * r; // teeth of the planet through the mesh
                    let tone = (TAU * mesh_count).sin();
                    let tooth = mesh_count.rem_euclid(f64::from(z_p));
                    let hit = if p == 1 && (tooth - 4.0).abs() < 0.15 {
                        3.0
                    } else {
                        0.0
                    };
                    gain(ps + TAU * r) * (tone + hit)
                })
                .sum::<f64>()
                + h
        })
        .collect();
    let mut o = options(240);
    o.tsa_orders.mesh_bin = 30;
    o.order_band = BandChoice::Fixed(10.0, 60.0);
    o.separation = Some(SeparationOptions {
        planet_angles_rad: psi.clone(),
        planet_teeth: z_p,
        sensor_angle_rad: sensor,
        window: SeparationWindow::Hann,
        width_rad: TAU / 3.0,
        mesh_order: z_r,
    });
    let d = diagnose(
        &mut Analyzer::default(),
        &OrderResampler::default(),
        &x,
        &angle,
        &o,
    )
    .unwrap();
    assert_eq!(d.planets.len(), 3);
    let fm4: Vec<f64> = d
        .planets
        .iter()
        .map(|p| p.indicators.unwrap().fm4)
        .collect();
    assert!(fm4[1] > 2.0 * fm4[0].max(fm4[2]), "FM4 per planet {fm4:?}");
    assert!(d.planets.iter().all(|p| p.passes >= 38), "passes");
}

/// The acceptance run: 5 s at 237 rpm, p = 1 on planet 1, the housing sensor at
/// 90° (anti-alias sampled); `analyze --orders --tsa --planet-separation --sensor-angle 90
/// --indicators`. NA4 and ER name planet 1 (5.57 against 3.15 and 2.86; 1.25 against
/// 0.73 and 0.65 when written). FM4 does not: planet 3's average carries the load its
/// own mesh takes over while planet 1's broken tooth is in mesh, one clean impulse (FM4
/// 7.48) where planet 1 has two (5.17) — a finding reported in the guide (analysis.md), not asserted
/// away. The strongest order line is the second mesh harmonic's neighbourhood
/// (2 × 95.96, the model's mesh order).
#[test]
fn broken_planet_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("broken.csv");
    let tsa = dir.path().join("tsa.csv");
    let o = gearscope(&[
        "simulate",
        "--speed",
        "237",
        "--duration",
        "5",
        "--breakage",
        "1",
        "--planet",
        "1",
        "--sensor",
        "both",
        "--sensor-angle",
        "90",
        "--sampling",
        "antialiased",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = analyze_json(
        &csv,
        &[
            "--orders",
            "--tsa",
            "--planet-separation",
            "--sensor-angle",
            "90",
            "--indicators",
            "--na4-records",
            "3",
            "--tsa-out",
            tsa.to_str().unwrap(),
        ],
    );
    // The run history: 15 whole revolutions in 3 records of 5, each NA4 a number (the
    // steady run's records are alike, so none is far from the others: within 2×).
    let run = v["indicators"]["na4_run"].as_array().unwrap();
    assert_eq!(run.len(), 3);
    let na4: Vec<f64> = run.iter().map(|r| r["na4"].as_f64().unwrap()).collect();
    assert!(run.iter().all(|r| r["revolutions"] == 5), "{run:?}");
    let (lo, hi) = (
        na4.iter().copied().fold(f64::MAX, f64::min),
        na4.iter().copied().fold(0.0, f64::max),
    );
    assert!(lo > 0.0 && hi < 2.0 * lo, "{na4:?}");
    let planets = v["indicators"]["planets"].as_array().unwrap();
    assert_eq!(planets.len(), 3);
    for key in ["na4", "er"] {
        let values: Vec<f64> = planets.iter().map(|p| p[key].as_f64().unwrap()).collect();
        let best = (0..3)
            .max_by(|&a, &b| values[a].total_cmp(&values[b]))
            .unwrap();
        assert_eq!(planets[best]["planet"], 1, "{key} per planet {values:?}");
    }
    let top = &v["order_spectrum_peaks"][0];
    assert!(
        (top["order"].as_f64().unwrap() - 2.0 * 95.96).abs() < 3.0,
        "strongest order {top}"
    );
    assert_eq!(v["samples_per_rev"], 768);
    assert!(v["tsa"]["revolutions"].as_u64().unwrap() >= 14);
    let text = std::fs::read_to_string(&tsa).unwrap();
    let header = text.lines().next().unwrap();
    assert_eq!(
        header,
        "angle_deg,tsa,residual,difference,planet_tooth,planet_1,planet_2,planet_3"
    );
    // 768 rows of the carrier revolution (35 teeth × 8 samples = 280 of the planets').
    assert_eq!(text.lines().count(), 1 + 768);
}

/// Bad angle-domain input: each exits 2 and names the option and what is needed.
#[test]
fn bad_diagnostics_input_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let fs = 10_000.0;
    // 2 s of a tone with a 1-pulse-per-second tach (2 pulses) and a speed that crosses 0.
    let path = dir.path().join("m.csv");
    let mut text = String::from("time_s,x,tach,rpm\n");
    for i in 0..20_000 {
        let t = i as f64 / fs;
        let tach = if (t.fract()) < 0.1 { 1.0 } else { 0.0 };
        text += &format!(
            "{t},{},{tach},{}\n",
            (TAU * 50.0 * t).sin(),
            60.0 - 60.0 * t
        );
    }
    std::fs::write(&path, text).unwrap();
    let p = path.to_str().unwrap();
    let cases: [(&[&str], &str); 5] = [
        (&["--orders", "--tach", "tach"], "--tach tach"),
        (&["--orders", "--speed-column", "rpm"], "above 0"),
        (&["--tsa", "--speed", "60"], "need at least 3"),
        (&["--sensor-angle", "90"], "--planet-separation"),
        (&["--orders"], "need the carrier angle"),
    ];
    for (extra, needle) in cases {
        let mut args = vec!["analyze", "--input", p, "--column", "x", "--window", "0:"];
        args.extend_from_slice(extra);
        let o = gearscope(&args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{extra:?}: {}", stderr(&o));
    }
}
