//! The sensor signal over the time window (Fig. 7) with the healthy twin and a measured
//! record, or the residual (the run minus its twin) alone.

use super::super::export::PlotId;
use super::super::plot_cache::PlotCache;
use super::super::plots;
use super::super::request::Requests;
use super::super::state::State;

/// Draws the pane.
pub fn show(ui: &mut egui::Ui, state: &State, cache: &mut PlotCache) -> Requests {
    let compare = state.compares_healthy();
    let residual = compare && state.live.residual;
    let sensor = match (residual, state.loaded.gs().sensor.model) {
        (true, _) => "Residual: the run minus its healthy twin (the fault's signature)",
        (_, crate::gearset::SensorModel::TransferPath) => "Housing sensor (transfer path)",
        _ => "Ring sensor (Fig. 7)",
    };
    let key = match (residual, compare, state.measured.is_some()) {
        (true, ..) => "",
        (_, true, true) => ": blue, healthy twin grey, measured record white",
        (_, true, false) => ": blue, healthy twin grey",
        (_, false, true) => ": blue, measured record white",
        _ => "",
    };
    ui.label(format!("{sensor}{key}; the playhead red"));
    super::time_plot(ui, PlotId::Waveform, |ui, h| {
        plots::waveform(
            ui,
            (&state.history, cache),
            state.time_window(),
            state.shown_time_s(),
            (compare, residual),
            state.measured.as_ref(),
            h,
        )
    })
}
