//! The spectrum of the newest analysis window (Fig. 8) in Hz, with the healthy twin, a
//! measured record and the labelled peaks, or the residual's alone; in carrier orders
//! with the *orders* view ([`super::orders`]). [`hz_plot`] draws the envelope pane's too.

use super::super::analysis::HzTraces;
use super::super::export::PlotId;
use super::super::plots;
use super::super::request::{Request, Requests};
use super::super::state::State;
use super::orders::{self, Which};
use crate::signal::{Analysis, Peak, Spectrum};

/// Draws the pane.
pub fn show(ui: &mut egui::Ui, state: &State) -> Requests {
    if state.live.orders {
        return orders::show(ui, state, Which::Spectrum);
    }
    let Some(shown) = traces(ui, state) else {
        return Requests::new();
    };
    let an = shown.main;
    let of_run = state
        .outcome
        .as_ref()
        .and_then(|o| o.run.analysis.as_ref().ok())
        .map_or(f64::NAN, |a| a.stats.rms);
    ui.label(if shown.residual {
        format!(
            "Spectrum of the residual (run − healthy twin), newest {:.2} s · RMS {:.4} m/s² ({:.2} % of the run's {:.3})",
            an.n_samples as f64 / an.fs_hz,
            an.stats.rms,
            100.0 * an.stats.rms / of_run,
            of_run
        )
    } else {
        format!(
            "Spectrum (Fig. 8) of the newest {:.2} s · RMS {:.3} m/s²{}",
            an.n_samples as f64 / an.fs_hz,
            an.stats.rms,
            shown
                .measured
                .map_or_else(String::new, |m| format!(" (measured {:.3})", m.stats.rms))
        )
    });
    let live = &state.live;
    let rect = hz_plot(
        ui,
        state,
        &shown,
        (|a| &a.spectrum, &an.spectrum_peaks),
        [live.spectrum_min_hz, live.spectrum_max_hz],
        ("spectrum", "|S| (m/s²)"),
    );
    vec![Request::PlotDrawn(PlotId::Spectrum, rect)]
}

/// The Hz traces the spectra show, or None with the reason drawn (no analysis yet, the
/// analysis failed).
pub(super) fn traces<'a>(ui: &mut egui::Ui, state: &'a State) -> Option<HzTraces<'a>> {
    let Some(o) = state.outcome.as_ref() else {
        ui.label("Spectra appear once a tenth of the analysis window has been simulated.");
        return None;
    };
    if let Some(Err(e)) = o.measured.as_ref().map(|t| &t.analysis) {
        ui.colored_label(super::ERROR, format!("measured record: {e}"));
    }
    match o.hz_traces(state.live.residual) {
        Ok(t) => Some(t),
        Err(e) => {
            ui.colored_label(super::ERROR, format!("analysis: {e}"));
            None
        }
    }
}

/// Draws one Hz spectrum of `shown` (`pick` of each trace and the run's peaks) over
/// `[min_x, max_x]` Hz with its colour key, filling the pane; `(id, y_label)`. Returns
/// where it was drawn.
pub(super) fn hz_plot(
    ui: &mut egui::Ui,
    state: &State,
    shown: &HzTraces<'_>,
    (pick, peaks): (fn(&Analysis) -> &Spectrum, &[Peak]),
    [min_x, max_x]: [f64; 2],
    (id, y_label): (&str, &str),
) -> egui::Rect {
    let run_label = if shown.residual {
        "faulty − healthy"
    } else {
        state.run_label()
    };
    // The colours, as the legends (off by default) would name them.
    let mut key = vec![format!("{run_label} blue")];
    key.extend(shown.healthy.map(|_| "healthy twin grey".to_string()));
    key.extend(shown.measured.map(|_| "measured white".to_string()));
    key.push("labelled peaks red".into());
    key.extend(
        state
            .highlight
            .as_ref()
            .map(|c| format!("lesson's {} green", c.label)),
    );
    ui.label(egui::RichText::new(key.join(", ")).small());
    let measured_name = state.measured.as_ref().map_or("", |m| m.name.as_str());
    let top = ui.cursor().min.y;
    let h = super::plot_height(ui);
    plots::SpectrumPlot {
        id,
        spectrum: pick(shown.main),
        healthy: shown.healthy.map(pick),
        measured: shown.measured.map(|x| (measured_name, pick(x))),
        cursors: &shown.main.cursors,
        marked: plots::labelled(peaks),
        min_x,
        max_x,
        x_label: "f (Hz)",
        y_label,
        run_label,
        highlight: state.highlight.as_ref(),
    }
    .show(ui, h);
    super::drawn(ui, top)
}
