//! The analysis module against known signals.

use std::f64::consts::TAU;

use gearscope::gearset::{GearSet, Kinematics};
use gearscope::signal::{
    AnalysisOptions, Analyzer, BandChoice, BandPass, FftCache, Stats, Window, cursors, find_peaks,
};
use proptest::prelude::*;

mod common;
use common::noise;

fn sine(fs: f64, n: usize, f: f64, a: f64) -> Vec<f64> {
    (0..n)
        .map(|i| a * (TAU * f * i as f64 / fs).sin())
        .collect()
}

/// A sine of amplitude A on a bin reads A (Hann, rectangular) and anywhere within 0.1 %
/// with the flat-top window (its scalloping loss is < 0.01 dB).
#[test]
fn sine_amplitude_and_frequency() {
    let fs = 40_000.0;
    let mut fft = FftCache::default();
    let x = sine(fs, 40_000, 2500.0, 3.0);
    for w in [Window::Hann, Window::Rectangular, Window::Flattop] {
        let s = fft.amplitude_spectrum(&x, fs, w, 0);
        let (k, &a) = s
            .amplitude
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap();
        assert_eq!(s.frequency_hz(k), 2500.0, "{w:?}");
        assert!(
            (a - 3.0).abs() < 1e-9 * 3.0 + 1e-3 * f64::from(w == Window::Flattop),
            "{w:?}: {a}"
        );
    }
    // Off-bin (2500.4 Hz) with the flat-top window.
    let s = fft.amplitude_spectrum(&sine(fs, 40_000, 2500.4, 3.0), fs, Window::Flattop, 0);
    let a = s.amplitude.iter().cloned().fold(0.0, f64::max);
    assert!((a - 3.0).abs() < 3e-3 * 3.0, "{a}");
    // Zero-padding refines the grid: resolution fs / padded length.
    assert_eq!(
        fft.amplitude_spectrum(&x, fs, Window::Hann, 80_000)
            .resolution_hz,
        0.5
    );
}

/// Parseval: with the rectangular window, Σ (A_k²/2) over bins (DC once) equals the mean
/// square, to round-off.
#[test]
fn parseval() {
    let x: Vec<f64> = noise(4096, 1.0, 7).iter().map(|v| v + 0.3).collect();
    let s = FftCache::default().amplitude_spectrum(&x, 1000.0, Window::Rectangular, 0);
    let n = s.amplitude.len() - 1;
    let power: f64 = s
        .amplitude
        .iter()
        .enumerate()
        .map(|(k, a)| if k == 0 || k == n { a * a } else { a * a / 2.0 })
        .sum();
    let ms = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
    assert!((power - ms).abs() < 1e-10 * ms, "{power} vs {ms}");
}

/// Hilbert transform of a cosine is a sine (on whole periods, exact to round-off).
#[test]
fn hilbert_of_cosine_is_sine() {
    let (fs, n) = (1000.0, 1000);
    let x: Vec<f64> = (0..n).map(|i| (TAU * 50.0 * i as f64 / fs).cos()).collect();
    let z = FftCache::default().analytic(&x);
    for (i, c) in z.iter().enumerate() {
        let want = (TAU * 50.0 * i as f64 / fs).sin();
        assert!((c.im - want).abs() < 1e-10 && (c.re - x[i]).abs() < 1e-10);
    }
}

/// One pass of the order-4 band-pass is −3 dB at the band edges (to 0.01 dB), ~0 dB at
/// the geometric centre, and below −55 dB an octave outside (prototype frequency
/// Ω = |f² − f₀²|/(f B) = 5.2 there, 80 log10 5.2 = 57 dB); forward–backward filtering
/// has zero phase (an in-band sine comes out unshifted).
#[test]
fn bandpass_edges_stopband_and_zero_phase() {
    let fs = 40_000.0;
    let f = BandPass::new(1700.0, 2500.0, 4, fs).unwrap();
    let db = |hz: f64| 20.0 * f.magnitude(hz, fs).log10();
    assert!((db(1700.0) + 3.0103).abs() < 0.01, "{}", db(1700.0));
    assert!((db(2500.0) + 3.0103).abs() < 0.01, "{}", db(2500.0));
    assert!(db((1700.0_f64 * 2500.0).sqrt()).abs() < 0.01);
    assert!(
        db(850.0) < -55.0 && db(5000.0) < -55.0,
        "{} {}",
        db(850.0),
        db(5000.0)
    );
    let x = sine(fs, 8000, 2060.0, 1.0);
    let y = f.filtfilt(&x).unwrap();
    // Away from the edges the output equals the input (|H|² ≈ 1 at 2060 Hz, no delay).
    let gain = f.magnitude(2060.0, fs).powi(2);
    for i in 2000..6000 {
        assert!(
            (y[i] - gain * x[i]).abs() < 1e-3,
            "i {i}: {} vs {}",
            y[i],
            x[i]
        );
    }
}

