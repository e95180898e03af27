//! The native window: eframe with the wgpu renderer (MSAA from the adapter: off on a CPU
//! adapter, 4× on a GPU, or `--msaa`), the gear pipeline
//! registered once at start-up, and the scripted extras a headless box needs: exit after
//! a time, a screenshot of the window as PNG, and the session's frame statistics as JSON.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use super::explorer::Explorer;
use crate::app::settings::Settings;
use crate::render::{AdapterChoice, AdapterSwitch, GearPipeline, Msaa, adapter};

/// How the window starts.
#[derive(Debug, Clone)]
pub struct AppOptions {
    /// The run's settings (preset, speed, faults, dt …).
    pub settings: Settings,
    /// Start the simulation at once (a lesson's step too; false: paused).
    pub run: bool,
    /// Open the Help window (first steps, keys) at the first start (no layout saved yet,
    /// or `reset_layout`).
    pub help: bool,
    /// Load the layout (tiles, the control panel's sections and width, the window's
    /// size) saved by the last session and save it on exit (eframe's persistence). Off
    /// for a scripted run: its screenshot and frame rate are of the default layout.
    pub persist: bool,
    /// Start from the default layout (and save from there on when `persist`).
    pub reset_layout: bool,
    /// Close the window after this many seconds (wall time).
    pub exit_after_s: Option<f64>,
    /// Save a PNG of the window just before closing (needs `exit_after_s`).
    pub screenshot: Option<PathBuf>,
    /// Write the session's frame-time and simulation-speed summary here (JSON) on exit.
    pub stats_out: Option<PathBuf>,
    /// Initial window size, points.
    pub size: [f32; 2],
    /// Multisample anti-aliasing (auto: from the adapter).
    pub msaa: Msaa,
    /// egui's shape anti-aliasing (auto: on on a GPU).
    pub feathering: AdapterSwitch,
    /// Square corners and no shadows ([`flatten`]; auto: on on a CPU adapter).
    pub flat_shapes: AdapterSwitch,
    /// The simulation's pace (auto: from the adapter).
    pub pace: super::pace::PaceChoice,
    /// A measured record to show beside the run (`settings` already fitted to it).
    pub measured: Option<super::measured::Measured>,
    /// Start with the orders and TSA views, over this many revolutions.
    pub orders: bool,
    /// Start with the TSA view.
    pub tsa: bool,
    /// Carrier revolutions the orders and TSA views take.
    pub revolutions: f64,
    /// A lesson to open and its step (0-based): the step's run and views replace the
    /// settings and views above.
    pub lesson: Option<(super::lesson::Lesson, usize)>,
    /// Where the *Export* menu writes.
    pub export_dir: PathBuf,
}

/// Why the window, or what it was asked to write, failed.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// The window (eframe) failed.
    #[error("the window failed: {0}")]
    Window(#[from] eframe::Error),
    /// A screenshot or the stats file could not be written (the reason).
    #[error("{0}")]
    Output(String),
    /// No usable graphics adapter (the reason).
    #[error("{0}")]
    Adapter(String),
}

/// What the session wrote, in order: the screenshot's outcome (pushed by its callback),
/// then the statistics' (pushed on exit).
type Outcomes = Arc<Mutex<Vec<Result<(), String>>>>;

fn push(outcomes: &Outcomes, r: Result<(), String>) {
    outcomes.lock().unwrap_or_else(|e| e.into_inner()).push(r);
}

struct Window {
    explorer: Explorer,
    options: AppOptions,
    started: Instant,
    screenshot_requested: bool,
    outcomes: Outcomes,
    adapter: AdapterChoice,
    feathering: bool,
    flat_shapes: bool,
    /// The panels' fill of the dark and the light theme, painted as the clear colour.
    panel_fill: [egui::Color32; 2],
    /// Whether freed heap memory is kept for the next frame ([`super::heap`]).
    heap: super::heap::HeapPolicy,
}

impl Window {
    fn outcomes_so_far(&self) -> usize {
        self.outcomes
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .len()
    }
}

/// Where the window stores the tiles between sessions (eframe's storage, beside egui's
/// memory: `eframe::storage_dir("gearscope")`).
pub const LAYOUT_KEY: &str = "gearscope-layout";

/// The layout `storage` holds from an earlier session, when it has a complete one (a
/// layout of another version that lacks a view is not used).
pub fn saved_layout(storage: &dyn eframe::Storage) -> Option<super::layout::Layout> {
    eframe::get_value::<super::layout::Layout>(storage, LAYOUT_KEY).filter(|l| l.is_complete())
}

