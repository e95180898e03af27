//! What each exportable plot shows, as a table (the *Export* menu's CSV): every trace
//! of the plot at full resolution over what the plot spans — the samples of the time
//! window, the bins up to the spectrum's right end — not the decimated points drawn.

use super::export::{PlotId, Table};
use super::history::History;
use super::state::State;
use crate::signal::Spectrum;

/// The mesh stiffness over `window` (s): `time_s`, then `k_spN_n_per_m` for every sun
/// mesh and `k_rpN_n_per_m` for every ring mesh (the `stiffness` command's columns),
/// then the healthy twin's as `healthy_k_…` when it runs.
pub fn stiffness(h: &History, window: (f64, f64)) -> Table {
    let range = h.range(window.0, window.1);
    let names = crate::io::mesh_column_names(h.stiffness_n_per_m.len() / 2);
    let twin = h.healthy_stiffness_n_per_m.iter().any(|s| !s.is_empty());
    let mut header = vec!["time_s".to_string()];
    header.extend(names.iter().cloned());
    if twin {
        header.extend(names.iter().map(|n| format!("healthy_{n}")));
    }
    let rows = range
        .map(|i| {
            let mut r = vec![h.times_s[i]];
            r.extend(h.stiffness_n_per_m.iter().map(|s| f64::from(s[i])));
            if twin {
                r.extend(h.healthy_stiffness_n_per_m.iter().map(|s| f64::from(s[i])));
            }
            r
        })
        .collect();
    Table { header, rows }
}

/// The waveform over `window` (s): `time_s`, `signal_m_per_s2`, and with the healthy twin
/// `healthy_signal_m_per_s2` and `residual_m_per_s2` (the run minus the twin).
pub fn waveform(h: &History, window: (f64, f64)) -> Table {
    let range = h.range(window.0, window.1);
    let twin = !h.healthy_signal_m_per_s2.is_empty();
    let mut header = vec!["time_s".to_string(), "signal_m_per_s2".to_string()];
    if twin {
        header.push("healthy_signal_m_per_s2".into());
        header.push("residual_m_per_s2".into());
    }
    let rows = range
        .map(|i| {
            let mut r = vec![h.times_s[i], f64::from(h.signal_m_per_s2[i])];
            if twin {
                r.push(f64::from(h.healthy_signal_m_per_s2[i]));
                r.push(f64::from(h.residual_m_per_s2[i]));
            }
            r
        })
        .collect();
    Table { header, rows }
}

/// A spectrum's bins in [`min_hz`, `max_hz`]: `frequency_hz` and one column per trace
/// (`name` the column's, e.g. `amplitude_m_per_s2`); a trace with other bins than the
/// first (a measured record at its own rate) is left out, its name listed in the
/// returned note.
pub fn spectra(traces: &[(&str, &Spectrum)], (min_hz, max_hz): (f64, f64)) -> (Table, Vec<String>) {
    let Some((_, first)) = traces.first() else {
        return (Table::default(), Vec::new());
    };
    let same = |s: &Spectrum| {
        s.resolution_hz == first.resolution_hz && s.amplitude.len() == first.amplitude.len()
    };
    let (kept, left): (Vec<_>, Vec<_>) = traces.iter().partition(|(_, s)| same(s));
    let mut header = vec!["frequency_hz".to_string()];
    header.extend(kept.iter().map(|(n, _)| (*n).to_string()));
    let rows = (0..first.amplitude.len())
        .filter(|&k| (min_hz..=max_hz).contains(&first.frequency_hz(k)))
        .map(|k| {
            let mut r = vec![first.frequency_hz(k)];
            r.extend(kept.iter().map(|(_, s)| s.amplitude[k]));
            r
        })
        .collect();
    (
        Table { header, rows },
        left.iter().map(|(n, _)| (*n).to_string()).collect(),
    )
}

/// What plot `p` shows, as a table, and what it leaves out.
pub fn table(state: &State, p: PlotId) -> Result<(Table, Option<String>), String> {
    let window = state.time_window();
    let (pick, span): (fn(&crate::signal::Analysis) -> &crate::signal::Spectrum, _) = match p {
        PlotId::Stiffness => return Ok((stiffness(&state.history, window), None)),
        PlotId::Waveform => return Ok((waveform(&state.history, window), None)),
        PlotId::Spectrum => (
            |a| &a.spectrum,
            (state.live.spectrum_min_hz, state.live.spectrum_max_hz),
        ),
        PlotId::Envelope => (|a| &a.envelope, (0.0, state.live.envelope_max_hz)),
    };
    let o = state
        .outcome
        .as_ref()
        .ok_or("no spectrum yet: the analysis starts once a tenth of its window is simulated")?;
    let shown = o
        .hz_traces(state.live.residual)
        .map_err(|e| format!("analysis: {e}"))?;
    let main = if shown.residual {
        "residual_amplitude_m_per_s2"
    } else {
        "amplitude_m_per_s2"
    };
    let mut traces = vec![(main, pick(shown.main))];
    traces.extend(
        shown
            .healthy
            .map(|a| ("healthy_amplitude_m_per_s2", pick(a))),
    );
    traces.extend(
        shown
            .measured
            .map(|a| ("measured_amplitude_m_per_s2", pick(a))),
    );
    let (table, left) = spectra(&traces, span);
    let note = (!left.is_empty()).then(|| {
        format!(
            "{} left out: its bins differ from the run's (another rate or window)",
            left.join(", ")
        )
    });
    Ok((table, note))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spectra_share_their_bins_and_a_record_at_another_rate_is_named() {
        let s = |res: f64, n: usize| Spectrum {
            resolution_hz: res,
            window_resolution_hz: res,
            amplitude: (0..n).map(|k| k as f64).collect(),
        };
        let (run, twin, record) = (s(2.0, 10), s(2.0, 10), s(1.0, 20));
        let (t, left) = spectra(
            &[
                ("amplitude_m_per_s2", &run),
                ("healthy_m_per_s2", &twin),
                ("measured_m_per_s2", &record),
            ],
            (4.0, 9.0),
        );
        assert_eq!(
            t.header,
            ["frequency_hz", "amplitude_m_per_s2", "healthy_m_per_s2"]
        );
        // Bins 2, 3, 4 (4, 6, 8 Hz) lie in [4, 9] Hz.
        assert_eq!(
            t.rows,
            vec![
                vec![4.0, 2.0, 2.0],
                vec![6.0, 3.0, 3.0],
                vec![8.0, 4.0, 4.0]
            ]
        );
        assert_eq!(left, ["measured_m_per_s2"]);
    }
}
