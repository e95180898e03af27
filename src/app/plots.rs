//! The live plots (egui_plot): mesh stiffness (Fig. 3) and sensor waveform (Fig. 7) over
//! a time window with the playhead, and the amplitude and envelope spectra of the sliding
//! window (Figs. 8–9) with the characteristic-frequency cursors. Every series is
//! min/max-decimated to the plot's width before it is handed to egui (the time series
//! once per batch, through [`PlotCache`]).

use egui::Color32;
use egui_plot::{Legend, Line, LineStyle, Plot, PlotPoints, Points, Text, VLine};

use super::history::{History, decimate};
use super::measured::Measured;
use super::plot_cache::{PlotCache, Series};
use crate::gearset::SensorModel;
use crate::signal::{Cursor, Peak, Spectrum};

/// Colours of planets 1, 2, 3, … (cycled).
pub(super) const PLANET_COLORS: [Color32; 6] = [
    Color32::from_rgb(80, 170, 255),
    Color32::from_rgb(255, 160, 60),
    Color32::from_rgb(110, 210, 110),
    Color32::from_rgb(220, 110, 220),
    Color32::from_rgb(230, 220, 90),
    Color32::from_rgb(120, 220, 220),
];
pub(super) const HEALTHY: Color32 = Color32::from_gray(150);
const PLAYHEAD: Color32 = Color32::from_rgb(255, 80, 80);
/// A measured record opened beside the run.
pub(super) const MEASURED: Color32 = Color32::from_rgb(235, 235, 235);
const CURSOR: Color32 = Color32::from_rgba_premultiplied(140, 120, 40, 120);
/// A lesson's highlighted frequency (no other trace of the spectra is green).
pub(super) const HIGHLIGHT: Color32 = Color32::from_rgb(70, 230, 120);

/// Where the pointer is in a time plot.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TimePointer {
    /// Hovered instant, s.
    pub hover_s: Option<f64>,
    /// Clicked instant, s.
    pub clicked_s: Option<f64>,
}

fn buckets(ui: &egui::Ui) -> usize {
    (ui.available_width().max(100.0) as usize).min(4000)
}

/// Where the window records whether the plots fill their backgrounds.
fn backgrounds_id() -> egui::Id {
    egui::Id::unique("gearscope plot backgrounds")
}

/// Whether the plots of `ctx` fill their backgrounds (egui_plot's dark rectangle under
/// the traces): yes unless [`set_backgrounds`] said no (flat shapes, on a CPU adapter,
/// where those rectangles are the largest opaque areas a frame shades).
pub fn backgrounds(ctx: &egui::Context) -> bool {
    ctx.data(|d| d.get_temp(backgrounds_id())).unwrap_or(true)
}

/// A plot of the explorer: `id`, `height` points tall, its background as
/// [`set_backgrounds`] chose for the window. Every plot starts here.
pub fn plot<'a>(ui: &egui::Ui, id: &str, height: f32) -> Plot<'a> {
    Plot::new(id.to_owned())
        .height(height)
        .show_background(backgrounds(ui.ctx()))
}

/// Sets what `backgrounds` answers for `ctx`.
pub fn set_backgrounds(ctx: &egui::Context, on: bool) {
    ctx.data_mut(|d| d.insert_temp(backgrounds_id(), on));
}

/// Where the explorer records whether the plots draw their legends.
fn legends_id() -> egui::Id {
    egui::Id::unique("gearscope plot legends")
}

/// Sets whether the plots of `ctx` draw their legends (egui_plot draws them inside the
/// data area, over the curves: off by default, the captions name the colours).
pub fn set_legends(ctx: &egui::Context, on: bool) {
    ctx.data_mut(|d| d.insert_temp(legends_id(), on));
}

/// `p` with its legend when [`set_legends`] said so.
pub fn with_legend<'a>(ui: &egui::Ui, p: Plot<'a>) -> Plot<'a> {
    if ui.ctx().data(|d| d.get_temp(legends_id())).unwrap_or(false) {
        p.legend(Legend::default())
    } else {
        p
    }
}

/// The names of [`PLANET_COLORS`], for captions.
pub(super) const PLANET_COLOR_NAMES: [&str; 6] =
    ["blue", "orange", "green", "magenta", "yellow", "cyan"];

fn time_plot<'a>(ui: &egui::Ui, id: &str, height: f32) -> Plot<'a> {
    with_legend(ui, plot(ui, id, height))
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .auto_bounds([false, true])
        .x_axis_label("t (s)")
}