impl eframe::App for Window {
    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if self.options.persist {
            eframe::set_value(storage, LAYOUT_KEY, self.explorer.layout());
        }
    }

    fn persist_egui_memory(&self) -> bool {
        self.options.persist
    }

    /// The panels' own colour: the panels are drawn without a fill (see [`run`]).
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        self.panel_fill[usize::from(!visuals.dark_mode)].to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.explorer.ui(ui);
        let Some(after) = self.options.exit_after_s else {
            return;
        };
        let left_s = after - self.started.elapsed().as_secs_f64();
        if left_s > 0.0 {
            // Wake up to close even when nothing else asks for a frame.
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_secs_f64(left_s));
            return;
        }
        ui.ctx().request_repaint();
        match (&self.options.screenshot, self.screenshot_requested) {
            (Some(path), false) => {
                self.screenshot_requested = true;
                let (path, outcomes) = (path.clone(), Arc::clone(&self.outcomes));
                ui.ctx().request_screenshot(move |image| {
                    push(&outcomes, super::export::save_png(&path, &image));
                });
            }
            // Waiting for the screenshot.
            (Some(_), true) if self.outcomes_so_far() == 0 => {}
            _ => ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close),
        }
    }

    fn on_exit(&mut self) {
        if let Some(path) = &self.options.screenshot
            && self.outcomes_so_far() == 0
        {
            push(
                &self.outcomes,
                Err(format!(
                    "no screenshot was taken for {} (the window closed first)",
                    path.display()
                )),
            );
        }
        if let Some(path) = &self.options.stats_out {
            let s = self.explorer.state().stats.session();
            let json = serde_json::json!({
                "frames": s.frames,
                "ui_cpu_ms_per_frame": { "mean": s.cpu_ms_mean, "p95": s.cpu_ms_p95, "max": s.cpu_ms_max },
                "fps_mean": s.fps_mean,
                "fps_p5": s.fps_p5,
                "frame_interval_ms_max_after_1s": s.interval_ms_max_after_1s,
                "ui_wall_ms_max_after_1s": s.ui_wall_ms_max_after_1s,
                "sim_speed_x_real_time_mean": s.sim_speed_x_mean,
                "simulated_s": self.explorer.state().simulated_s(),
                "set_speed_rpm": self.explorer.state().applied.set_speed_rpm,
                "measured": self.explorer.state().measured_name(),
                "adapter": {
                    "name": self.adapter.name,
                    "kind": self.adapter.kind(),
                    "backend": format!("{:?}", self.adapter.backend),
                },
                "msaa_samples": self.adapter.msaa_samples,
                "feathering": self.feathering,
                "flat_shapes": self.flat_shapes,
                "pace_x_real_time": self.explorer.state().live.pace_x,
                "heap": self.heap,
                "plot_decimations": self.explorer.plot_decimations(),
                "wall_s": self.started.elapsed().as_secs_f64(),
            });
            let written = std::fs::write(path, format!("{json:#}\n"))
                .map_err(|e| format!("cannot write {}: {e}", path.display()));
            push(&self.outcomes, written);
        }
    }
}

/// Flat shapes: every corner radius of `style` 0 and no shadows. egui fills a rounded
/// rectangle as a fan of triangles from one corner, most of them slivers across the whole
/// rectangle to the points of the far corners' arcs, and draws a shadow as a blurred
/// rim: a software rasteriser shades every 4 × 4 block a triangle touches, so a plot's
/// rounded background cost about three times its area and each window's shadow more.
/// Square, a rectangle is two triangles. The window pairs it with the plots drawn
/// without their dark backgrounds ([`super::plots::set_backgrounds`]), the largest
/// opaque areas of a frame besides the gears: together 42 % fewer blocks shaded in the
/// explorer's main window at 1280 × 800 (`tests/app_raster_cost.rs`), llvmpipe's time a
/// frame −40 to −50 % (docs/performance.md, "The explorer").
pub fn flatten(style: &mut egui::Style) {
    let v = &mut style.visuals;
    v.window_corner_radius = egui::CornerRadius::ZERO;
    v.menu_corner_radius = egui::CornerRadius::ZERO;
    v.window_shadow = egui::Shadow::NONE;
    v.popup_shadow = egui::Shadow::NONE;
    for w in [
        &mut v.widgets.noninteractive,
        &mut v.widgets.inactive,
        &mut v.widgets.hovered,
        &mut v.widgets.active,
        &mut v.widgets.open,
    ] {
        w.corner_radius = egui::CornerRadius::ZERO;
    }
}

