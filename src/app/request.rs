//! What a view asks of the explorer. Views read [`super::state::State`] and return
//! these; [`super::Explorer`] does them after the frame's views are drawn, so no view
//! changes the state it reads.

use std::path::PathBuf;

use super::export::{self, PlotId};
use super::gear_view::GearViewOptions;
use super::lesson_panel;
use super::live::LiveOptions;
use super::pane::LayoutChange;
use super::playback::Playback;
use super::settings::Settings;

/// One thing the user asked for.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    /// The control panel's draft settings, edited.
    Settings(Box<Settings>),
    /// The options that apply at once, edited.
    Live(LiveOptions),
    /// The gear view's pan, zoom or overlays, edited.
    GearView(GearViewOptions),
    /// The animation's playback, edited (play, pause, speed, live, a step).
    Playback(Playback),
    /// Apply the draft settings: a new run from t = 0.
    Apply,
    /// Run or pause the simulation.
    Running(bool),
    /// Move the playhead (paused) to this instant, s.
    Seek(f64),
    /// The instant the pointer is over in a time plot, s.
    Hover(f64),
    /// Open this file as the measured record.
    OpenMeasured(PathBuf),
    /// Close the measured record.
    CloseMeasured,
    /// Start the applied run's convergence check.
    CheckConvergence,
    /// Open or close the Help window.
    Help(bool),
    /// Something of the lesson panel or the *Lessons* menu.
    Lesson(lesson_panel::Action),
    /// Something of the *Export* menu.
    Export(export::Request),
    /// An exportable plot was drawn here this frame (points).
    PlotDrawn(PlotId, egui::Rect),
    /// Something of the tiles' layout (enlarge, restore, close, open, reset).
    Layout(LayoutChange),
}

/// The requests a view returns, in the order it made them.
pub type Requests = Vec<Request>;

/// Pushes `request(edited)` if `edited` differs from `before`: a view edits a copy of
/// the state's value and asks for the edited one.
pub fn if_edited<T: PartialEq>(
    out: &mut Requests,
    before: &T,
    edited: T,
    request: impl FnOnce(T) -> Request,
) {
    if edited != *before {
        out.push(request(edited));
    }
}
