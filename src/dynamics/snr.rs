//! A noise level given as a signal-to-noise ratio (`[daq] snr_db`, `--snr-db`): the
//! clean signal's RMS is measured by a first pass of the same run, and the noise RMS set
//! from it, so the noisy run's analysed window has the asked SNR.

use super::{RunConfig, Simulation};
use crate::gearset::{Daq, GearSet};

/// What a clean pass measured, for the user: the analysed channel's RMS over the window
/// and the noise RMS set from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnrLevel {
    /// The asked SNR, dB.
    pub snr_db: f64,
    /// The clean signal's RMS over the window, m/s² (the accelerometer's resonance in it).
    pub signal_rms_m_per_s2: f64,
    /// The noise RMS that gives `snr_db`, m/s².
    pub noise_rms_m_per_s2: f64,
}

/// `gs` with `[daq] snr_db` turned into `noise_m_per_s2_rms`: a clean pass of `config`
/// (the chain's accelerometer kept, its noise and ADC off) measures the RMS of the
/// analysed channel over samples with `from_s < t <= to_s`, and the noise is that RMS
/// times 10^(−snr/20). Without `snr_db`, `gs` unchanged and no level. The pass costs as
/// much as the run itself. The error says why the pass could not measure (a diverged
/// run, an empty window, a silent signal).
pub fn resolve_snr(
    gs: &GearSet,
    config: &RunConfig,
    from_s: f64,
    to_s: f64,
) -> Result<(GearSet, Option<SnrLevel>), String> {
    let Some(snr_db) = gs.daq.snr_db else {
        return Ok((gs.clone(), None));
    };
    let mut clean = gs.clone();
    clean.daq = Daq {
        accelerometer: gs.daq.accelerometer,
        ..Daq::default()
    };
    config.validate(&clean).map_err(|e| e.to_string())?;
    let mut sim = Simulation::new(&clean, config);
    let samples = config.samples_over(to_s);
    let (mut sum_sq, mut n) = (0.0, 0u64);
    for _ in 0..samples {
        let s = sim
            .next_sample()
            .map_err(|e| format!("snr_db: the clean pass that measures the signal failed: {e}"))?;
        if s.is_after(from_s) {
            let x = s.analysed(gs.sensor.model);
            sum_sq += x * x;
            n += 1;
        }
    }
    let signal_rms_m_per_s2 = (sum_sq / n.max(1) as f64).sqrt();
    if n == 0 || signal_rms_m_per_s2.is_nan() || signal_rms_m_per_s2 <= 0.0 {
        return Err(format!(
            "snr_db: the clean signal from {from_s} s to {to_s} s has no power ({n} samples, RMS {signal_rms_m_per_s2}): give noise_m_per_s2_rms instead"
        ));
    }
    let noise_rms_m_per_s2 = Daq::noise_rms_for_snr(signal_rms_m_per_s2, snr_db);
    let mut out = gs.clone();
    out.daq.snr_db = None;
    out.daq.noise_m_per_s2_rms = noise_rms_m_per_s2;
    Ok((
        out,
        Some(SnrLevel {
            snr_db,
            signal_rms_m_per_s2,
            noise_rms_m_per_s2,
        }),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_noisy_runs_window_has_the_asked_snr_and_an_unresolved_one_is_refused() {
        let mut gs = GearSet::load("yang2017").unwrap();
        gs.daq.snr_db = Some(20.0);
        let config = RunConfig::paper(237.0);
        assert!(
            config
                .validate(&gs)
                .unwrap_err()
                .to_string()
                .contains("snr-db")
        );
        let (from, to) = (0.1, 0.3);
        let (noisy, level) = resolve_snr(&gs, &config, from, to).unwrap();
        let level = level.unwrap();
        assert_eq!(noisy.daq.snr_db, None);
        // The same run with and without the noise: their difference is the noise alone.
        let run = |g: &GearSet| {
            let mut sim = Simulation::new(g, &config);
            let mut x = Vec::new();
            while sim.time_s() < to - 1e-9 {
                let s = sim.next_sample().unwrap();
                if s.is_after(from) {
                    x.push(s.analysed(g.sensor.model));
                }
            }
            x
        };
        let mut clean_gs = gs.clone();
        clean_gs.daq.snr_db = None;
        let (clean, with_noise) = (run(&clean_gs), run(&noisy));
        let rms = |v: &mut dyn Iterator<Item = f64>| {
            let (s, n) = v.fold((0.0, 0.0), |(s, n), x| (s + x * x, n + 1.0));
            (s / n).sqrt()
        };
        let signal = rms(&mut clean.iter().copied());
        assert_eq!(signal, level.signal_rms_m_per_s2);
        let noise = rms(&mut clean.iter().zip(&with_noise).map(|(a, b)| b - a));
        let snr = 20.0 * (signal / noise).log10();
        // 8 000 noise samples: their RMS scatters by 1/√16 000 = 0.8 %, 0.07 dB; 0.25 dB
        // is 3.5 of those.
        assert!((snr - 20.0).abs() < 0.25, "SNR {snr} dB");
    }
}
