//! The live spectrogram (the STFT of the newest seconds, from the analysis thread) as an
//! image that scrolls with the simulation; during a run-up its x-axis is the carrier
//! speed, so the mesh orders are straight lines through the origin as in the Campbell
//! diagram.

use egui::{Color32, ColorImage, TextureHandle, TextureOptions};
use egui_plot::{PlotImage, PlotPoint};
use plotters::style::colors::colormaps::{ColorMap, ViridisRGB};

use super::super::request::Requests;
use super::super::spectrogram::Frames;
use super::super::state::State;

/// Colour range below the image's largest cell, dB.
const DB_RANGE: f64 = 60.0;

/// The panel's texture and where it goes.
#[derive(Default)]
pub struct Spectrogram {
    /// A newer outcome has frames the texture does not show yet.
    pub stale: bool,
    texture: Option<TextureHandle>,
    /// x range of the image (s or rpm) and its top frequency.
    x: (f64, f64),
    top_hz: f64,
    by_speed: bool,
}

impl Spectrogram {
    /// Rebuilds the texture from new frames (once per analysis, not per frame); the
    /// x-axis is the carrier speed when `by_speed`.
    fn update(&mut self, ctx: &egui::Context, f: &Frames, by_speed: bool) {
        let s = &f.spectrogram;
        let frames = f.times_s.len();
        if frames == 0 {
            return;
        }
        let peak = s.amplitude.iter().copied().fold(1e-30f32, f32::max);
        let mut pixels = Vec::with_capacity(frames * s.bins);
        // Rows top (high frequency) to bottom.
        for k in (0..s.bins).rev() {
            for i in 0..frames {
                let a = s.frame(i)[k].max(1e-30);
                let db = 20.0 * f64::from(a / peak).log10();
                let h = ((db + DB_RANGE) / DB_RANGE).clamp(0.0, 1.0) as f32;
                let c = ViridisRGB.get_color(h);
                pixels.push(Color32::from_rgb(c.0, c.1, c.2));
            }
        }
        let image = ColorImage::new([frames, s.bins], pixels);
        match &mut self.texture {
            Some(t) => t.set(image, TextureOptions::NEAREST),
            None => {
                self.texture =
                    Some(ctx.load_texture("gearscope-spectrogram", image, TextureOptions::NEAREST))
            }
        }
        let axis = if by_speed { &f.rpm } else { &f.times_s };
        let (lo, hi) = (axis[0], axis[frames - 1]);
        self.x = if hi > lo { (lo, hi) } else { (lo, lo + 1e-3) };
        self.top_hz = (s.bins - 1) as f64 * s.resolution_hz;
        self.by_speed = by_speed;
    }

    /// Draws the pane: the newest outcome's frames (the texture rebuilt when stale),
    /// against carrier speed in a run-up.
    pub fn show(&mut self, ui: &mut egui::Ui, state: &State) -> Requests {
        if self.stale {
            if let Some(f) = state.outcome.as_ref().and_then(|o| o.spectrogram.as_ref()) {
                self.update(ui.ctx(), f, state.applied.run_up);
            }
            self.stale = false;
        }
        ui.label(if state.applied.run_up {
            "Spectrogram of the newest 4 s against carrier speed, mesh orders k f_m (Campbell)"
        } else {
            "Spectrogram of the newest 4 s (dB re its largest cell)"
        });
        let h = super::plot_height(ui);
        self.draw(ui, h, state.loaded.gs().teeth.ring);
        Requests::new()
    }

    /// Draws the image `height` points high.
    fn draw(&self, ui: &mut egui::Ui, height: f32, ring_teeth: u32) {
        let Some(tex) = &self.texture else {
            ui.label("The spectrogram appears once 2048 samples have been simulated.");
            return;
        };
        let (x0, x1) = self.x;
        super::super::plots::plot(ui, "spectrogram", height)
            .include_x(x0)
            .include_x(x1)
            .include_y(0.0)
            .include_y(self.top_hz)
            .x_axis_label(if self.by_speed {
                "carrier speed (rpm)"
            } else {
                "t (s)"
            })
            .y_axis_label("f (Hz)")
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .show(ui, |plot| {
                plot.image(PlotImage::new(
                    "spectrogram",
                    tex.id(),
                    PlotPoint::new((x0 + x1) / 2.0, self.top_hz / 2.0),
                    egui::vec2((x1 - x0) as f32, self.top_hz as f32),
                ));
                if self.by_speed {
                    // Mesh orders k z_r C/60 across the speeds shown, up to the image's
                    // top (above it there is nothing for them to mark).
                    for k in 1..=10u32 {
                        let slope = f64::from(k * ring_teeth) / 60.0;
                        let end = x1.min(self.top_hz / slope);
                        if end <= x0 {
                            continue;
                        }
                        plot.line(
                            egui_plot::Line::new(
                                "",
                                egui_plot::PlotPoints::new(vec![
                                    [x0, slope * x0],
                                    [end, slope * end],
                                ]),
                            )
                            .id(("order", k))
                            .color(Color32::from_white_alpha(120)),
                        );
                    }
                }
            });
    }
}
