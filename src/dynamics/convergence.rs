//! A convergence check by halving the step (issue 42's `--check-convergence`): the same
//! run at dt/2, its analysed signal against the run's own, by the RMS and by the
//! amplitudes of the run's five strongest spectrum lines — what the engineers who use
//! such models do by hand (dt halved until the result stops changing).

use serde::Serialize;

use super::{RunConfig, Simulation, Validity};
use crate::gearset::GearSet;
use crate::signal::{Analyzer, Window};

/// A run counts as converged when its RMS and each of its five strongest lines change by
/// less than this (relative) with the step halved.
pub const TOLERANCE: f64 = 0.01;

/// How many of the strongest lines are compared.
pub const LINES: usize = 5;

/// What halving the step changed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Convergence {
    /// The halved step, s.
    pub dt_s: f64,
    /// (RMS at dt/2 − RMS) / RMS over the analysed window.
    pub rms_change: f64,
    /// The largest |A_{dt/2} − A| / A over the run's [`LINES`] strongest lines (the
    /// local maxima of its Hann amplitude spectrum above 1e-9 of the largest, DC left
    /// out), at their bins.
    pub lines_change_max: f64,
    /// The lines compared, Hz, strongest first.
    pub lines_hz: Vec<f64>,
    /// |rms_change| and lines_change_max both below [`TOLERANCE`].
    pub converged: bool,
}

impl Convergence {
    /// The verdict's warning where the run did not converge, in words.
    pub fn warning(&self) -> Option<String> {
        (!self.converged).then(|| {
            format!(
                "not converged in the step: with dt halved to {:.3e} s the RMS changed by {:+.2} % and the five strongest lines by up to {:.2} % (tolerance {} %); try a smaller --dt",
                self.dt_s,
                100.0 * self.rms_change,
                100.0 * self.lines_change_max,
                100.0 * TOLERANCE
            )
        })
    }
}

/// Reports sample counts as a run goes; an `Err` stops the run with that reason (the
/// explorer's cancel), `Ok` goes on.
pub type Progress<'a> = &'a mut dyn FnMut(u64) -> Result<(), String>;

/// The analysed signal (samples with `from_s < t`, the preset's analysed channel) of a
/// run of `config` over `duration_s`. `progress` receives sample counts as they are
/// simulated. The error says why it stopped (a diverged run, `progress`'s reason).
pub fn analysed_run(
    gs: &GearSet,
    config: &RunConfig,
    duration_s: f64,
    from_s: f64,
    progress: Progress,
) -> Result<Vec<f64>, String> {
    let samples = config.samples_over(duration_s);
    let mut sim = Simulation::new(gs, config);
    let mut x = Vec::new();
    for i in 0..samples {
        let s = sim.next_sample().map_err(|e| e.to_string())?;
        if s.is_after(from_s) {
            x.push(s.analysed(gs.sensor.model));
        }
        if i % 4096 == 4095 {
            progress(4096)?;
        }
    }
    progress(samples % 4096)?;
    Ok(x)
}

/// The analysed signal of `config` at half its step over `duration_s` ([`analysed_run`]):
/// the halved run, with its step. `progress` receives sample counts (each costs two of
/// the run's steps). The error says why it could not run (a step that does not divide
/// the sample period, a diverged run).
pub fn halved_run(
    gs: &GearSet,
    config: &RunConfig,
    duration_s: f64,
    from_s: f64,
    progress: Progress,
) -> Result<(f64, Vec<f64>), String> {
    let halved = RunConfig {
        dt_s: config.dt_s / 2.0,
        ..config.clone()
    };
    halved
        .validate(gs)
        .map_err(|e| format!("the convergence check's halved step: {e}"))?;
    let x = analysed_run(gs, &halved, duration_s, from_s, progress)
        .map_err(|e| format!("the convergence check's run at dt/2: {e}"))?;
    Ok((halved.dt_s, x))
}

/// The check of a run of `config` whose analysed window (samples with `from_s < t`) was
/// `reference`: its [`halved_run`], compared ([`compare`]).
pub fn check(
    gs: &GearSet,
    config: &RunConfig,
    (duration_s, from_s): (f64, f64),
    reference: &[f64],
    progress: Progress,
) -> Result<Convergence, String> {
    let (dt_s, halved) = halved_run(gs, config, duration_s, from_s, progress)?;
    Ok(compare(reference, &halved, config.sample_rate_hz, dt_s))
}

