//! PNG line charts (plotters, bitmap backend, the bundled DejaVu Sans font).

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;
use plotters::style::FontStyle;

/// One line of a chart.
pub struct Series {
    /// Its legend entry.
    pub label: String,
    /// Its points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Drawn grey, whatever its place among the panel's series: a reference such as the
    /// healthy twin (grey in every figure, as in the explorer); put first, it lies under
    /// the others.
    pub grey: bool,
}

/// One chart (a panel of a figure).
pub struct Panel {
    /// The panel's title.
    pub title: String,
    /// Its x axis's label.
    pub x_label: String,
    /// Its y axis's label.
    pub y_label: String,
    /// Its lines.
    pub series: Vec<Series>,
    /// Vertical markers: (x, label).
    pub markers: Vec<(f64, String)>,
    /// x range; None: the data's.
    pub x_range: Option<(f64, f64)>,
}

const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

static FONT: Once = Once::new();

/// Registers the bundled font once (every figure's first step).
pub(crate) fn register_font() {
    FONT.call_once(|| {
        // The bytes are a valid TrueType font shipped with the crate.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../../assets/fonts/DejaVuSans.ttf"),
        );
    });
}

/// Reduces a long series to at most 2 points per bucket (min and max), so a chart of
/// 160 000 samples draws as fast as one of 4 000 and keeps every peak.
pub fn decimate(points: &[(f64, f64)], buckets: usize) -> Vec<(f64, f64)> {
    if points.len() <= 2 * buckets || buckets == 0 {
        return points.to_vec();
    }
    let per = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets);
    for chunk in points.chunks(per) {
        let lo = chunk.iter().min_by(|a, b| a.1.total_cmp(&b.1)).copied();
        let hi = chunk.iter().max_by(|a, b| a.1.total_cmp(&b.1)).copied();
        if let (Some(lo), Some(hi)) = (lo, hi) {
            if lo.0 <= hi.0 {
                out.extend([lo, hi]);
            } else {
                out.extend([hi, lo]);
            }
        }
    }
    out
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * lo.abs().max(1.0) {
        return (lo - 1.0, hi + 1.0);
    }
    (lo, hi)
}

/// Draws `panels` stacked vertically into a PNG of `width` × (`panel_height` × panels).
pub fn draw(path: &Path, width: u32, panel_height: u32, panels: &[Panel]) -> Result<(), String> {
    register_font();
    let height = panel_height * panels.len().max(1) as u32;
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("cannot draw `{}`: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (area, panel) in areas.iter().zip(panels) {
        let xs = panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0));
        let (x0, x1) = panel.x_range.unwrap_or_else(|| range(xs));
        let ys = panel.series.iter().flat_map(|s| {
            s.points
                .iter()
                .filter(|p| p.0 >= x0 && p.0 <= x1)
                .map(|p| p.1)
        });
        let (y0, y1) = range(ys);
        let pad = 0.05 * (y1 - y0);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(panel.x_label.as_str())
            .y_desc(panel.y_label.as_str())
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(|e| err(&e))?;
        // Marker labels that would overlap go one row lower each (the gallery's
        // f_p - f_c, f_p, f_p + f_c sat on one another).
        let font = ("sans-serif", 13).into_font().color(&BLACK);
        let shown: Vec<&(f64, String)> = panel
            .markers
            .iter()
            .filter(|(x, _)| *x >= x0 && *x <= x1)
            .collect();
        let spans: Vec<(f64, f64)> = shown
            .iter()
            .map(|(x, label)| {
                let left = f64::from(chart.backend_coord(&(*x, y1)).0);
                let w = area.estimate_text_size(label, &font).map_or(0, |s| s.0);
                (left, left + f64::from(w))
            })
            .collect();
        let rows = label_rows(&spans);
        let plot_px = f64::from(chart.plotting_area().dim_in_pixel().1.max(1));
        let row_dy = 15.0 * (y1 - y0 + 2.0 * pad) / plot_px;
        for ((x, label), row) in shown.into_iter().zip(rows) {
            let c = RGBColor(120, 120, 120);
            chart
                .draw_series(LineSeries::new(
                    [(*x, y0 - pad), (*x, y1 + pad)],
                    c.stroke_width(1),
                ))
                .map_err(|e| err(&e))?;
            chart
                .draw_series(std::iter::once(Text::new(
                    label.clone(),
                    (*x, y1 + pad * 0.2 - row as f64 * row_dy),
                    font.clone(),
                )))
                .map_err(|e| err(&e))?;
        }
        // The palette's colours go to the coloured series in order; a grey one takes none.
        let mut next = 0;
        for s in &panel.series {
            let color = if s.grey {
                RGBColor(150, 150, 150)
            } else {
                next += 1;
                COLORS[(next - 1) % COLORS.len()]
            };
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0 >= x0 && p.0 <= x1)
                .collect();
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(1)))
                .map_err(|e| err(&e))?
                .label(s.label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 16, y)], color.stroke_width(2))
                });
        }
        if panel.series.len() > 1 || panel.series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 12))
                .draw()
                .map_err(|e| err(&e))?;
        }
    }
    root.present().map_err(|e| err(&e))
}

/// A row for each label so that no two labels in a row overlap: `spans` are the labels'
/// (left, right) extents in pixels, in any order; taken by their left edges, each goes
/// into the lowest row whose last label ends before it starts (1 px apart at least).
/// Written here because plotters places text where it is told and no more.
pub fn label_rows(spans: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..spans.len()).collect();
    order.sort_by(|&i, &j| spans[i].0.total_cmp(&spans[j].0));
    let mut row_ends: Vec<f64> = Vec::new();
    let mut rows = vec![0; spans.len()];
    for i in order {
        let (left, right) = spans[i];
        let row = match row_ends.iter().position(|&end| end + 1.0 <= left) {
            Some(r) => r,
            None => {
                row_ends.push(f64::NEG_INFINITY);
                row_ends.len() - 1
            }
        };
        row_ends[row] = right;
        rows[i] = row;
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_in_one_row_never_overlap() {
        // Three labels at nearly one place, one apart from them, one after the first.
        let spans = [
            (100.0, 160.0),
            (102.0, 150.0),
            (300.0, 340.0),
            (101.0, 170.0),
            (161.0, 200.0),
        ];
        let rows = label_rows(&spans);
        assert_eq!(rows, [0, 2, 0, 1, 0]);
        for i in 0..spans.len() {
            for j in 0..i {
                let apart = spans[i].1 < spans[j].0 || spans[j].1 < spans[i].0;
                assert!(
                    rows[i] != rows[j] || apart,
                    "{i} and {j} overlap in row {}",
                    rows[i]
                );
            }
        }
    }

    #[test]
    fn decimation_keeps_extremes() {
        let pts: Vec<(f64, f64)> = (0..10_000)
            .map(|i| (i as f64, if i == 4321 { 9.0 } else { 0.0 }))
            .collect();
        let d = decimate(&pts, 100);
        assert!(d.len() <= 200);
        assert!(d.iter().any(|p| p.1 == 9.0));
    }
}
