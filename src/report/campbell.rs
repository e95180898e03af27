//! The Campbell diagram: a spectrogram against carrier speed with the mesh orders
//! k·z_r·f_c and the natural frequencies drawn over it, and their crossings marked.
//!
//! Each STFT frame ([`crate::signal::stft`]) is placed at the mean carrier speed over its
//! samples. A mesh order k is the line f = k z_r C/60 (ring fixed, carrier at C rpm); it
//! crosses a natural frequency f_n at C = 60 f_n / (k z_r). The colour is the amplitude
//! in dB relative to the largest cell of the diagram, clipped at `db_range` below it.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use crate::signal::stft::{Spectrogram, StftOptions, spectrogram};

/// A mesh order crossing a natural frequency.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Crossing {
    /// Harmonic k of the mesh frequency.
    pub order: u32,
    /// The natural frequency f_n crossed, Hz.
    pub mode_hz: f64,
    /// Carrier speed where k f_m = f_n, rpm.
    pub speed_rpm: f64,
}

/// A computed Campbell diagram.
#[derive(Debug, Clone)]
pub struct Campbell {
    /// The short-time spectra of the run-up.
    pub spectrogram: Spectrogram,
    /// Mean carrier speed of each frame, rpm.
    pub frame_rpm: Vec<f64>,
    /// Teeth of the ring (the mesh order z_r of the carrier).
    pub ring_teeth: u32,
    /// Mesh harmonics drawn, 1..=orders.
    pub orders: u32,
    /// Natural frequencies drawn, Hz.
    pub modes_hz: Vec<f64>,
    /// Crossings inside the diagram's speed and frequency range.
    pub crossings: Vec<Crossing>,
    /// Top of the frequency axis, Hz.
    pub fmax_hz: f64,
}

/// Settings of [`compute`].
#[derive(Debug, Clone)]
pub struct CampbellOptions {
    /// The STFT's segment, overlap and window.
    pub stft: StftOptions,
    /// Top of the frequency axis, Hz.
    pub fmax_hz: f64,
    /// Mesh harmonics drawn, 1..=orders.
    pub orders: u32,
    /// Colour range below the largest cell, dB.
    pub db_range: f64,
}

impl Campbell {
    /// The speed range of the frames, rpm.
    pub fn speed_range_rpm(&self) -> (f64, f64) {
        self.frame_rpm
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| {
                (a.min(r), b.max(r))
            })
    }

    /// Along mesh harmonic k: (frame speed, amplitude at k z_r C/60) per frame.
    pub fn ridge(&self, order: u32) -> Vec<(f64, f64)> {
        self.frame_rpm
            .iter()
            .enumerate()
            .filter_map(|(i, &rpm)| {
                let f = f64::from(order * self.ring_teeth) * rpm / 60.0;
                self.spectrogram.at(i, f).map(|a| (rpm, f64::from(a)))
            })
            .collect()
    }
}

/// The Campbell diagram of `x` (sampled at `fs_hz`, carrier speed `rpm` per sample).
pub fn compute(
    x: &[f64],
    rpm: &[f64],
    fs_hz: f64,
    ring_teeth: u32,
    modes_hz: &[f64],
    opts: &CampbellOptions,
) -> Result<Campbell, String> {
    if rpm.len() != x.len() {
        return Err(format!(
            "the speed has {} samples, the signal {}",
            rpm.len(),
            x.len()
        ));
    }
    let spec = spectrogram(x, fs_hz, &opts.stft, Some(opts.fmax_hz)).map_err(|e| e.to_string())?;
    let frame_rpm = spec.frame_means(rpm);
    let mut c = Campbell {
        spectrogram: spec,
        frame_rpm,
        ring_teeth,
        orders: opts.orders,
        modes_hz: modes_hz
            .iter()
            .copied()
            .filter(|&f| f > 0.0 && f <= opts.fmax_hz)
            .collect(),
        crossings: Vec::new(),
        fmax_hz: opts.fmax_hz,
    };
    let (lo, hi) = c.speed_range_rpm();
    for k in 1..=opts.orders {
        for &f in &c.modes_hz {
            let speed_rpm = 60.0 * f / f64::from(k * ring_teeth);
            if (lo..=hi).contains(&speed_rpm) {
                c.crossings.push(Crossing {
                    order: k,
                    mode_hz: f,
                    speed_rpm,
                });
            }
        }
    }
    Ok(c)
}

