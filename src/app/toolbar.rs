//! The toolbar: run and pause the simulation, Reset, Help, the *Lessons*, *View* and
//! *Export* menus, the animation's controls and the status line.

use super::layout::{self, Layout};
use super::request::{Request, Requests};
use super::state::State;
use super::worker::Halt;
use super::{export, lesson_panel, playback};

/// Draws the toolbar (a top panel of `ui`) and returns what the user asked for.
pub fn show(ui: &mut egui::Ui, state: &State, layout: &Layout) -> Requests {
    let mut out = Requests::new();
    egui::Panel::top("toolbar").show(ui, |ui| {
        ui.horizontal_wrapped(|ui| {
            let label = if state.running {
                "Pause simulation"
            } else {
                "Run simulation"
            };
            if ui
                .button(label)
                .on_hover_text("Start or pause the Newmark stepper (background thread).")
                .clicked()
            {
                out.push(Request::Running(!state.running));
            }
            if ui
                .button("Reset")
                .on_hover_text("Apply the settings and start again from t = 0.")
                .clicked()
            {
                out.push(Request::Apply);
            }
            if ui
                .button("Help")
                .on_hover_text("The first steps and the keys (H).")
                .clicked()
            {
                out.push(Request::Help(!state.help_open));
            }
            if let Some(a) = lesson_panel::menu(ui) {
                out.push(Request::Lesson(a));
            }
            out.extend(layout::menu(ui, layout, &state.live));
            if let Some(r) = export::menu(ui, state.exports.dir()) {
                out.push(Request::Export(r));
            }
            ui.separator();
            animation(ui, state, &mut out);
            ui.separator();
            status(ui, state);
        });
    });
    out
}

/// Back and forward one mesh period, play and pause, live, the playback speed.
fn animation(ui: &mut egui::Ui, state: &State, out: &mut Requests) {
    let span = state.history.pose_span_s();
    let tm = state.mesh_period_s();
    let mut p = state.playback;
    if ui
        .button("< mesh")
        .on_hover_text("Back one mesh period (paused).")
        .clicked()
    {
        p.step(tm, -1.0, span);
    }
    let play = if p.playing {
        "Pause animation"
    } else {
        "Play animation"
    };
    if ui.button(play).clicked() {
        p.playing = !p.playing;
        p.live = false;
    }
    if ui
        .button("mesh >")
        .on_hover_text("Forward one mesh period (paused).")
        .clicked()
    {
        p.step(tm, 1.0, span);
    }
    ui.checkbox(&mut p.live, "live")
        .on_hover_text("Show the newest simulated instant.");
    ui.add(
        egui::Slider::new(&mut p.speed, playback::SLOWEST..=playback::FASTEST)
            .logarithmic(true)
            .text("× real time"),
    )
    .on_hover_text("Playback speed of the animation (slow motion).");
    super::request::if_edited(out, &state.playback, p, Request::Playback);
}

/// The shown and simulated times, the simulation's state, the newest export.
fn status(ui: &mut egui::Ui, state: &State) {
    let sim = state.simulated_s();
    let status = match &state.halt {
        Some(Halt::Finished) => "finished".to_string(),
        Some(Halt::Failed(e)) => format!("stopped: {e}"),
        Some(Halt::Paused) | None if !state.running => "paused".to_string(),
        _ => format!("{:.2}× real time", state.stats.sim_speed_x),
    };
    // Kept in one piece: where the toolbar is too narrow it moves to a row of its own
    // rather than breaking inside a number.
    ui.add(
        egui::Label::new(
            egui::RichText::new(format!(
                "shown t = {:.6} s · simulated {sim:.3} s · {status}",
                state.shown_time_s()
            ))
            .monospace(),
        )
        .wrap_mode(egui::TextWrapMode::Extend),
    );
    match state.exports.newest() {
        Some(Ok(s)) => {
            let note = s.note.as_ref().map_or(String::new(), |n| format!(" ({n})"));
            ui.label(format!("saved {}{note}", s.path.display()));
        }
        Some(Err(e)) => {
            ui.colored_label(
                egui::Color32::from_rgb(255, 110, 110),
                format!("export: {e}"),
            );
        }
        None => {}
    }
}
