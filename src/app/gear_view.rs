//! The gear pane: the wgpu gear pass in an egui paint callback, with pan (drag), zoom
//! (scroll, around the pointer), fit-to-view (double-click) and labels drawn by egui.

use std::sync::Arc;

use egui::{Align2, Color32, FontId, Pos2, Sense, Vec2};

use crate::render::{Frame, GearPaint, Globals, Scene, View};

/// How the pane shows the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearViewOptions {
    /// None: fit to the pane.
    pub view: Option<View>,
    /// Vibration displacements drawn × this.
    pub exaggeration: f64,
    pub line_of_action: bool,
    pub labels: bool,
}

impl Default for GearViewOptions {
    fn default() -> Self {
        Self {
            view: None,
            exaggeration: 1.0,
            line_of_action: true,
            labels: true,
        }
    }
}

/// Where the broken tooth is, for its label.
#[derive(Debug, Clone, PartialEq)]
pub struct BrokenTooth {
    /// Planet index, 0-based.
    pub planet: usize,
    /// Tooth centre angle in the planet's own frame, rad
    /// ([`crate::gearset::geometry::planet_tooth_angle_rad`]).
    pub angle_rad: f64,
    pub label: String,
}

impl BrokenTooth {
    /// The breakage `b` of gear set `gs`.
    pub fn of(gs: &crate::gearset::GearSet, b: &crate::mesh::Breakage) -> Self {
        Self {
            planet: b.planet,
            angle_rad: crate::gearset::geometry::planet_tooth_angle_rad(gs, b.planet, b.tooth),
            label: format!("tooth {}, p = {:.2}", b.tooth, b.size),
        }
    }
}

/// What the pane needs to draw one frame.
pub struct GearViewInput<'a> {
    pub scene: &'a Arc<Scene>,
    pub frame: &'a Frame,
    /// The broken tooth, labelled beside it.
    pub broken: Option<BrokenTooth>,
    pub caption: String,
}

/// Draws the pane in `size` points and handles its mouse input.
pub fn show(
    ui: &mut egui::Ui,
    options: &mut GearViewOptions,
    input: &GearViewInput<'_>,
    size: Vec2,
) -> egui::Response {
    let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
    let size_points = [rect.width(), rect.height()];
    let fit = View::fit(input.scene.extent_m, size_points);
    let mut view = options.view.unwrap_or(fit);
    if response.double_clicked() {
        options.view = None;
        view = fit;
    } else {
        let mut changed = false;
        let drag = response.drag_delta();
        if drag != Vec2::ZERO {
            view.centre_m[0] -= f64::from(drag.x) / view.points_per_m;
            view.centre_m[1] += f64::from(drag.y) / view.points_per_m;
            changed = true;
        }
        if response.hovered() {
            let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = f64::from(pinch) * (f64::from(scroll) * 0.002).exp();
            if (factor - 1.0).abs() > 1e-6 {
                // Keep the point under the pointer where it is.
                if let Some(p) = response.hover_pos() {
                    let before = to_world(&view, rect, p);
                    view.points_per_m = (view.points_per_m * factor)
                        .clamp(fit.points_per_m * 0.2, fit.points_per_m * 200.0);
                    let after = to_world(&view, rect, p);
                    view.centre_m[0] += before[0] - after[0];
                    view.centre_m[1] += before[1] - after[1];
                    changed = true;
                }
            }
        }
        if changed {
            options.view = Some(view);
        }
    }
    let globals = Globals::new(input.frame, &view, size_points, options.line_of_action);
    ui.painter().add(egui_wgpu::Callback::new_paint_callback(
        rect,
        GearPaint {
            scene: Arc::clone(input.scene),
            globals: Box::new(globals),
        },
    ));
    let painter = ui.painter_at(rect);
    let to_screen = |x: f64, y: f64| {
        Pos2::new(
            rect.center().x + ((x - view.centre_m[0]) * view.points_per_m) as f32,
            rect.center().y - ((y - view.centre_m[1]) * view.points_per_m) as f32,
        )
    };
    let text = Color32::from_gray(230);
    if options.labels {
        for (i, b) in input.frame.bodies.iter().enumerate().skip(3) {
            painter.text(
                to_screen(b[0], b[1]),
                Align2::CENTER_CENTER,
                format!("P{}", i - 2),
                FontId::proportional(13.0),
                text,
            );
        }
        let s = input.frame.bodies[2];
        painter.text(
            to_screen(s[0], s[1]),
            Align2::CENTER_CENTER,
            "sun",
            FontId::proportional(12.0),
            text,
        );
        if let Some(broken) = &input.broken {
            let b = input.frame.bodies[3 + broken.planet];
            let a = b[2] + broken.angle_rad;
            let r = 1.7 * input.scene.planet_tip_m;
            let at = to_screen(b[0] + r * a.cos(), b[1] + r * a.sin());
            painter.text(
                at,
                Align2::CENTER_CENTER,
                &broken.label,
                FontId::proportional(12.0),
                Color32::from_rgb(255, 120, 120),
            );
        }
    }
    painter.text(
        rect.left_top() + Vec2::new(6.0, 4.0),
        Align2::LEFT_TOP,
        &input.caption,
        FontId::monospace(12.0),
        text,
    );
    response
}

fn to_world(view: &View, rect: egui::Rect, p: Pos2) -> [f64; 2] {
    [
        view.centre_m[0] + f64::from(p.x - rect.center().x) / view.points_per_m,
        view.centre_m[1] - f64::from(p.y - rect.center().y) / view.points_per_m,
    ]
}
