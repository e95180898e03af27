//! The mesh stiffness of every planet's two meshes over the time window (Fig. 3), the
//! faulted meshes thick and the healthy twin's grey.

use super::super::export::PlotId;
use super::super::plot_cache::PlotCache;
use super::super::plots;
use super::super::request::Requests;
use super::super::state::State;
use crate::mesh::MeshKind;

/// Draws the pane.
pub fn show(ui: &mut egui::Ui, state: &State, cache: &mut PlotCache) -> Requests {
    let loaded = &state.loaded;
    let compare = state.compares_healthy();
    let n = loaded.gs().planet_count();
    // The healthy twin is drawn over the first planet whose meshes a fault changes.
    let faulty = (0..n).find(|&p| {
        loaded.mesh.is_faulted(MeshKind::Sun, p) || loaded.mesh.is_faulted(MeshKind::Ring, p)
    });
    let colours: Vec<String> = (0..n)
        .map(|p| {
            let names = plots::PLANET_COLOR_NAMES;
            format!("{} {}", p + 1, names[p % names.len()])
        })
        .collect();
    ui.label(format!(
        "Mesh stiffness (Fig. 3) of planet {}: sun–planet solid, ring–planet dashed, faulted meshes thick{}",
        colours.join(", "),
        if compare { ", healthy twin grey" } else { "" }
    ));
    let affected: Vec<bool> = [MeshKind::Sun, MeshKind::Ring]
        .into_iter()
        .flat_map(|k| (0..n).map(move |p| (k, p)))
        .map(|(k, p)| loaded.mesh.is_faulted(k, p))
        .collect();
    super::time_plot(ui, PlotId::Stiffness, |ui, h| {
        plots::stiffness(
            ui,
            (&state.history, cache),
            state.time_window(),
            state.shown_time_s(),
            faulty.filter(|_| compare),
            &affected,
            h,
        )
    })
}
