//! The explorer's keyboard shortcuts (issue 40) and the Help window that lists them with
//! the first steps: which keys were pressed this frame (none while a text field has the
//! keyboard), as what they ask for; the explorer does it.

use egui::Key;

/// What a key asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shortcut {
    /// Run or pause the simulation (the toolbar's first button).
    RunPause,
    /// The animation back one mesh period (paused).
    MeshBack,
    /// The animation forward one mesh period (paused).
    MeshForward,
    /// The playhead to the start of the history (paused).
    Start,
    /// Fit the gear view (undo its pan and zoom).
    Fit,
    /// Open or close the Help window.
    Help,
    /// The open lesson's next step.
    NextStep,
    /// Back to the tiles from an enlarged view.
    Restore,
}

/// The keys, as the Help window lists them (in words: egui's default fonts have no
/// arrow glyphs).
pub const KEYS: [(Key, Shortcut, &str, &str); 8] = [
    (
        Key::Space,
        Shortcut::RunPause,
        "Space",
        "run / pause the simulation",
    ),
    (
        Key::ArrowLeft,
        Shortcut::MeshBack,
        "Left",
        "the animation back one mesh period",
    ),
    (
        Key::ArrowRight,
        Shortcut::MeshForward,
        "Right",
        "the animation forward one mesh period",
    ),
    (
        Key::Home,
        Shortcut::Start,
        "Home",
        "the playhead to the start",
    ),
    (
        Key::F,
        Shortcut::Fit,
        "F",
        "fit the gear view (as a double-click)",
    ),
    (
        Key::L,
        Shortcut::NextStep,
        "L",
        "the lesson's next step (Lessons, in the toolbar)",
    ),
    (
        Key::Escape,
        Shortcut::Restore,
        "Esc",
        "an enlarged view back to the tiles",
    ),
    (Key::H, Shortcut::Help, "H", "this help"),
];

/// The shortcuts pressed this frame, in [`KEYS`]' order; none while a text field has
/// the keyboard. The keys are consumed (called before the widgets are drawn, a focused
/// button does not take Space as a click as well) — Esc only while a view is `enlarged`,
/// so that it still closes a menu otherwise.
pub fn pressed(ctx: &egui::Context, enlarged: bool) -> Vec<Shortcut> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    ctx.input_mut(|i| {
        KEYS.iter()
            .filter(|(_, s, ..)| enlarged || *s != Shortcut::Restore)
            .filter(|(key, ..)| i.consume_key(egui::Modifiers::NONE, *key))
            .map(|&(_, s, ..)| s)
            .collect()
    })
}

/// The first steps, for someone who opens the explorer for the first time.
pub const FIRST_STEPS: &str = "\
1. The simulation runs from t = 0 (Space pauses it): the gear view shows the stage, the \
plots its mesh stiffness, the ring sensor's signal and their spectra.\n\
2. Pause the animation and step it with the Left and Right keys, one mesh period at a time: watch a pair \
of teeth enter and leave contact as the stiffness plot steps.\n\
3. In the controls, change the broken tooth's size p and press Apply & reset: compare \
the impulse in the waveform and the sidebands in the spectrum with the healthy twin \
(\"compare with healthy\").\n\
4. Lessons (in the toolbar) lead through the model one step at a time, each step one \
change and what to notice in it; L goes to the next step.\n\
5. Every plot is a tile: drag its tab to move it, its edge to resize it; enlarge shows \
it alone (Esc restores), close hides it and the View menu brings it back or resets the \
layout. The control panel's sections fold; the layout is kept for the next start.\n\
6. Hover any name for what it means; the guide's Explorer page has the rest.";

/// The Help window: the first steps and the keys; `open` is cleared by its close button.
pub fn help_window(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("Help")
        .open(open)
        .collapsible(false)
        .resizable(false)
        .default_width(420.0)
        .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            ui.heading("First steps");
            ui.label(FIRST_STEPS);
            ui.separator();
            ui.heading("Keys");
            egui::Grid::new("keys").striped(true).show(ui, |ui| {
                for (_, _, key, what) in KEYS {
                    ui.monospace(key);
                    ui.label(what);
                    ui.end_row();
                }
            });
        });
}