/// Opens the explorer window and runs it until closed; fails if the window could not
/// start or a requested screenshot or statistics file was not written.
pub fn run(options: AppOptions) -> Result<(), AppError> {
    let heap = super::heap::keep_freed_memory();
    let choice = adapter::choose(options.msaa).map_err(AppError::Adapter)?;
    let samples = choice.msaa_samples;
    let cpu = choice.device_type == egui_wgpu::wgpu::DeviceType::Cpu;
    let feathering = options.feathering.resolve(!cpu);
    let flat_shapes = options.flat_shapes.resolve(cpu);
    let pace_x = options.pace.limit_x(cpu);
    let outcomes: Outcomes = Arc::default();
    let written = Arc::clone(&outcomes);
    let size = if options.size[0] > 0.0 {
        options.size
    } else {
        [1280.0, 800.0]
    };
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size(size)
            .with_title("gearscope — planetary gear with a broken tooth"),
        multisampling: samples as u16,
        renderer: eframe::Renderer::Wgpu,
        persist_window: options.persist,
        ..Default::default()
    };
    eframe::run_native(
        "gearscope",
        native,
        Box::new(move |cc| {
            let Some(rs) = cc.wgpu_render_state.as_ref() else {
                return Err("the wgpu renderer did not start (no adapter: install mesa-vulkan-drivers, see scripts/setup.sh)".into());
            };
            GearPipeline::register(rs, samples);
            let saved = cc
                .storage
                .filter(|_| options.persist && !options.reset_layout)
                .and_then(saved_layout);
            // egui's memory as eframe read it from the storage: its sections' states and
            // the panel's width go with the saved layout (none without one); its options
            // (styles, tessellation) are set for this adapter below, whatever they were.
            cc.egui_ctx.memory_mut(|m| {
                if saved.is_none() {
                    *m = egui::Memory::default();
                }
                m.options = egui::Options::default();
            });
            // The panels tile the window: their fill is painted by clearing it instead of
            // as quads over it (on a CPU adapter each full-window layer costs as much as
            // the plots: 6.8 → 10.1 frames/s at 1280×800 under lavapipe).
            let panel_fill = [egui::Theme::Dark, egui::Theme::Light]
                .map(|t| cc.egui_ctx.style_of(t).visuals.panel_fill);
            cc.egui_ctx
                .all_styles_mut(|s| s.visuals.panel_fill = egui::Color32::TRANSPARENT);
            cc.egui_ctx
                .tessellation_options_mut(|t| t.feathering = feathering);
            if flat_shapes {
                cc.egui_ctx.all_styles_mut(flatten);
                super::plots::set_backgrounds(&cc.egui_ctx, false);
            }
            let first_start = saved.is_none();
            let ctx = cc.egui_ctx.clone();
            // A lesson's step starts its run itself (then paused again if not `run`).
            let run = options.run && options.lesson.is_none();
            let mut explorer =
                Explorer::new(options.settings.clone(), run, move || ctx.request_repaint())?;
            explorer.set_measured(options.measured.clone());
            explorer.set_help(options.help && first_start);
            if let Some(l) = saved {
                explorer.set_layout(l);
            }
            let live = explorer.live_options_mut();
            live.pace_x = pace_x;
            live.orders = options.orders;
            live.tsa = options.tsa;
            live.revolutions = options.revolutions;
            explorer.set_export_dir(options.export_dir.clone());
            if let Some((lesson, step)) = options.lesson.clone() {
                explorer.open_lesson(lesson, step);
                if !options.run {
                    explorer.set_running(false);
                }
            }
            Ok(Box::new(Window {
                explorer,
                options,
                started: Instant::now(),
                screenshot_requested: false,
                outcomes: written,
                adapter: choice,
                feathering,
                flat_shapes,
                panel_fill,
                heap,
            }))
        }),
    )?;
    let errors: Vec<String> = outcomes
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .iter()
        .filter_map(|r| r.clone().err())
        .collect();
    if errors.is_empty() {
        Ok(())
    } else {
        Err(AppError::Output(errors.join("; ")))
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;
    use crate::app::layout::Layout;
    use crate::app::pane::{LayoutChange, Pane};

    /// eframe's storage, in memory.
    struct Memory(HashMap<String, String>);

    impl eframe::Storage for Memory {
        fn get_string(&self, key: &str) -> Option<String> {
            self.0.get(key).cloned()
        }
        fn set_string(&mut self, key: &str, value: String) {
            self.0.insert(key.to_string(), value);
        }
        fn remove_string(&mut self, key: &str) {
            self.0.remove(key);
        }
        fn flush(&mut self) {}
    }

    /// What `save` writes under [`LAYOUT_KEY`] is the layout the next start reads; an
    /// empty storage is a first start (no layout), an unreadable one too.
    #[test]
    fn a_saved_layout_is_read_back_at_the_next_start() {
        let mut m = Memory(HashMap::new());
        assert!(saved_layout(&m).is_none());
        let mut l = Layout::default();
        l.apply(LayoutChange::Close(Pane::Waveform));
        l.apply(LayoutChange::Enlarge(Pane::Envelope));
        eframe::set_value(&mut m, LAYOUT_KEY, &l);
        let back = saved_layout(&m).expect("the saved layout");
        assert!(!back.is_open(Pane::Waveform));
        assert_eq!(back.enlarged(), Some(Pane::Envelope));
        eframe::Storage::set_string(&mut m, LAYOUT_KEY, "(not a layout)".into());
        assert!(saved_layout(&m).is_none());
    }
}
