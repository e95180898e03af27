//! The lesson's panel (below the toolbar while a lesson is open: its title, the step's
//! text, Previous / Next / Restart / Close) and the toolbar's *Lessons* menu. Both read
//! the lesson and return what the user asked for; the explorer does it.

use super::lesson::{self, Progress};

/// What the user asked of the lesson.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Action {
    /// The step before.
    Previous,
    /// The step after (also the L key).
    Next,
    /// The first step.
    Restart,
    /// Close the lesson.
    Close,
    /// Open the built-in lesson of this name at its first step.
    Open(String),
}

/// The panel of the open lesson.
pub fn show(ui: &mut egui::Ui, p: &Progress) -> Option<Action> {
    let mut action = None;
    let n = p.lesson.steps.len();
    let step = p.current();
    egui::Panel::top("lesson").show(ui, |ui| {
        ui.horizontal_wrapped(|ui| {
            ui.strong(format!("Lesson: {}", p.lesson.title));
            ui.separator();
            ui.label(format!("step {} of {n}: {}", p.step + 1, step.title));
            ui.separator();
            let buttons = [
                ("Previous", p.step > 0, Action::Previous, "The step before."),
                (
                    "Next",
                    p.has_next(),
                    Action::Next,
                    "The next step (L): its run starts from t = 0.",
                ),
                ("Restart", true, Action::Restart, "Back to the first step."),
                (
                    "Close lesson",
                    true,
                    Action::Close,
                    "Close the lesson; the run and the views stay.",
                ),
            ];
            for (label, enabled, a, help) in buttons {
                if ui
                    .add_enabled(enabled, egui::Button::new(label))
                    .on_hover_text(help)
                    .clicked()
                {
                    action = Some(a);
                }
            }
        });
        ui.label(egui::RichText::new(&step.text).size(15.0));
        if let Some(c) = &step.highlight {
            ui.label(format!(
                "Highlighted in the spectra (green): {} = {:.2} Hz at the set speed.",
                c.label, c.hz
            ));
        }
    });
    action
}

/// The toolbar's *Lessons* menu: every built-in lesson by its title.
pub fn menu(ui: &mut egui::Ui) -> Option<Action> {
    let mut action = None;
    ui.menu_button("Lessons", |ui| {
        for (name, title) in lesson::titles() {
            if ui
                .button(format!("{title} ({name})"))
                .on_hover_text(format!("gearscope app --lesson {name}"))
                .clicked()
            {
                action = Some(Action::Open(name.to_string()));
                ui.close();
            }
        }
    })
    .response
    .on_hover_text("Guided lessons: each step one change, with what to notice (L: the next step).");
    action
}