/// The whole check of a case that has not run yet (the explorer's, on demand): a noise
/// level given as an SNR resolved ([`crate::dynamics::resolve_snr`], a clean pass), the
/// run over `duration_s` and its halved run, compared over samples with `from_s < t`.
/// `progress` receives sample counts, the halved run's counted twice (3 × the run's in
/// all, besides an SNR's clean pass).
pub fn check_case(
    gs: &GearSet,
    config: &RunConfig,
    (duration_s, from_s): (f64, f64),
    progress: Progress,
) -> Result<Convergence, String> {
    config.validate_parameters(gs).map_err(|e| e.to_string())?;
    let (gs, _) = crate::dynamics::resolve_snr(gs, config, from_s, duration_s)?;
    let reference = analysed_run(&gs, config, duration_s, from_s, progress)
        .map_err(|e| format!("the convergence check's run: {e}"))?;
    let mut twice = |k| progress(2 * k);
    check(&gs, config, (duration_s, from_s), &reference, &mut twice)
}

/// A check's outcome into the run's verdict: a run that did not converge, or whose
/// halved run could not run (or diverged), gets a warning (not an error: the run's own
/// output stands). The convergence where it was measured.
pub fn judge(outcome: Result<Convergence, String>, validity: &mut Validity) -> Option<Convergence> {
    match outcome {
        Ok(c) => {
            if let Some(w) = c.warning() {
                validity.add_warning(w);
            }
            Some(c)
        }
        Err(e) => {
            validity.add_warning(format!("convergence not checked: {e}"));
            None
        }
    }
}

/// `reference` (the run) against `halved` (the same window at dt/2, `dt_s` its step),
/// both sampled at `fs_hz`.
pub fn compare(reference: &[f64], halved: &[f64], fs_hz: f64, dt_s: f64) -> Convergence {
    let rms = |x: &[f64]| (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt();
    let rms_change = rms(halved) / rms(reference) - 1.0;
    let mut an = Analyzer::default();
    let a = an.spectrum(reference, fs_hz, Window::Hann, 0);
    let b = an.spectrum(halved, fs_hz, Window::Hann, 0);
    let amp = &a.amplitude;
    // Lines above the numerical floor (1e-9 of the strongest): a signal with fewer than
    // five lines compares those it has.
    let floor = 1e-9 * amp.iter().copied().fold(0.0, f64::max);
    let mut peaks: Vec<usize> = (1..amp.len().saturating_sub(1))
        .filter(|&k| amp[k] > floor && amp[k] > amp[k - 1] && amp[k] >= amp[k + 1])
        .collect();
    peaks.sort_by(|&i, &j| amp[j].total_cmp(&amp[i]));
    peaks.truncate(LINES);
    let lines_change_max = peaks
        .iter()
        .map(|&k| ((b.amplitude[k] - amp[k]) / amp[k]).abs())
        .fold(0.0, f64::max);
    Convergence {
        dt_s,
        rms_change,
        lines_change_max,
        lines_hz: peaks.iter().map(|&k| k as f64 * a.resolution_hz).collect(),
        converged: rms_change.abs() < TOLERANCE && lines_change_max < TOLERANCE,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compare_measures_the_rms_and_the_strongest_lines() {
        let fs = 1000.0;
        // Six lines of falling amplitude, whole cycles in the window.
        let tones = |a: f64| -> Vec<f64> {
            (0..1000)
                .map(|i| {
                    let t = i as f64 / fs;
                    (1..=6)
                        .map(|h| a / h as f64 * (std::f64::consts::TAU * 50.0 * h as f64 * t).sin())
                        .sum()
                })
                .collect()
        };
        let same = compare(&tones(1.0), &tones(1.0), fs, 5e-7);
        assert_eq!((same.rms_change, same.lines_change_max), (0.0, 0.0));
        assert!(same.converged);
        assert_eq!(same.lines_hz, [50.0, 100.0, 150.0, 200.0, 250.0]);
        // 2 % more amplitude: the RMS and every line change by 2 % (to rounding), past
        // the tolerance.
        let more = compare(&tones(1.0), &tones(1.02), fs, 5e-7);
        assert!((more.rms_change - 0.02).abs() < 1e-12, "{more:?}");
        assert!((more.lines_change_max - 0.02).abs() < 1e-12, "{more:?}");
        assert!(!more.converged && more.warning().unwrap().contains("+2.00 %"));
    }
}
