//! The left panel: the error of the last apply, the controls ([`super::controls`],
//! edited as a copy of the state's settings and options), what the run's facts are
//! (frequencies, stability, load sharing) and the convergence check; and the frame-time
//! overlay.

use super::controls::{self, GearSetFacts};
use super::facts;
use super::request::{Request, Requests, if_edited};
use super::state::State;

/// Draws the panel's contents into `ui` and returns what the user asked for.
pub fn show(ui: &mut egui::Ui, state: &State) -> Requests {
    let mut out = Requests::new();
    if let Some(e) = &state.error {
        ui.colored_label(egui::Color32::from_rgb(255, 110, 110), e);
    }
    let gs = state.loaded.gs();
    let facts = GearSetFacts {
        planets: gs.planet_count(),
        planet_teeth: gs.teeth.planet,
        damping: (gs.damping.alpha_per_s, gs.damping.beta_s),
    };
    let about = state.measured.as_ref().map(|m| {
        format!(
            "{}: {:.2} s at {:.0} Hz, carrier angle from {}, typical {:.2} rpm",
            m.name,
            m.duration_s(),
            m.fs_hz,
            m.angle_from,
            m.typical_rpm()
        )
    });
    let (mut settings, mut live, mut view) = (state.settings.clone(), state.live, state.view);
    let action = controls::show(
        ui,
        (&mut settings, &mut live, &mut view),
        facts,
        state.run_settings_dirty(),
        about.as_deref(),
    );
    if_edited(&mut out, &state.settings, settings, |s| {
        Request::Settings(Box::new(s))
    });
    if_edited(&mut out, &state.live, live, Request::Live);
    if_edited(&mut out, &state.view, view, Request::GearView);
    if action.apply {
        out.push(Request::Apply);
    }
    if action.close_measured {
        out.push(Request::CloseMeasured);
    }
    if let Some(path) = action.open_measured {
        out.push(Request::OpenMeasured(path.into()));
    }
    ui.separator();
    egui::CollapsingHeader::new("Facts of the run")
        .default_open(true)
        .show(ui, |ui| {
            facts::frequency_help(ui, &state.loaded.kinematics(state.applied.set_speed_rpm));
            facts::stability_row(ui, state.max_multiplier.as_ref());
            if gs.has_realism() {
                facts::load_share_row(ui, state.load_share.as_ref(), state.run_is_invalid());
            }
            if facts::convergence_row(ui, state.convergence.as_ref()) {
                out.push(Request::CheckConvergence);
            }
        });
    out
}

/// The frame-time overlay (off by default: *frame-time overlay* in the View section).
pub fn frame_overlay(ctx: &egui::Context, state: &State, decimations: u64) {
    let r = state.stats.rolling();
    egui::Area::new(egui::Id::unique("frame overlay"))
        .anchor(egui::Align2::RIGHT_BOTTOM, [-8.0, -8.0])
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.monospace(format!(
                    "UI CPU/frame: {:.2} ms mean, {:.2} p95, {:.2} max ({} frames)\nframes/s: {:.1} mean, {:.1} p5\nanalysis: {}\nhistory: {} samples, {} poses, {} decimations",
                    r.cpu_ms_mean,
                    r.cpu_ms_p95,
                    r.cpu_ms_max,
                    r.frames,
                    r.fps_mean,
                    r.fps_p5,
                    state.outcome.as_ref().map_or("—".into(), |o| format!("{:.1} ms per window", o.took_s * 1e3)),
                    state.history.times_s.len(),
                    state.history.poses.len(),
                    decimations,
                ));
            });
        });
}
