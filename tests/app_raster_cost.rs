//! What the explorer's frame costs a software rasteriser, counted without one: Mesa's
//! llvmpipe (lavapipe) runs the fragment shader on every 4 × 4 block of pixels that a
//! triangle touches, however few of its pixels the triangle covers, so the blocks touched,
//! summed over the triangles, is the frame's shading work (the fps under Xvfb follow it:
//! docs/performance.md, "The explorer"). Counted exactly: a block is touched when no edge
//! of the triangle has the whole block outside it (separating axes) within the clip
//! rectangle.
#![cfg(feature = "gui")]

mod common;

use std::time::Duration;

use egui::epaint::Primitive;
use egui::{Pos2, Rect};
use egui_kittest::Harness;
use gearscope::app::Explorer;
use gearscope::app::settings::Settings;
use gearscope::gearset::GearSet;
use gearscope::render::{Scene, View};

/// 4 × 4 blocks within `clip` that triangle `t` (pixels) touches.
fn blocks(t: [Pos2; 3], clip: Rect) -> u32 {
    let bb = Rect::from_points(&t).intersect(clip);
    if bb.width() < 0.0 || bb.height() < 0.0 {
        return 0;
    }
    let twice_area = (t[1] - t[0]).x * (t[2] - t[0]).y - (t[1] - t[0]).y * (t[2] - t[0]).x;
    let sign = if twice_area >= 0.0 { 1.0 } else { -1.0 };
    let span = |lo: f32, hi: f32| (lo / 4.0).floor() as i32..(hi / 4.0).ceil() as i32;
    let mut n = 0;
    for by in span(bb.min.y, bb.max.y) {
        for bx in span(bb.min.x, bb.max.x) {
            let (lx, ly) = ((4 * bx) as f32, (4 * by) as f32);
            let block = Rect::from_min_max(Pos2::new(lx, ly), Pos2::new(lx + 4.0, ly + 4.0));
            if !block.intersects(clip) {
                continue;
            }
            let outside = (0..3).any(|i| {
                let (a, b) = (t[i], t[(i + 1) % 3]);
                let inside =
                    |p: Pos2| sign * ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x));
                [
                    block.left_top(),
                    block.right_top(),
                    block.left_bottom(),
                    block.right_bottom(),
                ]
                .into_iter()
                .all(|p| inside(p) < 0.0)
            });
            n += u32::from(!outside);
        }
    }
    n
}

/// The blocks of the explorer's main window at 1280 × 800 (p = 1, 0.3 s simulated, the
/// stats overlay on), tessellated as the window does on a CPU adapter (panels unfilled,
/// feathering off), with flat shapes (and the plots without backgrounds) or without:
/// (blocks, triangles).
fn main_window_blocks(flat: bool) -> (u32, usize) {
    let settings = Settings {
        duration_s: 0.3,
        analysis_window_s: 0.1,
        ..Settings::default()
    };
    let mut e = Explorer::new(settings, false, || {}).unwrap();
    e.set_running(true);
    common::finish_run(&mut e, Duration::from_secs(120));
    e.seek(0.28);
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui(move |ui| e.ui(ui));
    h.ctx
        .all_styles_mut(|s| s.visuals.panel_fill = egui::Color32::TRANSPARENT);
    h.ctx.tessellation_options_mut(|t| t.feathering = false);
    if flat {
        h.ctx.all_styles_mut(gearscope::app::flatten);
        gearscope::app::plots::set_backgrounds(&h.ctx, false);
    }
    h.run_steps(4);
    let screen = Rect::from_min_size(Pos2::ZERO, egui::vec2(1280.0, 800.0));
    let (mut n, mut tris) = (0, 0);
    for p in h.ctx.tessellate(h.output().shapes.clone(), 1.0) {
        let Primitive::Mesh(m) = &p.primitive else {
            continue;
        };
        for t in m.indices.chunks_exact(3) {
            let v = |i: u32| m.vertices[i as usize].pos;
            n += blocks([v(t[0]), v(t[1]), v(t[2])], p.clip_rect.intersect(screen));
            tris += 1;
        }
    }
    (n, tris)
}

#[test]
fn flat_shapes_shade_fewer_blocks_of_the_main_window() {
    // Measured: 118 757 blocks rounded, 68 813 flat (−42 %; the screen has 64 000): the
    // plots' rounded backgrounds and legends, the buttons and the overlay's shadow
    // (square corners and no shadows alone: 90 944, −23 %), and the plots' backgrounds.
    // At least 30 % fewer, with room for egui's layout to move a widget.
    let (round, round_tris) = main_window_blocks(false);
    let (flat, flat_tris) = main_window_blocks(true);
    eprintln!(
        "round: {round} blocks, {round_tris} triangles; flat: {flat} blocks, {flat_tris} triangles"
    );
    assert!(
        f64::from(flat) < 0.7 * f64::from(round),
        "flat {flat} blocks, rounded {round}"
    );
    // Not a vacuous count: the frame covers the screen at least once.
    assert!(round > 64_000, "{round}");
}

#[test]
fn the_gear_scene_shades_under_six_times_its_pane() {
    // yang2017 fitted to a 420-point pane (the main window's gear view), bodies at rest:
    // the blocks its triangles touch, summed, against the blocks of the pane's disc.
    // Measured: 39 914 blocks in 8 866 triangles, 4.99 × the disc (the ring's 96 teeth,
    // 14 slices each under 1 px tall here, are a quarter of it); the radial-sliver
    // tessellation before (a quad from each outline point to the root circle and one on
    // to the bore: 118 triangles a tooth) touched 182 829 in 27 114, 22.8 × the disc.
    // Below 6 ×, with room for a change of outline sampling.
    let gs = GearSet::load("yang2017").unwrap();
    let scene = Scene::build(&gs, &[]);
    let side = 420.0_f32;
    let view = View::fit(scene.extent_m, [side, side]);
    let centre = Pos2::new(side / 2.0, side / 2.0);
    let offset = |body: u32| -> [f64; 2] {
        match body {
            0..=2 => [0.0, 0.0],
            p => {
                let psi = gs.planet_angles_rad[(p - 3) as usize];
                [
                    gs.carrier_radius_m * psi.cos(),
                    gs.carrier_radius_m * psi.sin(),
                ]
            }
        }
    };
    let clip = Rect::from_min_size(Pos2::ZERO, egui::vec2(side, side));
    let n: u32 = scene
        .vertices
        .chunks_exact(3)
        .map(|t| {
            blocks(
                std::array::from_fn(|i| {
                    let o = offset(t[i].body);
                    let x = (f64::from(t[i].pos_m[0]) + o[0]) * view.points_per_m;
                    let y = (f64::from(t[i].pos_m[1]) + o[1]) * view.points_per_m;
                    Pos2::new(centre.x + x as f32, centre.y - y as f32)
                }),
                clip,
            )
        })
        .sum();
    let disc = std::f32::consts::PI * (side / 2.0 / 1.04).powi(2) / 16.0;
    let ratio = n as f32 / disc;
    eprintln!(
        "{n} blocks, {} triangles, {ratio:.2} × the disc",
        scene.vertices.len() / 3
    );
    assert!(
        ratio < 6.0 && ratio > 1.0,
        "{n} blocks: {ratio:.2} × the disc"
    );
}
