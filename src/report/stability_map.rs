//! The stability map of `gearscope stability --speeds … --out map.png`: the largest
//! Floquet multiplier against speed, unstable ranges shaded, and the speeds where mesh
//! harmonics meet natural frequencies marked; below it the growth rate ln|μ|/T_m of the
//! least damped motion (a flat line there is no parametric effect: the mesh period only
//! rescales the multiplier).

use std::path::Path;

use plotters::prelude::*;

use super::plot::{label_rows, register_font};
use crate::dynamics::floquet::UNSTABLE_ABOVE;
use crate::dynamics::{Crossing, Stability};

/// Draws the map of `points` (ascending speeds) for preset `name`.
pub fn draw_stability_map(
    path: &Path,
    name: &str,
    points: &[Stability],
    crossings: &[Crossing],
) -> Result<(), String> {
    register_font();
    let err = |e: &dyn std::fmt::Display| format!("cannot draw `{}`: {e}", path.display());
    let root = BitMapBackend::new(path, (1200, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (top, bottom) = root.split_vertically(600);
    let (x0, x1) = match (points.first(), points.last()) {
        (Some(a), Some(b)) if b.speed_rpm > a.speed_rpm => (a.speed_rpm, b.speed_rpm),
        (Some(a), _) => (a.speed_rpm - 1.0, a.speed_rpm + 1.0),
        _ => (0.0, 1.0),
    };
    let y_max = points
        .iter()
        .map(|p| p.max_multiplier)
        .filter(|m| m.is_finite())
        .fold(1.05_f64, f64::max)
        * 1.02;
    let y_min = points
        .iter()
        .map(|p| p.max_multiplier)
        .filter(|m| m.is_finite())
        .fold(0.95_f64, f64::min)
        .min(0.95);
    let mut chart = ChartBuilder::on(&top)
        .caption(
            format!("{name}: parametric stability (largest Floquet multiplier per mesh period)"),
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y_min..y_max)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("carrier speed (rpm)")
        .y_desc("max |multiplier|")
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|e| err(&e))?;
    // Shade each unstable point's half-spacing on both sides.
    let shade = RGBColor(214, 39, 40).mix(0.18);
    for (i, p) in points.iter().enumerate() {
        if p.stable {
            continue;
        }
        let left = if i > 0 {
            0.5 * (points[i - 1].speed_rpm + p.speed_rpm)
        } else {
            p.speed_rpm
        };
        let right = points
            .get(i + 1)
            .map_or(p.speed_rpm, |n| 0.5 * (n.speed_rpm + p.speed_rpm));
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(left, y_min), (right.max(left + 1e-9), y_max)],
                shade.filled(),
            )))
            .map_err(|e| err(&e))?;
    }
    // The crossings' lines, then their labels in rows so that none is drawn over another
    // (several harmonics meet modes at nearly one speed), each right of its line or, at
    // the right edge, left of it; a label repeated at the same place is drawn once.
    let font = ("sans-serif", 11).into_font();
    let right_edge = chart.plotting_area().get_pixel_range().0.end;
    let top_px = chart.backend_coord(&(x0, y_max)).1;
    let mut labels = Vec::new();
    for c in crossings {
        let color = if c.multiple == 1 {
            RGBColor(120, 120, 120)
        } else {
            RGBColor(44, 160, 44)
        };
        chart
            .draw_series(LineSeries::new(
                [(c.speed_rpm, y_min), (c.speed_rpm, y_max)],
                color.stroke_width(1),
            ))
            .map_err(|e| err(&e))?;
        let text = if c.multiple == 1 {
            format!("{}f_m={:.0}", c.harmonic, c.natural_hz)
        } else {
            format!("{}f_m=2x{:.0}", c.harmonic, c.natural_hz)
        };
        let width = top
            .estimate_text_size(&text, &font.clone().into())
            .map_or(60, |s| s.0) as i32;
        let px = chart.backend_coord(&(c.speed_rpm, y_max)).0;
        let left = if px + 2 + width <= right_edge {
            px + 2
        } else {
            px - 2 - width
        };
        // A degenerate mode pair gives the same crossing twice: one label.
        let repeated = labels
            .iter()
            .any(|(t, _, l, _): &(String, RGBColor, i32, i32)| *t == text && (l - left).abs() <= 2);
        if !repeated {
            labels.push((text, color, left, width));
        }
    }
    let spans: Vec<(f64, f64)> = labels
        .iter()
        .map(|&(_, _, left, width)| (f64::from(left), f64::from(left + width)))
        .collect();
    for ((text, color, left, _), row) in labels.into_iter().zip(label_rows(&spans)) {
        let y = top_px + 4 + 13 * row as i32;
        top.draw(&Text::new(text, (left, y), font.color(&color)))
            .map_err(|e| err(&e))?;
    }
    chart
        .draw_series(LineSeries::new(
            [(x0, UNSTABLE_ABOVE), (x1, UNSTABLE_ABOVE)],
            BLACK.stroke_width(1),
        ))
        .map_err(|e| err(&e))?
        .label("|multiplier| = 1 (stability limit)")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLACK.stroke_width(1)));
    let blue = RGBColor(31, 119, 180);
    chart
        .draw_series(LineSeries::new(
            points.iter().map(|p| (p.speed_rpm, p.max_multiplier)),
            blue.stroke_width(2),
        ))
        .map_err(|e| err(&e))?
        .label("largest |multiplier| (rigid angle excluded); shaded red: unstable")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], blue.stroke_width(2)));
    chart
        .draw_series(
            points
                .iter()
                .map(|p| Circle::new((p.speed_rpm, p.max_multiplier), 2, blue.filled())),
        )
        .map_err(|e| err(&e))?;
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 12))
        .draw()
        .map_err(|e| err(&e))?;
    growth_panel(&bottom, points, (x0, x1)).map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

/// ln(max |multiplier|) / T_m against speed, 1/s, with the zero line.
fn growth_panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    points: &[Stability],
    (x0, x1): (f64, f64),
) -> Result<(), Box<dyn std::error::Error>> {
    let rates: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.speed_rpm, p.growth_rate_per_s))
        .filter(|p| p.1.is_finite())
        .collect();
    let lo = rates.iter().map(|p| p.1).fold(0.0_f64, f64::min);
    let hi = rates.iter().map(|p| p.1).fold(0.0_f64, f64::max);
    let pad = 0.1 * (hi - lo).max(1.0);
    let mut chart = ChartBuilder::on(area)
        .caption(
            "growth rate of the least damped motion, ln|multiplier| / T_m (> 0: grows)",
            ("sans-serif", 16),
        )
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .x_desc("carrier speed (rpm)")
        .y_desc("1/s")
        .label_style(("sans-serif", 13))
        .draw()?;
    chart.draw_series(LineSeries::new(
        [(x0, 0.0), (x1, 0.0)],
        BLACK.stroke_width(1),
    ))?;
    // The map's colours: blue the stage's curve, red only where it grows (unstable).
    let (blue, red) = (RGBColor(31, 119, 180), RGBColor(214, 39, 40));
    chart.draw_series(LineSeries::new(rates.iter().copied(), blue.stroke_width(2)))?;
    chart.draw_series(rates.iter().map(|&p| {
        let c = if p.1 > 0.0 { red } else { blue };
        Circle::new(p, if p.1 > 0.0 { 4 } else { 2 }, c.filled())
    }))?;
    Ok(())
}
