//! The planetary stage at the shown instant (the gear pass), the scrub slider through
//! the history, and what the colours mean.

use super::super::gear_view::{self, GearViewInput};
use super::super::request::{Request, Requests, if_edited};
use super::super::state::State;

/// Points under the gears for the scrub slider and the colours' caption.
const BELOW_POINTS: f32 = 90.0;

/// Draws the pane: the stage as large as the tile allows (square).
pub fn show(ui: &mut egui::Ui, state: &State) -> Requests {
    let mut out = Requests::new();
    let avail = ui.available_size();
    let side = avail.x.min(avail.y - BELOW_POINTS).max(120.0);
    let t = state.shown_time_s();
    match state.frame_at(t) {
        Some(frame) => {
            let input = GearViewInput {
                scene: &state.loaded.scene,
                frame: &frame,
                faults: state.loaded.faults.clone(),
                caption: format!("t = {t:.6} s"),
                sensor: state.loaded.sensor_mark,
                load_share: state
                    .load_share
                    .as_ref()
                    .filter(|_| !state.run_is_invalid())
                    .map(|l| l.load_share.clone()),
            };
            let mut view = state.view;
            gear_view::show(ui, &mut view, &input, egui::vec2(side, side));
            if_edited(&mut out, &state.view, view, Request::GearView);
        }
        None => {
            ui.allocate_ui(egui::vec2(side, side), |ui| ui.label("No state yet."));
        }
    }
    let (t0, t1) = state.history.pose_span_s();
    let mut scrub = state.playback.time_s;
    let r = ui.add(
        // Shown in 5 decimals by a formatter: `fixed_decimals` rounds the value itself
        // every frame, which moved a playhead stepped by a mesh period to the nearest
        // 10 µs.
        egui::Slider::new(&mut scrub, t0..=t1.max(t0 + 1e-9))
            .text("t (s)")
            .custom_formatter(|v, _| format!("{v:.5}")),
    );
    if r.changed() {
        out.push(Request::Seek(scrub));
    }
    r.on_hover_text("Scrub through the recorded history.");
    ui.label(
        "Teeth in contact are lit: bright amber carries the whole mesh, dark slate carries none (the lost arc of a broken tooth). Red: faulted teeth (a break truncated, a crack as a line from the root, a spall as a notch).",
    );
    out
}