/// Shows `window` (s) and the playhead; returns the time under the pointer.
fn time_axis(plot: &mut egui_plot::PlotUi<'_>, window: (f64, f64), playhead_s: f64) -> Option<f64> {
    plot.set_plot_bounds_x(window.0..=window.1);
    plot.add(
        VLine::new("playhead", playhead_s)
            .color(PLAYHEAD)
            .width(1.5),
    );
    plot.pointer_coordinate().map(|p| p.x)
}

fn pointer(r: &egui_plot::PlotResponse<Option<f64>>) -> TimePointer {
    TimePointer {
        hover_s: r.inner.filter(|_| r.response.hovered()),
        clicked_s: r
            .inner
            .filter(|_| r.response.clicked() || r.response.dragged()),
    }
}

/// Mesh stiffness of the sun–planet (solid) and ring–planet (dashed) meshes of every
/// planet over `window` (s), in 10⁸ N/m; with `healthy_planet`, the healthy twin's two
/// meshes of that planet in grey.
pub fn stiffness(
    ui: &mut egui::Ui,
    (h, cache): (&History, &mut PlotCache),
    window: (f64, f64),
    playhead_s: f64,
    healthy_planet: Option<usize>,
    affected: &[bool],
    height: f32,
) -> TimePointer {
    let range = h.range(window.0, window.1);
    let n = h.stiffness_n_per_m.len() / 2;
    // Meshes a fault changes are drawn thick and named so.
    let width = |mesh: usize| {
        if affected.get(mesh) == Some(&true) {
            2.5
        } else {
            1.0
        }
    };
    let tag = |mesh: usize| {
        if affected.get(mesh) == Some(&true) {
            " (faulted)"
        } else {
            ""
        }
    };
    let b = buckets(ui);
    // 10⁸ N/m.
    let scale = 1e-8;
    let twin = healthy_planet.filter(|_| {
        h.healthy_stiffness_n_per_m
            .first()
            .is_some_and(|q| !q.is_empty())
    });
    let twin_meshes = twin.map(|p| [p, n + p]);
    for mesh in twin_meshes.into_iter().flatten() {
        cache.prepare(h, Series::HealthyStiffness(mesh), range.clone(), b, scale);
    }
    for mesh in 0..2 * n {
        cache.prepare(h, Series::Stiffness(mesh), range.clone(), b, scale);
    }
    let cache = &*cache;
    let r = time_plot(ui, "stiffness", height)
        .y_axis_label("k (10⁸ N/m)")
        .show(ui, |plot| {
            for mesh in twin_meshes.into_iter().flatten() {
                plot.line(
                    Line::new(
                        "healthy twin",
                        PlotPoints::Borrowed(cache.points(Series::HealthyStiffness(mesh))),
                    )
                    .color(HEALTHY)
                    .width(2.0),
                );
            }
            for p in 0..n {
                let c = PLANET_COLORS[p % PLANET_COLORS.len()];
                plot.line(
                    Line::new(
                        format!("sun–planet {}{}", p + 1, tag(p)),
                        PlotPoints::Borrowed(cache.points(Series::Stiffness(p))),
                    )
                    .color(c)
                    .width(width(p)),
                );
                plot.line(
                    Line::new(
                        format!("ring–planet {}{}", p + 1, tag(n + p)),
                        PlotPoints::Borrowed(cache.points(Series::Stiffness(n + p))),
                    )
                    .color(c)
                    .width(width(n + p))
                    .style(LineStyle::dashed_loose()),
                );
            }
            time_axis(plot, window, playhead_s)
        });
    pointer(&r)
}

