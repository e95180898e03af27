//! What the panel says about the run: the characteristic frequencies, the stage's
//! parametric stability at the set speed, the load shares, the convergence check's row,
//! and the validity banner.

use crate::dynamics::{Validity, Verdict};
use crate::gearset::Kinematics;

use super::convergence_check::{Status, WINDOW_S};
use super::worker::JUDGE_FROM_S;

/// A banner while the running simulation is judged and not `valid`.
pub fn validity_banner(ui: &mut egui::Ui, validity: Option<&Validity>) {
    let Some(v) = validity.filter(|v| v.judged && v.verdict != Verdict::Valid) else {
        return;
    };
    let (fill, text) = match v.verdict {
        Verdict::Invalid => (
            egui::Color32::from_rgb(120, 20, 20),
            "INVALID: this run is outside the model's validity; its numbers mislead",
        ),
        _ => (
            egui::Color32::from_rgb(110, 80, 0),
            "Warning: read this run's numbers with care",
        ),
    };
    egui::Panel::top("validity banner").show(ui, |ui| {
        egui::Frame::new()
            .fill(fill)
            .inner_margin(6.0)
            .show(ui, |ui| {
                ui.set_width(ui.available_width());
                ui.colored_label(egui::Color32::WHITE, egui::RichText::new(text).strong());
                for r in &v.reasons {
                    ui.colored_label(egui::Color32::WHITE, format!("• {r}"));
                }
            });
    });
}

/// The largest Floquet multiplier of the stage at the applied speed, explained.
pub fn stability_row(ui: &mut egui::Ui, m: Option<&Result<f64, String>>) {
    let help = "Parametric stability: the largest |Floquet multiplier| of the healthy, linearised stage over one mesh period at this constant speed (gearscope stability). Below 1 every vibration dies out; above 1 the time-varying mesh stiffness pumps one up faster than damping removes it, and the run grows until speed or contact stops it.";
    let text = match m {
        None => "computing…".to_string(),
        Some(Ok(x)) if *x <= crate::dynamics::floquet::UNSTABLE_ABOVE => format!("{x:.4} (stable)"),
        Some(Ok(x)) => format!("{x:.4} (UNSTABLE)"),
        Some(Err(e)) => format!("n/a: {e}"),
    };
    ui.horizontal(|ui| {
        ui.label("max |multiplier|").on_hover_text(help);
        ui.monospace(text).on_hover_text(help);
    });
}

/// The planets' load shares (a gear set with manufacturing errors or friction).
pub fn load_share_row(
    ui: &mut egui::Ui,
    share: Option<&crate::dynamics::load_sharing::LoadShare>,
    invalid: bool,
) {
    let help = "Load sharing: each planet's share L_n = N F_n / ΣF of the mean sun-mesh forces from 1 s on (1 for every planet of a perfect stage), and K_γ = max L_n, the load-sharing factor of ISO 6336 / AGMA 6123 (gearscope load-sharing; the guide's Manufacturing errors page). Pin-hole errors unload or overload planets; a floating sun evens them out.";
    let text = match share {
        _ if invalid => "not reported: the run is invalid".to_string(),
        None => "from 1 s on…".to_string(),
        Some(l) => {
            let each: Vec<String> = l.load_share.iter().map(|x| format!("{x:.3}")).collect();
            format!("{} (K_γ {:.3})", each.join(" / "), l.k_gamma)
        }
    };
    ui.horizontal(|ui| {
        ui.label("load share P1…PN").on_hover_text(help);
        ui.monospace(text).on_hover_text(help);
    });
}

/// The characteristic frequencies at the set speed, each with a tooltip for students.
pub fn frequency_help(ui: &mut egui::Ui, k: &Kinematics) {
    ui.heading("Characteristic frequencies");
    let rows = [
        (
            "f_c",
            k.carrier_hz,
            "Carrier rotation frequency: the planets pass the fixed ring sensor N times per carrier turn, so the signal is modulated at f_c and N·f_c.",
        ),
        ("f_s", k.sun_hz, "Sun rotation frequency (absolute)."),
        (
            "f_p",
            k.planet_hz,
            "Planet spin frequency relative to the carrier: a broken planet tooth meets the sun and the ring once each per planet turn, so the fault repeats at f_p (with sidebands f_p ± f_c as the planet travels past the sensor).",
        ),
        (
            "f_m",
            k.model_mesh_hz,
            "Mesh frequency (model rate): tooth pairs enter and leave contact at f_m; its harmonics dominate the spectrum, flanked by sidebands at multiples of f_c.",
        ),
        (
            "f_sf",
            k.sun_fault_hz,
            "Sun fault frequency N(f_s − f_c): a faulted sun tooth meets the N planets in turn, once each per turn of the sun relative to the carrier.",
        ),
        (
            "f_rf",
            k.ring_fault_hz,
            "Ring fault frequency N·f_c: each planet passes a faulted ring tooth once per carrier turn.",
        ),
    ];
    egui::Grid::new("frequencies").striped(true).show(ui, |ui| {
        for (name, hz, help) in rows {
            ui.label(name).on_hover_text(help);
            ui.monospace(format!("{hz:9.3} Hz")).on_hover_text(help);
            ui.end_row();
        }
    });
    ui.label("Sidebands: a line at f ± k·f_c is the line f modulated by the carrier's turn; hover a name for more.")
        .on_hover_text("In the envelope spectrum the fault shows at f_p and f_p ∓ f_c; in the spectrum as sidebands of n·f_m.");
}

/// The facts panel's row: a button while no check was asked for, the progress while it
/// runs, its outcome after (hover: what it compares). True when the button was clicked.
pub fn convergence_row(ui: &mut egui::Ui, status: Option<&Status>) -> bool {
    let help = format!(
        "Convergence in the step: the run from 0 to {} s again at half the time step, its signal over the last {WINDOW_S} s against the run's: the RMS and the five strongest spectrum lines within {} % is converged (simulate --check-convergence; the guide's Validity page). A run that is not converged changes with dt: try a smaller one.",
        JUDGE_FROM_S + WINDOW_S,
        100.0 * crate::dynamics::convergence::TOLERANCE
    );
    let mut clicked = false;
    ui.horizontal(|ui| {
        ui.label("convergence").on_hover_text(&help);
        match status {
            None => {
                clicked = ui.button("check (dt/2)").on_hover_text(&help).clicked();
            }
            Some(Status::Running(f)) => {
                // No batch comes from this thread: the bar asks for its own frames.
                ui.ctx()
                    .request_repaint_after(std::time::Duration::from_millis(100));
                ui.add(egui::ProgressBar::new(*f as f32).show_percentage())
                    .on_hover_text(&help);
            }
            Some(Status::Done(Ok(c))) => {
                ui.monospace(format!(
                    "{}: RMS {:+.2} %, lines ≤ {:.2} %",
                    if c.converged {
                        "converged"
                    } else {
                        "NOT converged"
                    },
                    100.0 * c.rms_change,
                    100.0 * c.lines_change_max
                ))
                .on_hover_text(&help);
            }
            Some(Status::Done(Err(e))) => {
                ui.monospace(format!("not checked: {e}"))
                    .on_hover_text(&help);
            }
        }
    });
    clicked
}
