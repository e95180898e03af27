//! The control panel's reusable widgets (a list of specs, an optional value) and its
//! realism section: manufacturing errors, tooth friction and the sensor's noise, applied
//! with the run settings ("Apply & reset").

use egui::DragValue;

use crate::gearset::ContactModel;

use super::settings::{
    DEFAULT_ACCEL_DAMPING_RATIO, DEFAULT_ACCEL_RESONANCE_HZ, DEFAULT_ADC_BITS,
    DEFAULT_ADC_RANGE_M_PER_S2, Settings,
};

/// A list of specs: each editable and removable, and a field to add one (`hint` its
/// example); the faults' and the errors' lists.
pub(super) fn spec_list(
    ui: &mut egui::Ui,
    label: &str,
    help: &str,
    hint: &str,
    specs: &mut Vec<String>,
) {
    let name = ui.label(label).on_hover_text(help).id;
    let mut remove = None;
    for (i, spec) in specs.iter_mut().enumerate() {
        ui.horizontal(|ui| {
            // Named by the list's label (screen readers; kittest's accessibility check).
            ui.text_edit_singleline(spec).labelled_by(name);
            if ui
                .small_button("remove")
                .on_hover_text("Remove this one")
                .clicked()
            {
                remove = Some(i);
            }
        });
    }
    if let Some(i) = remove {
        specs.remove(i);
    }
    let id = ui.scope_id().with(label);
    let mut draft: String = ui.data_mut(|d| d.get_temp(id)).unwrap_or_default();
    ui.horizontal(|ui| {
        ui.add(egui::TextEdit::singleline(&mut draft).hint_text(hint))
            .on_hover_text(help);
        if ui.button("Add").clicked() && !draft.trim().is_empty() {
            specs.push(draft.trim().to_string());
            draft.clear();
        }
    });
    ui.data_mut(|d| d.insert_temp(id, draft));
}

/// A value that is the preset's unless its box is ticked (then `default` to start).
pub(super) fn optional<T: egui::emath::Numeric>(
    ui: &mut egui::Ui,
    name: &str,
    value: &mut Option<T>,
    default: T,
    help: &str,
) {
    ui.horizontal(|ui| {
        let mut set = value.is_some();
        let label = ui.checkbox(&mut set, name).on_hover_text(help).id;
        match (set, value.as_mut()) {
            (true, Some(v)) => {
                // Named by its checkbox for screen readers (and kittest's check).
                ui.add(
                    DragValue::new(v)
                        .range(T::from_f64(0.0)..=T::MAX)
                        .speed((default.to_f64() * 0.01).max(1e-12)),
                )
                .labelled_by(label);
            }
            (true, None) => *value = Some(default),
            (false, _) => *value = None,
        }
    });
}

/// The contact law and, under `backlash`, the two widths (the guide's "Validity" page:
/// the verdict recommends a law when linear teeth pull).
pub(super) fn contact_controls(ui: &mut egui::Ui, s: &mut Settings) {
    egui::ComboBox::from_label("contact law")
        .selected_text(s.contact.map_or("preset's", ContactModel::name))
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut s.contact, None, "preset's");
            for c in [
                ContactModel::Linear,
                ContactModel::Separation,
                ContactModel::Backlash,
            ] {
                ui.selectable_value(&mut s.contact, Some(c), c.name());
            }
        })
        .response
        .on_hover_text("linear: the paper's springs, which also pull; separation: no force while the teeth are apart; backlash: a dead zone of the backlash width, then back-flank contact. The validity verdict says when linear teeth pull.");
    if s.contact == Some(ContactModel::Backlash) {
        let [sun, ring] = s.backlash_um.get_or_insert([DEFAULT_BACKLASH_UM; 2]);
        ui.horizontal(|ui| {
            let name = ui.label("backlash (µm) sun").id;
            ui.add(DragValue::new(sun).range(0.1..=1000.0).speed(0.5))
                .labelled_by(name);
            let name = ui.label("ring").id;
            ui.add(DragValue::new(ring).range(0.1..=1000.0).speed(0.5))
                .labelled_by(name);
        })
        .response
        .on_hover_text("Backlash along the line of action of the sun and the ring meshes, (0, 1000] µm; set here over the preset's widths, starting at 50 µm.");
    } else {
        s.backlash_um = None;
    }
}

/// The backlash a `backlash` law starts from in the controls, µm (the width of the
/// guide's convergence example).
const DEFAULT_BACKLASH_UM: f64 = 50.0;

/// Manufacturing errors, tooth friction and the sensor's noise (the guide's
/// "Manufacturing errors", "Tooth friction" and "Sensors and sampling" pages).
pub(super) fn realism_controls(ui: &mut egui::Ui, s: &mut Settings) {
    spec_list(
        ui,
        "Manufacturing errors:",
        crate::gearset::errors::SPEC_HELP,
        "pin@planet1,tangential_um=10",
        &mut s.errors,
    );
    optional(
        ui,
        "friction μ",
        &mut s.friction_coeff,
        0.06,
        "Tooth friction coefficient in [0, 0.5] (Coulomb, reversing at the pitch point; 0.03-0.1 lubricated). Unset: the preset's [mesh] friction_coeff. A lightly damped preset can turn unstable with it (yang2017 from 0.035 at 237 rpm).",
    );
    optional(
        ui,
        "noise (m/s² RMS)",
        &mut s.noise_m_per_s2_rms,
        0.5,
        "White noise added to each sensor sample (seeded: the same run, the same bits). Unset: the preset's [daq].",
    );
    let chain = "The measurement chain (the guide's \"Sensors and sampling\" page): either value of a stage puts the stage in; the other is the preset's, else the default shown when ticked. Unset: the preset's [daq].";
    optional(
        ui,
        "accelerometer f_n (Hz)",
        &mut s.accel_resonance_hz,
        DEFAULT_ACCEL_RESONANCE_HZ,
        &format!(
            "{chain} A single-degree-of-freedom accelerometer: its resonance, > 0 Hz (use antialiased sampling with one below the modes)."
        ),
    );
    optional(
        ui,
        "accelerometer ζ",
        &mut s.accel_damping_ratio,
        DEFAULT_ACCEL_DAMPING_RATIO,
        &format!("{chain} Its damping ratio, in (0, 1]."),
    );
    optional(
        ui,
        "ADC bits",
        &mut s.adc_bits,
        DEFAULT_ADC_BITS,
        &format!("{chain} The ADC's resolution, 2..=32 bits; clipped values are counted."),
    );
    optional(
        ui,
        "ADC range (±m/s²)",
        &mut s.adc_range_m_per_s2,
        DEFAULT_ADC_RANGE_M_PER_S2,
        &format!("{chain} Its full scale, > 0."),
    );
}
