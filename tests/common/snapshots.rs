//! The kittest snapshots' renderer and tolerance (the explorer's snapshot tests).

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
