//! The gear pane: the wgpu gear pass in an egui paint callback, with pan (drag), zoom
//! (scroll, around the pointer), fit-to-view (double-click) and labels drawn by egui.

use std::sync::Arc;

use egui::{Align2, Color32, FontId, Pos2, Sense, Vec2};
use glam::{DAffine2, DVec2};

use crate::render::pass::body_transform;
use crate::render::{Frame, GearPaint, Globals, Scene, View};

/// A screen point (egui points) of a transformed world point.
fn pos(p: DVec2) -> Pos2 {
    Pos2::new(p.x as f32, p.y as f32)
}

/// How the pane shows the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearViewOptions {
    /// None: fit to the pane.
    pub view: Option<View>,
    /// Vibration displacements drawn × this.
    pub exaggeration: f64,
    /// Draw the lines of action of the meshes.
    pub line_of_action: bool,
    /// Label the faulted teeth.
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

/// Where a faulted tooth is, for its label.
#[derive(Debug, Clone, PartialEq)]
pub struct FaultLabel {
    /// Scene body: 1 ring, 2 sun, 3 + n planet n.
    pub body: usize,
    /// Tooth centre angle in the body's own frame, rad.
    pub angle_rad: f64,
    /// Distance of the label from the body's centre, m.
    pub radius_m: f64,
    /// The label's text (gear, tooth and fault).
    pub label: String,
}

impl FaultLabel {
    /// The label of fault `f` of gear set `gs`: beside a planet's tooth, inside the sun,
    /// outside the ring.
    pub fn of(gs: &crate::gearset::GearSet, f: &crate::mesh::Fault) -> Self {
        use crate::gearset::geometry::{
            GearShapes, central_tooth_angle_rad, planet_tooth_angle_rad,
        };
        use crate::mesh::Gear;
        let shapes = GearShapes::of(gs);
        let (body, angle_rad, radius_m) = match f.at.gear {
            Gear::Planet(p) => (
                3 + p,
                planet_tooth_angle_rad(gs, p, f.at.tooth),
                1.7 * shapes.planet.root_tip_radii_m().1,
            ),
            Gear::Sun => (
                2,
                central_tooth_angle_rad(gs.teeth.sun, f.at.tooth),
                0.6 * shapes.sun.root_tip_radii_m().0,
            ),
            Gear::Ring => (
                1,
                central_tooth_angle_rad(gs.teeth.ring, f.at.tooth),
                1.05 * shapes.ring.root_tip_radii_m().0,
            ),
        };
        Self {
            body,
            angle_rad,
            radius_m,
            label: {
                use crate::mesh::FaultKind;
                let what = match f.kind {
                    FaultKind::Break(b) => format!("p = {:.2}", b.size),
                    FaultKind::Crack(c) => format!("crack {:.2} q_ref", c.depth),
                    FaultKind::Spall(s) => format!("spall, {:.0} % wide", 100.0 * s.width),
                };
                let gear = match f.at.gear {
                    Gear::Planet(_) => String::new(),
                    g => format!("{} ", g.name()),
                };
                format!("{gear}tooth {}, {what}", f.at.tooth)
            },
        }
    }
}

/// What the pane needs to draw one frame.
pub struct GearViewInput<'a> {
    /// The tessellated gear set.
    pub scene: &'a Arc<Scene>,
    /// The bodies' transforms and tooth lights at the shown instant.
    pub frame: &'a Frame,
    /// The faulted teeth, labelled beside them.
    pub faults: Vec<FaultLabel>,
    /// The caption under the view.
    pub caption: String,
    /// The transfer-path sensor on the housing, when the run has one.
    pub sensor: Option<SensorMark>,
    /// Each planet's load share, shown under its label (a gear set with errors or
    /// friction, once measured).
    pub load_share: Option<Vec<f64>>,
}

/// The housing accelerometer of the transfer-path model, for drawing.
#[derive(Debug, Clone, Copy)]
pub struct SensorMark {
    /// The sensor's position and window on the housing.
    pub sensor: crate::gearset::Sensor,
    /// Radius at which it sits (the drawn housing), m.
    pub housing_radius_m: f64,
}

