//! The explorer's kittest helpers: the snapshots' renderer and tolerance, a click.

use egui_kittest::SnapshotOptions;
use egui_kittest::wgpu::{WgpuTestRenderer, create_render_state, default_wgpu_setup};
use gearscope::render::GearPipeline;

/// A renderer whose device has the gear pipeline registered (single-sampled, as
/// kittest's render pass is).
pub fn renderer() -> WgpuTestRenderer {
    let rs = create_render_state(
        default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    GearPipeline::register(&rs, 1);
    WgpuTestRenderer::from_render_state(rs)
}

/// Software rasterisers can differ in the last bit of edge pixels between CPUs (SIMD
/// widths): up to 0.1 % of the pixels may differ; a missing or misplaced body or plot
/// line changes far more (a planet alone covers ~2 % of the main window), a relabelled
/// cursor about as much (one 10-pt label is ~0.05 %).
pub fn snap_options(size: [f32; 2]) -> SnapshotOptions {
    let pixels = (size[0] * size[1] * 0.001) as usize;
    SnapshotOptions::new()
        .threshold(1.0)
        .max_failed_pixels(pixels)
}

/// A click of the primary button at `at` (pressed and released in one frame), then two
/// frames for what it does to show.
pub fn click_at<S>(h: &mut egui_kittest::Harness<'_, S>, at: egui::Pos2) {
    h.hover_at(at);
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
    }
    h.run_steps(2);
}