/// The sensor signal (Eq. 18) over `window`, with the healthy twin's in grey and a
/// measured record's (at its own sample times) in white; with `residual` (and the twin
/// compared), the run minus the twin alone.
pub fn waveform(
    ui: &mut egui::Ui,
    (h, cache): (&History, &mut PlotCache),
    window: (f64, f64),
    playhead_s: f64,
    (compare, residual): (bool, bool),
    measured: Option<&Measured>,
    height: f32,
) -> TimePointer {
    let range = h.range(window.0, window.1);
    let b = buckets(ui);
    let twin = compare && !h.healthy_signal_m_per_s2.is_empty();
    if twin && residual {
        cache.prepare(h, Series::Residual, range, b, 1.0);
        let cache = &*cache;
        let r = time_plot(ui, "waveform", height)
            .y_axis_label("s − s_healthy (m/s²)")
            .show(ui, |plot| {
                let pts = PlotPoints::Borrowed(cache.points(Series::Residual));
                plot.line(Line::new("faulty − healthy", pts).color(PLANET_COLORS[0]));
                time_axis(plot, window, playhead_s)
            });
        return pointer(&r);
    }
    if twin {
        cache.prepare(h, Series::HealthySignal, range.clone(), b, 1.0);
    }
    cache.prepare(h, Series::Signal, range, b, 1.0);
    // The record is decimated per frame: only its samples inside the (short) window are
    // walked, and it does not change between frames.
    let record = measured.map(|m| {
        let x = &m.samples_m_per_s2;
        let pts = decimate(
            m.range(window.0, window.1),
            b,
            |i| i as f64 / m.fs_hz,
            |i| x[i],
        );
        (format!("measured: {}", m.name), pts)
    });
    let cache = &*cache;
    let r = time_plot(ui, "waveform", height)
        .y_axis_label("s (m/s²)")
        .show(ui, |plot| {
            if twin {
                let pts = PlotPoints::Borrowed(cache.points(Series::HealthySignal));
                plot.line(Line::new("healthy twin", pts).color(HEALTHY));
            }
            if let Some((name, pts)) = record {
                plot.line(Line::new(name, PlotPoints::new(pts)).color(MEASURED));
            }
            let pts = PlotPoints::Borrowed(cache.points(Series::Signal));
            let name = if h.signal_sensor == SensorModel::TransferPath {
                "housing sensor"
            } else {
                "ring sensor"
            };
            plot.line(Line::new(name, pts).color(PLANET_COLORS[0]));
            time_axis(plot, window, playhead_s)
        });
    pointer(&r)
}

/// A spectrum up to `max_x` (Hz, or carrier orders for an order spectrum) with the
/// cursors and labelled peaks that fall in view.
pub struct SpectrumPlot<'a> {
    /// The plot's egui id (unique in the window).
    pub id: &'a str,
    /// The run's spectrum.
    pub spectrum: &'a Spectrum,
    /// The healthy twin's spectrum, drawn in grey.
    pub healthy: Option<&'a Spectrum>,
    /// A measured record's (its legend name, its spectrum).
    pub measured: Option<(&'a str, &'a Spectrum)>,
    /// In the spectrum's unit.
    pub cursors: &'a [Cursor],
    /// The labelled peaks of the run, [x, amplitude].
    pub marked: Vec<[f64; 2]>,
    /// Left end of the x axis, in the spectrum's unit.
    pub min_x: f64,
    /// Right end of the x axis, in the spectrum's unit.
    pub max_x: f64,
    /// The x axis's label.
    pub x_label: &'a str,
    /// The y axis's label.
    pub y_label: &'a str,
    /// The run's legend name.
    pub run_label: &'a str,
    /// A lesson's highlighted frequency (drawn bold, in the spectrum's unit).
    pub highlight: Option<&'a Cursor>,
}

/// The labelled ones of `peaks`, as points.
pub fn labelled(peaks: &[Peak]) -> Vec<[f64; 2]> {
    peaks
        .iter()
        .filter(|p| p.label.is_some())
        .map(|p| [p.hz, p.amplitude])
        .collect()
}

/// Most cursor lines drawn at once (the rest are off-screen or too dense to read).
const MAX_CURSORS: usize = 40;

