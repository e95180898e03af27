//! What the explorer sends to the analysis thread: the newest analysis window of the run,
//! of the healthy twin and of the measured record; the newest carrier revolutions of
//! each when the orders or TSA views are on; the spectrogram's seconds.

use super::analysis::{Request, Trace};
use super::state::State;
use super::{diagnostics, spectrogram};

impl State {
    /// What the analysis thread is to analyse now: the newest window of the run (None:
    /// not a tenth of the window simulated yet).
    pub fn analysis_request(&self) -> Option<Request> {
        let fs = self.applied.sample_rate_hz;
        let window_s = self.settings.analysis_window_s;
        let n = (window_s * fs) as usize;
        let have = self.history.signal_m_per_s2.len();
        // At least a tenth of the window. Paused runs are re-analysed too, so that a new
        // band or window shows without new samples.
        if have < (n / 10).max(256) {
            return None;
        }
        let rpm = self
            .history
            .mean_carrier_rpm(n)
            .unwrap_or(self.applied.set_speed_rpm);
        let options = crate::signal::AnalysisOptions {
            band: self
                .settings
                .band()
                .within(self.loaded.gs().sensor.pass_band_hz(fs)),
            envelope_max_hz: self.live.envelope_max_hz,
            kinematics: Some(self.loaded.kinematics(rpm)),
            ..Default::default()
        };
        let angle_views = self.live.orders || self.live.tsa;
        let diagnostics = angle_views.then(|| {
            let mut o = self.loaded.diagnostics.clone();
            o.orders = self.live.orders;
            o.tsa = self.live.tsa;
            o.indicators = self.live.tsa;
            if !self.live.tsa {
                o.separation = None;
            }
            o.envelope_max_order = self.live.envelope_max_hz / (rpm / 60.0);
            o
        });
        let revolutions = self.live.revolutions;
        let n_revs = diagnostics::samples_for(revolutions, rpm, fs);
        let h = &self.history;
        let run = Trace {
            signal_m_per_s2: h.last_signal(n),
            fs_hz: fs,
            revolutions: angle_views
                .then(|| diagnostics::last_revolutions(h, n_revs, false))
                .flatten(),
        };
        let healthy = (!h.healthy_signal_m_per_s2.is_empty()).then(|| Trace {
            signal_m_per_s2: h.last_healthy_signal(n),
            fs_hz: fs,
            revolutions: angle_views
                .then(|| diagnostics::last_revolutions(h, n_revs, true))
                .flatten(),
        });
        // The residual's spectra (the Hz spectra; the orders view keeps the run's).
        let residual = (self.live.residual && !h.residual_m_per_s2.is_empty()).then(|| Trace {
            signal_m_per_s2: h.last_residual(n),
            fs_hz: fs,
            revolutions: None,
        });
        let t_end = self.simulated_s();
        let measured = self.measured.as_ref().map(|m| Trace {
            signal_m_per_s2: m.window(t_end, window_s),
            fs_hz: m.fs_hz,
            revolutions: angle_views.then(|| m.last_revolutions(t_end, revolutions + 1.0)),
        });
        let spectrogram = self.live.spectrogram.then(|| {
            let m = (spectrogram::SPAN_S * fs) as usize;
            let first = h.times_s.len().saturating_sub(m);
            spectrogram::Input {
                signal_m_per_s2: h.last_signal(m),
                carrier_rpm: h
                    .carrier_rpm
                    .range(first..)
                    .map(|&v| f64::from(v))
                    .collect(),
                t0_s: h.times_s.get(first).copied().unwrap_or(0.0),
            }
        });
        Some(Request {
            run,
            healthy,
            residual,
            measured,
            options,
            diagnostics,
            spectrogram,
        })
    }
}