/// A 2.1 kHz carrier modulated at 13.2 Hz (depth 0.5) and 4 Hz (0.2) gives envelope
/// peaks at 13.2 and 4 Hz with amplitudes 0.5 and 0.2 (carrier 1), within 2 %
/// (the band-pass's passband ripple on the sidebands and the Hann window's bins).
#[test]
fn am_signal_gives_envelope_peaks_at_the_modulation_frequencies() {
    let (fs, n) = (40_000.0, 200_000); // 5 s: 13.2 and 4 Hz are on 0.2 Hz bins
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            (1.0 + 0.5 * (TAU * 13.2 * t).cos() + 0.2 * (TAU * 4.0 * t).cos())
                * (TAU * 2100.0 * t).cos()
        })
        .collect();
    let s = Analyzer::default()
        .envelope_spectrum(&x, fs, [1700.0, 2500.0], 4, Window::Hann, 0)
        .unwrap();
    let peaks = find_peaks(&s, 0.5, 50.0, 2, &[]);
    assert!(
        (peaks[0].hz - 13.2).abs() < 1e-9 && (peaks[0].amplitude - 0.5).abs() < 0.01,
        "{peaks:?}"
    );
    assert!(
        (peaks[1].hz - 4.0).abs() < 1e-9 && (peaks[1].amplitude - 0.2).abs() < 0.004,
        "{peaks:?}"
    );
}

/// The kurtogram finds the resonance band of an impulse train buried in noise that is
/// 3× stronger (RMS) and in a 500 Hz tone 10× stronger.
#[test]
fn kurtogram_finds_the_band_of_buried_impulses() {
    let (fs, n) = (20_000.0, 40_000);
    let mut x = noise(n, 1.0, 42);
    let period = (fs / 23.0) as usize; // impulses at 23 Hz
    for start in (100..n).step_by(period) {
        for j in 0..400.min(n - start) {
            let t = j as f64 / fs;
            x[start + j] += 4.0 * (-t * 600.0).exp() * (TAU * 6000.0 * t).sin();
        }
    }
    for (i, v) in x.iter_mut().enumerate() {
        *v += 10.0 * (TAU * 500.0 * i as f64 / fs).sin();
    }
    let mut an = Analyzer::default();
    let (band, pick) = an.band(&x, fs, BandChoice::Auto).unwrap();
    let pick = pick.unwrap();
    assert!(band[0] < 6000.0 && band[1] > 6000.0, "{band:?} {pick:?}");
    assert!(
        pick.bandwidth_hz <= 2500.0 && pick.kurtosis > 1.0,
        "{pick:?}"
    );
}

/// Limited to a pass band (an anti-alias filtered signal's 0.4 fs), the kurtogram keeps
/// its pick inside it: impulses ringing at 9 kHz (fs = 20 kHz) are passed over for bands
/// below 8 kHz, and the band found lies wholly below the limit.
#[test]
fn kurtogram_stays_inside_a_pass_band() {
    let (fs, n) = (20_000.0, 40_000);
    let mut x = noise(n, 1.0, 7);
    let period = (fs / 23.0) as usize;
    for start in (100..n).step_by(period) {
        for j in 0..400.min(n - start) {
            let t = j as f64 / fs;
            x[start + j] += 4.0 * (-t * 600.0).exp() * (TAU * 9000.0 * t).sin();
        }
    }
    let mut an = Analyzer::default();
    let (free, _) = an.band(&x, fs, BandChoice::Auto).unwrap();
    assert!(free[0] < 9000.0 && free[1] > 9000.0, "{free:?}");
    let (band, _) = an.band(&x, fs, BandChoice::Auto.within(8000.0)).unwrap();
    assert!(band[1] <= 8000.0 && band[0] < band[1], "{band:?}");
    assert_eq!(BandChoice::Auto.within(f64::INFINITY), BandChoice::Auto);
}