/// Draws `c` to a PNG at `path`; `highlight` circles one crossing in red with its label.
pub fn draw(
    path: &Path,
    c: &Campbell,
    title: &str,
    db_range: f64,
    highlight: Option<Crossing>,
) -> Result<(), String> {
    super::plot::register_font();
    let err = |e: &dyn std::fmt::Display| format!("cannot draw `{}`: {e}", path.display());
    let root = BitMapBackend::new(path, (1200, 760)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (main, bar) = root.split_horizontally(1080);
    let (lo, hi) = c.speed_range_rpm();
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 1.0, hi + 1.0)
    };
    let mut chart = ChartBuilder::on(&main)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(lo..hi, 0.0..c.fmax_hz)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("carrier speed (rpm)")
        .y_desc("frequency (Hz)")
        .draw()
        .map_err(|e| err(&e))?;
    let s = &c.spectrogram;
    let peak = s
        .amplitude
        .iter()
        .copied()
        .fold(0.0f32, f32::max)
        .max(1e-30);
    let frames = s.times_s.len();
    // Each frame spans half-way to its neighbours in speed (frames sorted by speed).
    let mut order: Vec<usize> = (0..frames).collect();
    order.sort_by(|&a, &b| c.frame_rpm[a].total_cmp(&c.frame_rpm[b]));
    let edge = |j: usize| -> f64 {
        if j == 0 {
            lo
        } else if j == frames {
            hi
        } else {
            (c.frame_rpm[order[j - 1]] + c.frame_rpm[order[j]]) / 2.0
        }
    };
    let rows = ((c.fmax_hz / s.resolution_hz).ceil() as usize).min(s.bins);
    for (j, &frame) in order.iter().enumerate() {
        let (x0, x1) = (edge(j), edge(j + 1));
        if x1 <= x0 {
            continue;
        }
        let f = s.frame(frame);
        chart
            .draw_series((0..rows).map(|k| {
                let db = 20.0 * (f64::from(f[k].max(1e-30)) / f64::from(peak)).log10();
                let h = ((db + db_range) / db_range).clamp(0.0, 1.0);
                let color = ViridisRGB.get_color(h as f32);
                let y0 = (k as f64 - 0.5).max(0.0) * s.resolution_hz;
                let y1 = ((k as f64 + 0.5) * s.resolution_hz).min(c.fmax_hz);
                Rectangle::new([(x0, y0), (x1, y1)], color.filled())
            }))
            .map_err(|e| err(&e))?;
    }
    let line_style = WHITE.mix(0.8).stroke_width(1);
    for k in 1..=c.orders {
        let slope = f64::from(k * c.ring_teeth) / 60.0;
        chart
            .draw_series(LineSeries::new(
                [(lo, slope * lo), (hi, slope * hi)],
                line_style,
            ))
            .map_err(|e| err(&e))?;
        let (xl, yl) = if slope * hi <= c.fmax_hz {
            (hi, slope * hi)
        } else {
            (c.fmax_hz / slope, c.fmax_hz)
        };
        chart
            .draw_series([Text::new(
                format!("{k}f_m"),
                (xl, yl),
                ("sans-serif", 13).into_font().color(&WHITE),
            )])
            .map_err(|e| err(&e))?;
    }
    let mode_style = RGBColor(255, 160, 60).stroke_width(1);
    for &f in &c.modes_hz {
        chart
            .draw_series(DashedLineSeries::new([(lo, f), (hi, f)], 6, 4, mode_style))
            .map_err(|e| err(&e))?;
        chart
            .draw_series([Text::new(
                format!("{f:.1} Hz"),
                (lo, f),
                ("sans-serif", 12)
                    .into_font()
                    .color(&RGBColor(255, 160, 60)),
            )])
            .map_err(|e| err(&e))?;
    }
    chart
        .draw_series(
            c.crossings
                .iter()
                .map(|x| Circle::new((x.speed_rpm, x.mode_hz), 4, WHITE.stroke_width(1))),
        )
        .map_err(|e| err(&e))?;
    if let Some(x) = highlight {
        chart
            .draw_series([
                Circle::new((x.speed_rpm, x.mode_hz), 9, RED.stroke_width(3)).into_dyn(),
                Text::new(
                    format!(
                        "{}f_m × {:.1} Hz at {:.1} rpm",
                        x.order, x.mode_hz, x.speed_rpm
                    ),
                    (x.speed_rpm, x.mode_hz + 0.04 * c.fmax_hz),
                    ("sans-serif", 15).into_font().color(&RED),
                )
                .into_dyn(),
            ])
            .map_err(|e| err(&e))?;
    }
    // The colour bar.
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(45)
        .margin_bottom(57)
        .margin_right(10)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..1.0, -db_range..0.0)
        .map_err(|e| err(&e))?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc("dB re max")
        .draw()
        .map_err(|e| err(&e))?;
    let steps = 100;
    cb.draw_series((0..steps).map(|i| {
        let a = -db_range + db_range * i as f64 / steps as f64;
        let b = -db_range + db_range * (i + 1) as f64 / steps as f64;
        let color = ViridisRGB.get_color(i as f32 / steps as f32);
        Rectangle::new([(0.0, a), (1.0, b)], color.filled())
    }))
    .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossings_are_where_the_orders_meet_the_modes() {
        // yang2017: z_r = 96, the 2662.8 Hz mode meets 7 f_m at 60·2662.8/(7·96) rpm.
        let fs = 8000.0;
        let n = 80_000;
        let rpm: Vec<f64> = (0..n).map(|i| 200.0 + 80.0 * i as f64 / n as f64).collect();
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).sin()).collect();
        let opts = CampbellOptions {
            stft: StftOptions {
                segment: 1024,
                ..StftOptions::default()
            },
            fmax_hz: 3000.0,
            orders: 10,
            db_range: 60.0,
        };
        let c = compute(&x, &rpm, fs, 96, &[2662.8], &opts).unwrap();
        let hit = c.crossings.iter().find(|x| x.order == 7).unwrap();
        assert!((hit.speed_rpm - 237.75).abs() < 0.01, "{hit:?}");
        // Orders 6 (277.4 rpm) and 8 (208.0 rpm) also cross inside 200..280 rpm; 5 and 9 not.
        let orders: Vec<u32> = c.crossings.iter().map(|x| x.order).collect();
        assert_eq!(orders, vec![6, 7, 8], "{:?}", c.crossings);
        let (lo, hi) = c.speed_range_rpm();
        assert!(lo > 200.0 && hi < 280.0 && hi > 275.0, "{lo} {hi}");
    }
}
