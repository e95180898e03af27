//! The envelope spectrum of the newest analysis window (Fig. 9) in its demodulation band,
//! in Hz or (with the *orders* view) carrier orders.

use super::super::export::PlotId;
use super::super::request::{Request, Requests};
use super::super::state::State;
use super::orders::{self, Which};

/// Draws the pane.
pub fn show(ui: &mut egui::Ui, state: &State) -> Requests {
    if state.live.orders {
        return orders::show(ui, state, Which::Envelope);
    }
    let Some(shown) = super::spectrum::traces(ui, state) else {
        return Requests::new();
    };
    let an = shown.main;
    ui.label(format!(
        "Envelope spectrum (Fig. 9){}, band {:.0}–{:.0} Hz",
        if shown.residual {
            " of the residual"
        } else {
            ""
        },
        an.band_hz[0],
        an.band_hz[1]
    ));
    let rect = super::spectrum::hz_plot(
        ui,
        state,
        &shown,
        (|a| &a.envelope, &an.envelope_peaks),
        [0.0, state.live.envelope_max_hz],
        ("envelope", "|E| (m/s²)"),
    );
    vec![Request::PlotDrawn(PlotId::Envelope, rect)]
}
