//! The time plots' decimated series, kept between frames: a series is min/max-decimated
//! to the plot's pixel columns again only when the history changed (a new batch of
//! samples), the time window moved or the plot's width did. A frame without any of these
//! (paused, hovering, a repaint for another panel) draws the kept points, so the cost of
//! walking the window's samples (up to the whole 10-s history, 400 000 samples a series
//! at the default 40 kHz; a dozen series with the healthy twin) is paid once per batch,
//! not once per frame.
//!
//! The spectra are not cached: they are decimated from at most `max_hz / Δf` bins (a few
//! thousand) per frame, two orders of magnitude less than the time series.

use std::collections::HashMap;
use std::collections::VecDeque;
use std::ops::Range;

use egui_plot::PlotPoint;

use super::history::{History, decimate_series};

/// A time series of the history.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Series {
    /// The analysed sensor's signal.
    Signal,
    /// The healthy twin's signal.
    HealthySignal,
    /// The run's signal minus the healthy twin's.
    Residual,
    /// A mesh's stiffness (sun–planet 1..N, ring–planet 1..N).
    Stiffness(usize),
    /// The healthy twin's stiffness of a mesh.
    HealthyStiffness(usize),
}

impl Series {
    fn values(self, h: &History) -> Option<&VecDeque<f32>> {
        match self {
            Self::Signal => Some(&h.signal_m_per_s2),
            Self::HealthySignal => Some(&h.healthy_signal_m_per_s2),
            Self::Residual => Some(&h.residual_m_per_s2),
            Self::Stiffness(m) => h.stiffness_n_per_m.get(m),
            Self::HealthyStiffness(m) => h.healthy_stiffness_n_per_m.get(m),
        }
    }
}

/// What a kept series was decimated from.
#[derive(Debug, Clone, PartialEq)]
struct Key {
    generation: u64,
    range: Range<usize>,
    buckets: usize,
    scale: f64,
}

/// The kept series (see the module's documentation).
#[derive(Debug, Default)]
pub struct PlotCache {
    entries: HashMap<Series, (Key, Vec<PlotPoint>)>,
    decimations: u64,
}

impl PlotCache {
    /// Makes `series` of `h`, samples `range`, decimated into `buckets` columns and its
    /// values multiplied by `scale`, available to [`Self::points`]; decimates only if
    /// that is not what is kept.
    pub fn prepare(
        &mut self,
        h: &History,
        series: Series,
        range: Range<usize>,
        buckets: usize,
        scale: f64,
    ) {
        let key = Key {
            generation: h.generation(),
            range,
            buckets,
            scale,
        };
        if self.entries.get(&series).is_some_and(|(k, _)| *k == key) {
            return;
        }
        let points = series.values(h).map_or_else(Vec::new, |values| {
            decimate_series(&h.times_s, values, key.range.clone(), buckets)
                .into_iter()
                .map(|[t, v]| PlotPoint::new(t, v * scale))
                .collect()
        });
        self.decimations += 1;
        self.entries.insert(series, (key, points));
    }

    /// The points [`Self::prepare`] made for `series` (none if it was never prepared).
    pub fn points(&self, series: Series) -> &[PlotPoint] {
        self.entries.get(&series).map_or(&[], |(_, p)| p)
    }

    /// How many times a series was decimated (not taken from the cache).
    pub fn decimations(&self) -> u64 {
        self.decimations
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Sample;
    use crate::gearset::SensorModel;

    fn batch(from: u32, n: u32) -> Vec<Sample> {
        (from..from + n)
            .map(|i| {
                let t = f64::from(i) / 1000.0;
                Sample::new(t, (t * 50.0).sin(), 237.0, 0.0, &[1.0e9, 2.0e9])
            })
            .collect()
    }

    #[test]
    fn a_series_is_decimated_once_per_batch_window_or_width() {
        let mut h = History::new(10.0, 1000.0, 10, 2);
        h.extend(&batch(0, 5000), &[], &[], SensorModel::Paper);
        let mut cache = PlotCache::default();
        let range = h.range(1.0, 4.0);
        // Ten frames with nothing new: one decimation.
        for _ in 0..10 {
            cache.prepare(&h, Series::Signal, range.clone(), 400, 1.0);
        }
        assert_eq!(cache.decimations(), 1);
        // The points are exactly the decimation's (3001 samples into 400 columns: ≤ 800).
        let direct = decimate_series(&h.times_s, &h.signal_m_per_s2, range.clone(), 400);
        let kept: Vec<[f64; 2]> = cache
            .points(Series::Signal)
            .iter()
            .map(|p| [p.x, p.y])
            .collect();
        assert_eq!(kept, direct);
        assert!(kept.len() <= 800 && kept.len() > 400, "{}", kept.len());
        // Another width, another window, a new batch: one decimation each.
        cache.prepare(&h, Series::Signal, range.clone(), 300, 1.0);
        cache.prepare(&h, Series::Signal, h.range(1.5, 4.5), 300, 1.0);
        assert_eq!(cache.decimations(), 3);
        h.extend(&batch(5000, 100), &[], &[], SensorModel::Paper);
        cache.prepare(&h, Series::Signal, h.range(1.5, 4.5), 300, 1.0);
        assert_eq!(cache.decimations(), 4);
        // Series are kept apart, and scaled: mesh 2's 2e9 N/m at 1e-8 is 20.
        cache.prepare(&h, Series::Stiffness(1), h.range(1.5, 4.5), 300, 1e-8);
        assert_eq!(cache.decimations(), 5);
        assert!(
            cache
                .points(Series::Stiffness(1))
                .iter()
                .all(|p| (p.y - 20.0).abs() < 1e-6)
        );
        // A new history of the same content is not mistaken for the old one.
        let mut fresh = History::new(10.0, 1000.0, 10, 2);
        fresh.extend(&batch(0, 5000), &[], &[], SensorModel::Paper);
        cache.prepare(&fresh, Series::Signal, range, 400, 1.0);
        assert_eq!(cache.decimations(), 6);
        // A series the history lacks (no twin) has no points.
        cache.prepare(&h, Series::HealthySignal, 0..10, 300, 1.0);
        assert!(cache.points(Series::HealthySignal).is_empty());
        assert!(cache.points(Series::HealthyStiffness(0)).is_empty());
    }
}
