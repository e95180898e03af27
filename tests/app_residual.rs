//! The residual view (issue 40): with *compare with healthy*, the run minus its healthy
//! twin at the same samples, in the waveform and its spectra — the fault's signature
//! alone, visible where it is a small part of the RMS.
#![cfg(feature = "gui")]

mod common;

use std::time::Duration;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use gearscope::app::Explorer;
use gearscope::app::settings::Settings;
use gearscope::signal::Stats;

#[test]
fn the_residual_is_the_run_minus_its_twin_and_its_spectra_are_shown() {
    // A 50 % crack and no break (energy-method stiffness: the paper's parabola has no
    // crack): a fault that changes the signal by a small part of its RMS.
    let settings = Settings {
        preset: "energy-demo".into(),
        breakage_size: 0.0,
        faults: vec!["crack@planet1#1,depth=0.5".into()],
        compare_healthy: true,
        duration_s: 0.2,
        analysis_window_s: 0.1,
        ..Settings::default()
    };
    settings.setup().expect("the settings make a run");
    let mut e = Explorer::new(settings, false, || {}).unwrap();
    e.live_options_mut().residual = true;
    e.set_running(true);
    common::finish_run(&mut e, Duration::from_secs(120));
    let h = &e.state().history;
    let n = h.signal_m_per_s2.len();
    assert_eq!(h.residual_m_per_s2.len(), n);
    // Each residual sample is the difference of the two runs' samples (taken in f64,
    // stored in f32: within the f32 rounding of the larger of them, 2⁻²⁴ relative).
    for i in 0..n {
        let (s, t, r) = (
            f64::from(h.signal_m_per_s2[i]),
            f64::from(h.healthy_signal_m_per_s2[i]),
            f64::from(h.residual_m_per_s2[i]),
        );
        assert!(
            (r - (s - t)).abs() <= 6e-8 * (s.abs() + t.abs()) + 1e-30,
            "sample {i}"
        );
    }
    // The analysis thread's residual spectra are of the newest window of that series
    // (the same Stats of the same samples: to the bit).
    let o = e.state().outcome.as_ref().expect("analysed");
    let res = o.residual.as_ref().expect("the residual was analysed");
    let an = res.analysis.as_ref().unwrap();
    let window = e.state().history.last_residual(an.n_samples);
    assert_eq!(an.stats.rms, Stats::of(&window).rms);
    // A crack changes the signal by a small part of its RMS.
    let run_rms = o.run.analysis.as_ref().unwrap().stats.rms;
    // Measured: 1.08 % (0.0437 of 4.043 m/s², the newest 0.1 s of a 0.2-s run); the
    // band allows for the start-up the window holds, and fails a residual that is the
    // run itself (100 %) or nothing.
    let share = an.stats.rms / run_rms;
    assert!((0.003..0.03).contains(&share), "{share}");
    // The window says what it shows.
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, e: &mut Explorer| e.ui(ui), e);
    h.run_steps(3);
    h.get_by_label_contains("Residual: the run minus its healthy twin");
    h.get_by_label_contains("Spectrum of the residual");
}

/// A run whose fault changes nothing (a break of size 0) against its healthy twin: the
/// two runs are the same computation, so the residual is exactly zero at every sample,
/// and so is its spectrum (nothing is left over from the differencing itself).
#[test]
fn a_healthy_run_against_its_twin_leaves_exactly_zero() {
    let settings = Settings {
        breakage_size: 0.0,
        faults: vec!["break@planet1#1,size=0".into()],
        compare_healthy: true,
        duration_s: 0.1,
        analysis_window_s: 0.05,
        ..Settings::default()
    };
    settings.setup().expect("a size-0 break is a valid fault");
    let mut e = Explorer::new(settings, false, || {}).unwrap();
    e.live_options_mut().residual = true;
    e.set_running(true);
    common::finish_run(&mut e, Duration::from_secs(120));
    let h = &e.state().history;
    assert!(!h.residual_m_per_s2.is_empty(), "the twin ran");
    assert!(h.residual_m_per_s2.iter().all(|&r| r == 0.0));
    let o = e.state().outcome.as_ref().expect("analysed");
    let an = o.residual.as_ref().unwrap().analysis.as_ref().unwrap();
    assert_eq!(an.stats.rms, 0.0);
}
