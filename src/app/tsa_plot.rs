//! The TSA views (issue 13): the time-synchronous average over one carrier revolution of
//! the run, the healthy twin and a measured record, and — when the planets were
//! separated — each planet's averaged tooth-mesh signal over one planet revolution, with
//! the condition indicators in the captions.

use egui_plot::{Line, LineStyle, PlotPoints};

use super::plots::{HEALTHY, MEASURED, PLANET_COLORS};
use crate::signal::diagnose::Diagnostics;
use crate::signal::indicators::Indicators;

/// The diagnostics of each trace shown (None: not computed, or failed).
#[derive(Clone, Copy)]
pub struct TsaTraces<'a> {
    /// The running simulation's diagnostics.
    pub run: &'a Diagnostics,
    /// The healthy twin's, when compared.
    pub healthy: Option<&'a Diagnostics>,
    /// Its legend name and diagnostics.
    pub measured: Option<(&'a str, &'a Diagnostics)>,
}

/// [x, y] over one revolution, x in degrees.
fn over_revolution(v: &[f64]) -> PlotPoints<'static> {
    let n = v.len().max(1) as f64;
    PlotPoints::new(
        v.iter()
            .enumerate()
            .map(|(i, &y)| [360.0 * i as f64 / n, y])
            .collect(),
    )
}

/// FM4, NA4 and ER of `i`, for a caption ("undefined" where a denominator is zero).
pub fn summary(i: &Indicators) -> String {
    let v = |x: f64| {
        if x.is_finite() {
            format!("{x:.2}")
        } else {
            "undefined".into()
        }
    };
    format!("FM4 {} · NA4 {} · ER {}", v(i.fm4), v(i.na4), v(i.er))
}

/// The carrier TSA plot; its caption above it.
pub fn carrier(ui: &mut egui::Ui, t: TsaTraces<'_>, height: f32) {
    let Some(parts) = &t.run.tsa else {
        return;
    };
    let caption = t
        .run
        .tsa_indicators
        .as_ref()
        .map_or_else(String::new, |i| format!(" · run (blue): {}", summary(i)));
    let twin = t
        .healthy
        .and_then(|d| d.tsa_indicators.as_ref())
        .map_or_else(String::new, |i| {
            format!(" · healthy twin (grey): {}", summary(i))
        });
    ui.label(format!(
        "TSA of the newest {} whole carrier revolutions ({} samples/rev){caption}{twin}",
        t.run.revolutions, t.run.samples_per_rev
    ));
    super::plots::with_legend(ui, super::plots::plot(ui, "tsa", height))
        .x_axis_label("carrier angle (deg)")
        .y_axis_label("TSA (m/s²)")
        .show(ui, |plot| {
            if let Some(h) = t.healthy.and_then(|d| d.tsa.as_ref()) {
                plot.line(Line::new("healthy twin", over_revolution(&h.tsa)).color(HEALTHY));
            }
            if let Some((name, m)) = t.measured.and_then(|(n, d)| Some((n, d.tsa.as_ref()?))) {
                plot.line(
                    Line::new(format!("measured: {name}"), over_revolution(&m.tsa)).color(MEASURED),
                );
            }
            plot.line(Line::new("run", over_revolution(&parts.tsa)).color(PLANET_COLORS[0]));
        });
}

/// Each planet's separated average (x in planet teeth from the tooth in ring mesh at
/// carrier angle 0), the run's solid and the measured record's dashed; nothing when the
/// planets were not separated.
pub fn planets(ui: &mut egui::Ui, t: TsaTraces<'_>, height: f32) {
    if t.run.planets.is_empty() {
        return;
    }
    ui.label(
        "Planet separation (McFadden): each planet's average over its own teeth (a measured record's dashed)",
    );
    for p in &t.run.planets {
        let colour = super::plots::PLANET_COLOR_NAMES[(p.planet - 1) % PLANET_COLORS.len()];
        let i = p.indicators.as_ref().map_or_else(String::new, summary);
        let twin = t
            .healthy
            .and_then(|h| h.planets.iter().find(|q| q.planet == p.planet))
            .and_then(|q| q.indicators.as_ref())
            .map_or_else(String::new, |q| format!(" (healthy twin: {})", summary(q)));
        ui.label(format!(
            "planet {} ({colour}, {} passes): {i}{twin}",
            p.planet, p.passes
        ));
    }
    let teeth = |d: &Diagnostics, v: &[f64]| {
        let m = d.samples_per_mesh.max(1) as f64;
        PlotPoints::new(
            v.iter()
                .enumerate()
                .map(|(i, &y)| [i as f64 / m, y])
                .collect(),
        )
    };
    super::plots::with_legend(ui, super::plots::plot(ui, "planets", height))
        .x_axis_label("planet tooth")
        .y_axis_label("average (m/s²)")
        .show(ui, |plot| {
            if let Some((name, m)) = t.measured {
                for p in &m.planets {
                    let c = PLANET_COLORS[(p.planet - 1) % PLANET_COLORS.len()];
                    plot.line(
                        Line::new(
                            format!("measured planet {} ({name})", p.planet),
                            teeth(m, &p.parts.tsa),
                        )
                        .color(c)
                        .style(LineStyle::dashed_loose()),
                    );
                }
            }
            for p in &t.run.planets {
                let c = PLANET_COLORS[(p.planet - 1) % PLANET_COLORS.len()];
                let name = format!("planet {}", p.planet);
                plot.line(Line::new(name, teeth(t.run, &p.parts.tsa)).color(c));
            }
        });
}
