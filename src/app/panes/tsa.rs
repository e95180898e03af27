//! The carrier TSA and, when the planets were separated, their averages, with the
//! condition indicators in the captions (`analyze --tsa --planet-separation
//! --indicators`).

use super::super::request::Requests;
use super::super::state::State;
use super::super::tsa_plot;

/// Draws the pane.
pub fn show(ui: &mut egui::Ui, state: &State) -> Requests {
    let pending = "The TSA appears with the next analysis.";
    let Some(o) = state.outcome.as_ref() else {
        ui.label(pending);
        return Requests::new();
    };
    match &o.run.diagnostics {
        // An outcome from before the view was switched on has no TSA yet.
        Some(Ok(d)) if d.tsa.is_none() => {
            ui.label(pending);
        }
        Some(Ok(d)) => {
            let name = state.measured.as_ref().map_or("", |m| m.name.as_str());
            let t = tsa_plot::TsaTraces {
                run: d,
                healthy: super::diag(o.healthy.as_ref()),
                measured: super::diag(o.measured.as_ref()).map(|m| (name, m)),
            };
            if let Some(Some(Err(e))) = o.measured.as_ref().map(|t| &t.diagnostics) {
                ui.colored_label(super::ERROR, format!("measured record, TSA: {e}"));
            }
            // The carrier's caption takes two lines; with the planets' averages, theirs
            // one and a line per planet more.
            let line = ui.text_style_height(&egui::TextStyle::Body) + 4.0;
            let (plots, lines) = if state.loaded.diagnostics.separation.is_some() {
                (2.0, 3.0 + state.loaded.gs().planet_count() as f32)
            } else {
                (1.0, 2.0)
            };
            let h = ((ui.available_height() - lines * line) / plots).max(60.0);
            tsa_plot::carrier(ui, t, h);
            tsa_plot::planets(ui, t, h);
        }
        Some(Err(e)) => {
            ui.colored_label(super::ERROR, format!("TSA: {e}"));
        }
        None => {
            ui.label(pending);
        }
    }
    Requests::new()
}