impl SpectrumPlot<'_> {
    /// Draws the plot, `height` points high, with the cursors and peaks that fall in view.
    pub fn show(&self, ui: &mut egui::Ui, height: f32) {
        let b = buckets(ui);
        let line = |s: &Spectrum| {
            let last = ((self.max_x / s.resolution_hz).ceil() as usize + 1).min(s.amplitude.len());
            let first = ((self.min_x / s.resolution_hz).floor() as usize).min(last);
            PlotPoints::new(decimate(
                first..last,
                b,
                |k| s.frequency_hz(k),
                |k| s.amplitude[k],
            ))
        };
        with_legend(ui, plot(ui, self.id, height))
            .default_x_bounds(self.min_x, self.max_x)
            .include_y(0.0)
            .x_axis_label(self.x_label.to_owned())
            .y_axis_label(self.y_label.to_owned())
            .show(ui, |plot| {
                let bounds = plot.plot_bounds();
                let (lo, hi) = (bounds.min()[0], bounds.max()[0]);
                if let Some(hs) = self.healthy {
                    plot.line(Line::new("healthy twin", line(hs)).color(HEALTHY));
                }
                if let Some((name, ms)) = self.measured {
                    plot.line(Line::new(format!("measured: {name}"), line(ms)).color(MEASURED));
                }
                plot.line(Line::new(self.run_label, line(self.spectrum)).color(PLANET_COLORS[0]));
                // Labels hang from 15 % above the highest line in view (not from the plot's
                // bounds, which would feed back into the auto-scaled y range).
                let in_view = |sp: &Spectrum| {
                    let k0 = (lo.max(0.0) / sp.resolution_hz) as usize;
                    let k1 = ((hi.min(self.max_x) / sp.resolution_hz) as usize + 1)
                        .min(sp.amplitude.len());
                    sp.amplitude
                        .get(k0..k1.max(k0))
                        .map_or(0.0, |a| a.iter().copied().fold(0.0, f64::max))
                };
                let top = [self.healthy, self.measured.map(|m| m.1)]
                    .into_iter()
                    .flatten()
                    .map(in_view)
                    .fold(in_view(self.spectrum), f64::max)
                    * 1.15;
                // Cursors in view, at least 1/10 of the width apart so labels stay legible;
                // first the mesh and fault lines (k f_m, k f_p), then the fault sidebands
                // (k f_p ± n f_c), the carrier and sun harmonics, the mesh sidebands.
                let terms = |c: &Cursor| {
                    let side = c.label.contains(['+', '-']);
                    let fault = c.label.contains("f_p");
                    match (fault || c.label.contains("f_m"), side) {
                        (true, false) => 0,
                        (true, true) if fault => 1,
                        (false, _) => 2,
                        _ => 3,
                    }
                };
                // The highlighted cursor is drawn once, bold (below), not also dotted.
                let highlighted = |c: &Cursor| self.highlight.is_some_and(|h| h.label == c.label);
                let mut shown: Vec<&Cursor> = self
                    .cursors
                    .iter()
                    .filter(|c| c.hz >= lo && c.hz <= hi && !highlighted(c))
                    .collect();
                shown.sort_by(|a, b| terms(a).cmp(&terms(b)).then(a.hz.total_cmp(&b.hz)));
                let gap = (hi - lo) / 10.0;
                let mut chosen: Vec<f64> = Vec::with_capacity(MAX_CURSORS);
                for c in shown {
                    if chosen.len() == MAX_CURSORS || chosen.iter().any(|&h| (h - c.hz).abs() < gap)
                    {
                        continue;
                    }
                    chosen.push(c.hz);
                    let drawn = chosen.len();
                    plot.add(
                        VLine::new("", c.hz)
                            .id((self.id, "cursor", drawn))
                            .color(CURSOR)
                            .style(LineStyle::dotted_dense()),
                    );
                    plot.text(
                        Text::new(
                            "",
                            [c.hz, top].into(),
                            egui::RichText::new(&c.label)
                                .size(10.0)
                                .color(Color32::from_rgb(220, 200, 120)),
                        )
                        .id((self.id, "label", drawn))
                        .anchor(egui::Align2::CENTER_TOP),
                    );
                }
                if let Some(c) = self.highlight.filter(|c| c.hz >= lo && c.hz <= hi) {
                    plot.add(
                        VLine::new(format!("lesson: {}", c.label), c.hz)
                            .color(HIGHLIGHT)
                            .width(2.5),
                    );
                    plot.text(
                        Text::new(
                            "",
                            [c.hz, top * 1.08].into(),
                            egui::RichText::new(&c.label)
                                .size(14.0)
                                .strong()
                                .color(HIGHLIGHT),
                        )
                        .anchor(egui::Align2::LEFT_TOP),
                    );
                }
                // Only the peaks in view: one outside it (a 9-kHz line of a spectrum shown
                // to 400 Hz) would stretch the auto-scaled y range over it.
                let marked: Vec<[f64; 2]> = self
                    .marked
                    .iter()
                    .copied()
                    .filter(|p| p[0] >= lo && p[0] <= hi)
                    .collect();
                plot.add(
                    Points::new("labelled peaks", PlotPoints::new(marked))
                        .radius(3.0)
                        .color(PLAYHEAD),
                );
            });
    }
}