impl SensorMark {
    /// Draws the window as an arc band, shaded by the path gain of the planets in it,
    /// the sensor as a square, and each planet's gain as a ring around it.
    fn draw(&self, painter: &egui::Painter, frame: &Frame, screen: &DAffine2) {
        let s = &self.sensor;
        let planets = &frame.bodies[3..];
        let gain = |b: &[f64; 3]| s.path_gain(b[1].atan2(b[0]));
        let hearing = planets.iter().map(gain).fold(0.0, f64::max);
        let (r0, r1) = (self.housing_radius_m * 0.97, self.housing_radius_m * 1.05);
        let steps = 48;
        let at = |r: f64, i: usize| {
            let a =
                s.angle_rad - s.half_width_rad + 2.0 * s.half_width_rad * i as f64 / steps as f64;
            pos(screen.transform_point2(r * DVec2::from_angle(a)))
        };
        let band: Vec<Pos2> = (0..=steps)
            .map(|i| at(r1, i))
            .chain((0..=steps).rev().map(|i| at(r0, i)))
            .collect();
        let alpha = (40.0 + 160.0 * hearing) as u8;
        // The band is not convex: drawn as quads (outer edge i..i+1, inner edge back).
        for i in 0..steps {
            let quad = vec![
                band[i],
                band[i + 1],
                band[2 * steps + 1 - i - 1],
                band[2 * steps + 1 - i],
            ];
            painter.add(egui::Shape::convex_polygon(
                quad,
                Color32::from_rgba_unmultiplied(255, 190, 60, alpha),
                egui::Stroke::NONE,
            ));
        }
        let rs = self.housing_radius_m * 1.01;
        let c = pos(screen.transform_point2(rs * DVec2::from_angle(s.angle_rad)));
        painter.rect_filled(
            egui::Rect::from_center_size(c, egui::vec2(10.0, 10.0)),
            1.0,
            Color32::from_rgb(255, 190, 60),
        );
        for b in planets {
            let g = gain(b);
            if g > 0.0 {
                painter.circle_stroke(
                    pos(screen.transform_point2(DVec2::new(b[0], b[1]))),
                    14.0,
                    egui::Stroke::new(1.0 + 3.0 * g as f32, Color32::from_rgb(255, 190, 60)),
                );
            }
        }
    }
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
            // A drag moves the world with the pointer: the screen delta back in metres.
            let to_world = view.to_screen(DVec2::ZERO).inverse();
            view.centre_m -=
                to_world.transform_vector2(DVec2::new(f64::from(drag.x), f64::from(drag.y)));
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
                    view.centre_m += before - to_world(&view, rect, p);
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
    let screen = view.to_screen(pane_centre(rect));
    let to_screen = |p: DVec2| pos(screen.transform_point2(p));
    let text = Color32::from_gray(230);
    if let Some(m) = &input.sensor {
        m.draw(&painter, input.frame, &screen);
    }
    if options.labels {
        for (i, b) in input.frame.bodies.iter().enumerate().skip(3) {
            let share = input.load_share.as_ref().and_then(|l| l.get(i - 3));
            painter.text(
                to_screen(DVec2::new(b[0], b[1])),
                Align2::CENTER_CENTER,
                match share {
                    Some(l) => format!("P{}\nL {l:.3}", i - 2),
                    None => format!("P{}", i - 2),
                },
                FontId::proportional(13.0),
                text,
            );
        }
        let s = input.frame.bodies[2];
        painter.text(
            to_screen(DVec2::new(s[0], s[1])),
            Align2::CENTER_CENTER,
            "sun",
            FontId::proportional(12.0),
            text,
        );
        for f in &input.faults {
            // The label's place in the body's frame, carried with the body.
            let local = f.radius_m * DVec2::from_angle(f.angle_rad);
            let at = to_screen(body_transform(&input.frame.bodies[f.body]).transform_point2(local));
            painter.text(
                at,
                Align2::CENTER_CENTER,
                &f.label,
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

fn pane_centre(rect: egui::Rect) -> DVec2 {
    DVec2::new(f64::from(rect.center().x), f64::from(rect.center().y))
}

/// The world point (m) under screen point `p` of the pane `rect`.
fn to_world(view: &View, rect: egui::Rect, p: Pos2) -> DVec2 {
    view.to_screen(pane_centre(rect))
        .inverse()
        .transform_point2(DVec2::new(f64::from(p.x), f64::from(p.y)))
}
