//! The explorer's views, one file each: the gear stage, the mesh stiffness, the sensor
//! waveform, the spectrogram, the spectrum, the envelope spectrum and the TSA. Each is a
//! function of the [`State`] that returns what the user asked for ([`Requests`]); the
//! tiles (`layout.rs`) place them. A new view is a file here, a [`Pane`] variant and
//! its line in [`show`].

mod envelope;
mod gear;
mod orders;
mod spectrogram;
mod spectrum;
mod stiffness;
mod tsa;
mod waveform;

use super::analysis::TraceOutcome;
use super::pane::Pane;
use super::plot_cache::PlotCache;
use super::request::Requests;
use super::state::State;
use crate::signal::diagnose::Diagnostics;

pub use spectrogram::Spectrogram;

/// What the views keep between frames that is not state: the time plots' decimated
/// series and the spectrogram's texture.
#[derive(Default)]
pub struct Caches {
    /// The time plots' decimated series (see [`PlotCache`]).
    pub plots: PlotCache,
    /// The spectrogram's texture, rebuilt once per analysis.
    pub spectrogram: Spectrogram,
}

/// Draws `pane` into `ui` (the tile's area) and returns what the user asked for.
pub fn show(pane: Pane, ui: &mut egui::Ui, state: &State, caches: &mut Caches) -> Requests {
    super::plots::set_legends(ui.ctx(), state.live.legends);
    match pane {
        Pane::Gear => gear::show(ui, state),
        Pane::Stiffness => stiffness::show(ui, state, &mut caches.plots),
        Pane::Waveform => waveform::show(ui, state, &mut caches.plots),
        Pane::Spectrogram => caches.spectrogram.show(ui, state),
        Pane::Spectrum => spectrum::show(ui, state),
        Pane::Envelope => envelope::show(ui, state),
        Pane::Tsa => tsa::show(ui, state),
    }
}

const ERROR: egui::Color32 = egui::Color32::from_rgb(255, 110, 110);

/// Where a plot was drawn: from `top` (the cursor's y before it) to the cursor's y
/// after it, across the pane (the *Export* menu's PNG of a plot).
fn drawn(ui: &egui::Ui, top: f32) -> egui::Rect {
    egui::Rect::from_x_y_ranges(ui.max_rect().x_range(), top..=ui.cursor().min.y)
}

/// The height left in the pane for a plot, points (at least a readable minimum).
fn plot_height(ui: &egui::Ui) -> f32 {
    (ui.available_height() - 4.0).max(60.0)
}

/// The diagnostics of a trace, when they were computed and succeeded.
fn diag(t: Option<&TraceOutcome>) -> Option<&Diagnostics> {
    t?.diagnostics.as_ref()?.as_ref().ok()
}

/// Draws time plot `id` filling the rest of the pane (`plot` given its height) and
/// returns the pointer as requests — the hovered instant, a click moving the playhead
/// there — and where the plot was drawn.
fn time_plot(
    ui: &mut egui::Ui,
    id: super::export::PlotId,
    plot: impl FnOnce(&mut egui::Ui, f32) -> super::plots::TimePointer,
) -> Requests {
    use super::request::Request;
    let top = ui.cursor().min.y;
    let h = plot_height(ui);
    let p = plot(ui, h);
    let mut out = Requests::new();
    out.extend(p.hover_s.map(Request::Hover));
    out.extend(p.clicked_s.map(Request::Seek));
    out.push(Request::PlotDrawn(id, drawn(ui, top)));
    out
}
