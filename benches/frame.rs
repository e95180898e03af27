//! CPU time of one explorer frame with every plot live (`cargo bench --bench frame`):
//! the UI code and egui's layout and tessellation, 1280×800, on a full 2-s history with
//! the healthy twin, at a fixed instant, without rasterising (that is the GPU's, or
//! lavapipe's, work). The frame budget of issue 5 is 8 ms. Two cases: a frame with
//! nothing new (the time plots draw their kept decimated series, `app/plot_cache.rs`), and
//! a frame whose playhead moved (every series decimated again, as after a new batch).

use std::cell::Cell;
use std::rc::Rc;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use egui_kittest::Harness;
use gearscope::app::Explorer;
use gearscope::app::settings::Settings;

fn frame(c: &mut Criterion) {
    let settings = Settings {
        duration_s: 2.0,
        compare_healthy: true,
        ..Settings::default()
    };
    let mut e = Explorer::new(settings, true, || {}).unwrap();
    while !matches!(
        e.wait_for_halt(Duration::from_secs(120)),
        Some(gearscope::app::worker::Halt::Finished)
    ) {}
    e.seek(1.5);
    // The whole 2 s in the time plots: 80 000 samples per series, decimated per pixel.
    e.live_options_mut().time_span_s = 2.0;
    let moving = Rc::new(Cell::new(false));
    let seeking = Rc::clone(&moving);
    let mut frame = 0u32;
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui(move |ui| {
            if seeking.get() {
                // 1.5 s and 1.45 s alternately: a new window each frame.
                frame += 1;
                e.seek(1.5 - 0.05 * f64::from(frame % 2));
            }
            e.ui(ui)
        });
    h.run_steps(3);
    c.bench_function("explorer_frame_1280x800_2s_span", |b| b.iter(|| h.step()));
    moving.set(true);
    c.bench_function("explorer_frame_1280x800_2s_span_seeking", |b| {
        b.iter(|| h.step())
    });
}

criterion_group!(benches, frame);
criterion_main!(benches);
