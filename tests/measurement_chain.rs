//! The measurement chain after the sensor (issue 39): an accelerometer's resonance on a
//! run's lines, the noise's RMS and seed, the ADC's clipping, and the CLI's options.

use gearscope::dynamics::{RunConfig, Simulation};
use gearscope::gearset::{Accelerometer, Adc, GearSet, Kinematics};
use gearscope::signal::daq::sdof_gain;
use gearscope::signal::line_amplitude;

mod common;

/// yang2017 at 237 rpm, anti-aliased (point sampling folds the modes above 20 kHz onto
/// the lines, which the accelerometer's roll-off then removes), with `daq` set by `f`:
/// the ring sensor's samples after 1 s of `secs` s, and the mean carrier speed.
fn run(secs: f64, f: impl Fn(&mut GearSet)) -> (Vec<f64>, f64) {
    let mut gs = GearSet::load("yang2017").unwrap();
    gs.sensor.sampling = gearscope::gearset::Sampling::Antialiased;
    f(&mut gs);
    let config = RunConfig::paper(237.0);
    let mut sim = Simulation::new(&gs, &config);
    let samples: Vec<_> = (0..(secs * 40_000.0) as usize)
        .map(|_| sim.next_sample().unwrap())
        .filter(|s| s.time_s > 1.0)
        .collect();
    let rpm = samples.iter().map(|s| s.carrier_speed_rpm).sum::<f64>() / samples.len() as f64;
    (samples.iter().map(|s| s.signal_m_per_s2).collect(), rpm)
}

#[test]
fn the_accelerometer_scales_each_line_by_the_sdof_gain() {
    let accel = Accelerometer {
        resonance_hz: 9_000.0,
        damping_ratio: 0.05,
    };
    let (clean, rpm) = run(2.0, |_| {});
    let (sensed, _) = run(2.0, |gs| gs.daq.accelerometer = Some(accel));
    let gs = GearSet::load("yang2017").unwrap();
    let fm = Kinematics::new(&gs, rpm).at_model_mesh_rate(&gs).mesh_hz;
    // Mesh harmonics across the band, up to 0.8 × Nyquist (16 kHz), the resonance's
    // gain 10 at 9 kHz among them.
    for k in [1, 5, 12, 20, 24, 30, 42] {
        let f = k as f64 * fm;
        let ratio = line_amplitude(&sensed, 40_000.0, f) / line_amplitude(&clean, 40_000.0, f);
        let want = sdof_gain(f, accel.resonance_hz, accel.damping_ratio);
        eprintln!("{k} f_m = {f:.1} Hz: × {ratio:.4} (SDOF {want:.4})");
        // The 1 %: the filter is within 0.2 % of the formula (its unit test), the
        // rest is the line estimate's leakage from neighbours the resonance weighs
        // differently.
        assert!(
            (ratio / want - 1.0).abs() < 0.01,
            "{k} f_m: {ratio} vs {want}"
        );
    }
}

#[test]
fn the_noise_has_its_rms_and_its_seed_decides_the_bits() {
    let noisy = |seed: u64| {
        run(2.0, move |gs| {
            gs.daq.noise_m_per_s2_rms = 0.5;
            gs.daq.seed = seed;
        })
        .0
    };
    let (clean, _) = run(2.0, |_| {});
    let a = noisy(1);
    // One second of the difference (40 000 samples): the RMS scatters by 0.35 %, the
    // issue's bound is 2 %.
    let d: Vec<f64> = a.iter().zip(&clean).map(|(x, y)| x - y).collect();
    let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
    assert!((rms / 0.5 - 1.0).abs() < 0.02, "noise RMS {rms}");
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&noisy(1)), "same seed, same bits");
    assert_ne!(bits(&a), bits(&noisy(2)), "another seed, other bits");
}

#[test]
fn the_adc_quantises_and_counts_what_it_clips() {
    let mut gs = GearSet::load("yang2017").unwrap();
    gs.daq.adc = Some(Adc {
        bits: 12,
        range_m_per_s2: 0.05,
    });
    let mut sim = Simulation::new(&gs, &RunConfig::paper(237.0));
    let x: Vec<f64> = (0..20_000)
        .map(|_| sim.next_sample().unwrap().signal_m_per_s2)
        .collect();
    let q = 0.05 / 2048.0;
    // Every value a code (code × q, divided back within rounding).
    assert!(
        x.iter().all(|v| ((v / q) - (v / q).round()).abs() < 1e-9),
        "every value a code"
    );
    let clipped = sim.clipped_values().unwrap();
    let at_ends = x.iter().filter(|&&v| v <= -0.05 || v >= 0.05 - q).count() as u64;
    assert!(
        clipped > 0 && clipped <= at_ends,
        "{clipped} clipped, {at_ends} at the ends"
    );
}

#[test]
fn the_cli_options_set_the_chain_and_bad_values_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.csv");
    let out = out.to_str().unwrap();
    let base = [
        "simulate",
        "--speed",
        "237",
        "--duration",
        "0.2",
        "--out",
        out,
    ];
    let run = |extra: &[&str]| {
        let mut args = base.to_vec();
        args.extend(extra);
        let o = common::gearscope(&args);
        (
            o.status.code(),
            common::stderr(&o),
            std::fs::read_to_string(out).unwrap_or_default(),
        )
    };
    let (code, _, a) = run(&["--noise-rms", "0.1", "--seed", "5"]);
    assert_eq!(code, Some(0));
    let (_, _, b) = run(&["--noise-rms", "0.1", "--seed", "5"]);
    let (_, _, c) = run(&["--noise-rms", "0.1", "--seed", "6"]);
    assert_eq!(a, b);
    assert_ne!(a, c);
    let (code, e, _) = run(&["--adc-bits", "8", "--adc-range", "0.01"]);
    assert_eq!(code, Some(0), "{e}");
    assert!(e.contains("8-bit ADC") && e.contains("clipped"), "{e}");
    // An SNR: a clean pass measures the signal, the noise follows (the library's test
    // checks the SNR the noisy run has).
    let (code, e, _) = run(&["--snr-db", "30"]);
    assert_eq!(code, Some(0), "{e}");
    assert!(e.contains("snr 30 dB") && e.contains("noise RMS"), "{e}");
    for (extra, needle) in [
        (
            vec!["--snr-db", "200"],
            "snr_db must be in [-20, 120] dB, got 200",
        ),
        (
            vec!["--snr-db", "20", "--noise-rms", "1"],
            "cannot be used with",
        ),
        (
            vec!["--adc-bits", "40", "--adc-range", "1"],
            "bits must be in 2..=32, got 40",
        ),
        (
            vec!["--accel-resonance", "25000", "--accel-damping", "2"],
            "damping_ratio must be in (0, 1], got 2",
        ),
        (vec!["--accel-resonance", "25000"], "--accel-damping"),
        (vec!["--noise-rms", "-1"], "-1"),
    ] {
        let (code, e, _) = run(&extra);
        assert_eq!(code, Some(2), "{extra:?}: {e}");
        assert!(e.contains(needle), "{extra:?}: {e}");
    }
}