/// Limited to bands above a frequency (the gallery's: above the mesh frequency), the
/// kurtogram passes over impulses ringing low for those ringing high: impulses at 800 Hz
/// and, weaker, at 6 kHz; free, it picks the 800-Hz band; above 2 kHz, the 6-kHz one.
#[test]
fn kurtogram_stays_above_a_lower_limit() {
    let (fs, n) = (20_000.0, 40_000);
    let mut x = noise(n, 0.2, 11);
    let period = (fs / 23.0) as usize;
    for start in (100..n).step_by(period) {
        for j in 0..400.min(n - start) {
            let t = j as f64 / fs;
            x[start + j] += (-t * 600.0).exp()
                * (8.0 * (TAU * 800.0 * t).sin() + 0.6 * (TAU * 6000.0 * t).sin());
        }
    }
    let mut an = Analyzer::default();
    let (free, _) = an.band(&x, fs, BandChoice::Auto).unwrap();
    assert!(free[0] < 800.0 && free[1] > 800.0, "{free:?}");
    let (band, _) = an.band(&x, fs, BandChoice::Auto.above(2000.0)).unwrap();
    assert!(
        band[0] >= 2000.0 && band[0] < 6000.0 && band[1] > 6000.0,
        "{band:?}"
    );
    // Both limits at once, and a fixed band left as it is.
    let both = BandChoice::Auto.within(8000.0).above(2000.0);
    assert_eq!(both, BandChoice::AutoIn(2000.0, 8000.0));
    assert_eq!(both.within(7000.0), BandChoice::AutoIn(2000.0, 7000.0));
    assert_eq!(
        BandChoice::Fixed(1.0, 2.0).above(5.0),
        BandChoice::Fixed(1.0, 2.0)
    );
}

/// Peaks are labelled with the nearest characteristic frequency.
#[test]
fn cursors_label_peaks() {
    let gs = GearSet::load("yang2017").unwrap();
    let k = Kinematics::new(&gs, 237.0);
    let cs = cursors(&k, 20_000.0);
    let has = |l: &str| cs.iter().any(|c| c.label == l);
    assert!(has("f_c") && has("f_p+f_c") && has("f_p-f_c") && has("7f_m") && has("7f_m-2f_c"));
    let fs = 40_000.0;
    let x: Vec<f64> = sine(fs, 160_000, 7.0 * k.mesh_hz, 2.0)
        .iter()
        .zip(sine(fs, 160_000, k.planet_hz + k.carrier_hz, 1.0))
        .map(|(a, b)| a + b)
        .collect();
    let s = FftCache::default().amplitude_spectrum(&x, fs, Window::Hann, 0);
    let peaks = find_peaks(&s, 0.5, 20_000.0, 2, &cs);
    assert_eq!(peaks[0].label.as_deref(), Some("7f_m"), "{peaks:?}");
    assert_eq!(peaks[1].label.as_deref(), Some("f_p+f_c"), "{peaks:?}");
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let mut an = Analyzer::default();
    let opts = AnalysisOptions::default();
    assert!(an.analyze(&[1.0; 10], 40_000.0, &opts).is_err());
    let mut x = sine(40_000.0, 1000, 100.0, 1.0);
    x[17] = f64::NAN;
    assert!(
        an.analyze(&x, 40_000.0, &opts)
            .unwrap_err()
            .to_string()
            .contains("sample 17")
    );
    let ok = sine(40_000.0, 1000, 100.0, 1.0);
    for band in [
        (3000.0, 2000.0),
        (0.0, 100.0),
        (100.0, 20_000.0),
        (-5.0, 10.0),
    ] {
        let o = AnalysisOptions {
            band: BandChoice::Fixed(band.0, band.1),
            ..opts
        };
        assert!(an.analyze(&ok, 40_000.0, &o).is_err(), "{band:?}");
    }
}

#[test]
fn stats_of_a_sine() {
    // RMS A/√2, crest √2, kurtosis 1.5 for a sine over whole periods.
    let s = Stats::of(&sine(1000.0, 1000, 10.0, 2.0));
    assert!((s.rms - 2.0 / 2f64.sqrt()).abs() < 1e-12);
    assert!((s.crest_factor - 2f64.sqrt()).abs() < 1e-6);
    assert!((s.kurtosis - 1.5).abs() < 1e-9);
    assert!((s.peak_to_peak - 4.0).abs() < 1e-6);
}

proptest! {
    /// Spectra are linear in amplitude and non-negative; RMS scales with |gain|; the
    /// statistics are invariant to the sign of the signal.
    #[test]
    fn spectrum_scales_linearly(gain in -100.0f64..100.0, seed in 1u64..1000) {
        let x = noise(512, 1.0, seed);
        let y: Vec<f64> = x.iter().map(|v| v * gain).collect();
        let mut fft = FftCache::default();
        let (sx, sy) = (fft.amplitude_spectrum(&x, 100.0, Window::Hann, 0), fft.amplitude_spectrum(&y, 100.0, Window::Hann, 0));
        for (a, b) in sx.amplitude.iter().zip(&sy.amplitude) {
            prop_assert!(*b >= 0.0);
            prop_assert!((a * gain.abs() - b).abs() <= 1e-9 * (1.0 + b));
        }
        let (stx, sty) = (Stats::of(&x), Stats::of(&y));
        prop_assert!((stx.rms * gain.abs() - sty.rms).abs() <= 1e-9 * (1.0 + sty.rms));
        if gain.abs() > 1e-6 {
            prop_assert!((stx.kurtosis - sty.kurtosis).abs() <= 1e-6 * stx.kurtosis);
        }
    }
}
