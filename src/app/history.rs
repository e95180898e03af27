//! The explorer's memory of a run: ring buffers of the last `length_s` seconds of
//! samples (signal, mesh stiffness, the healthy twin) and poses, and min/max decimation
//! so that a plot draws at most two points per pixel column however long the span.

use std::collections::VecDeque;
use std::ops::Range;

use super::settings::RunSetup;
use super::settings::Settings;
use crate::dynamics::{Pose, Sample};
use crate::gearset::SensorModel;

/// A fixed-capacity series of samples and poses, oldest dropped first.
#[derive(Debug, Clone)]
pub struct History {
    sample_capacity: usize,
    pose_capacity: usize,
    sample_rate_hz: f64,
    /// Sample times, s.
    pub times_s: VecDeque<f64>,
    /// The analysed sensor's signal, m/s².
    pub signal_m_per_s2: VecDeque<f32>,
    /// The sensor whose signal `signal_m_per_s2` holds (the analysed one: the transfer
    /// path for `transfer-path`, else the ring sensor), set by each batch.
    pub signal_sensor: SensorModel,
    /// Per mesh (sun–planet 1..N, ring–planet 1..N), N/m.
    pub stiffness_n_per_m: Vec<VecDeque<f32>>,
    /// Carrier speed at each sample, rpm.
    pub carrier_rpm: VecDeque<f32>,
    /// The carrier angle at each sample, revolutions from the run's first sample: the
    /// carrier speed integrated by the trapezoid rule as `analyze` integrates a simulated
    /// CSV's `carrier_speed_rpm` (in f64, over the whole run, not only what is kept).
    pub carrier_revs: VecDeque<f64>,
    /// The newest sample's carrier speed (rpm) and angle (rev), for the integration.
    last_carrier: Option<(f64, f64)>,
    /// The healthy twin's signal and stiffness (empty when not compared).
    pub healthy_signal_m_per_s2: VecDeque<f32>,
    /// The healthy twin's mesh stiffnesses, as `stiffness_n_per_m` (empty when not compared).
    pub healthy_stiffness_n_per_m: Vec<VecDeque<f32>>,
    /// The residual: the run's signal minus the healthy twin's at the same sample, the
    /// fault's signature alone (differenced in f64 before it is stored; empty when not
    /// compared).
    pub residual_m_per_s2: VecDeque<f32>,
    /// The bodies' poses, every few samples (the gear view's frames).
    pub poses: VecDeque<Pose>,
    /// Changes whenever the series do (a new history, each [`Self::extend`]); unique
    /// across histories, so that a decimated copy can tell it is stale.
    generation: u64,
}

/// The next history generation (process-wide, never repeated).
fn next_generation() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

impl History {
    /// Room for the history length and sample rate of `settings`, for `setup`'s meshes and
    /// pose rate.
    pub fn for_run(settings: &Settings, setup: &RunSetup) -> Self {
        Self::new(
            settings.history_s,
            settings.sample_rate_hz,
            setup.pose_every,
            2 * setup.gear_set.planet_count(),
        )
    }

    /// Room for `length_s` seconds at `sample_rate_hz`, poses every `pose_every` samples,
    /// for `meshes` meshes.
    pub fn new(length_s: f64, sample_rate_hz: f64, pose_every: u32, meshes: usize) -> Self {
        let sample_capacity = (length_s * sample_rate_hz).ceil().max(2.0) as usize;
        let pose_capacity = sample_capacity / pose_every.max(1) as usize + 2;
        Self {
            sample_capacity,
            pose_capacity,
            sample_rate_hz,
            times_s: VecDeque::with_capacity(sample_capacity),
            signal_m_per_s2: VecDeque::with_capacity(sample_capacity),
            stiffness_n_per_m: vec![VecDeque::with_capacity(sample_capacity); meshes],
            carrier_rpm: VecDeque::with_capacity(sample_capacity),
            carrier_revs: VecDeque::with_capacity(sample_capacity),
            last_carrier: None,
            healthy_signal_m_per_s2: VecDeque::new(),
            residual_m_per_s2: VecDeque::new(),
            signal_sensor: SensorModel::Paper,
            healthy_stiffness_n_per_m: vec![VecDeque::new(); meshes],
            poses: VecDeque::with_capacity(pose_capacity),
            generation: next_generation(),
        }
    }

    /// Which state of the series this is (see the field).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The samples' rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// Samples held at most.
    pub fn sample_capacity(&self) -> usize {
        self.sample_capacity
    }

    /// Appends samples (and their healthy twins, if any) and poses; the signal kept is
    /// the one `sensor` analyses ([`Sample::analysed`]).
    pub fn extend(
        &mut self,
        samples: &[Sample],
        healthy: &[Sample],
        poses: &[Pose],
        sensor: SensorModel,
    ) {
        let cap = self.sample_capacity;
        self.generation = next_generation();
        self.signal_sensor = sensor;
        fn push<T>(q: &mut VecDeque<T>, v: T, cap: usize) {
            if q.len() == cap {
                q.pop_front();
            }
            q.push_back(v);
        }
        for (i, s) in samples.iter().enumerate() {
            push(&mut self.times_s, s.time_s, cap);
            push(&mut self.signal_m_per_s2, s.analysed(sensor) as f32, cap);
            push(&mut self.carrier_rpm, s.carrier_speed_rpm as f32, cap);
            let rpm = s.carrier_speed_rpm;
            let revs = self.last_carrier.map_or(0.0, |(rpm0, revs0)| {
                revs0 + (rpm0 + rpm) * (0.5 / self.sample_rate_hz / 60.0)
            });
            self.last_carrier = Some((rpm, revs));
            push(&mut self.carrier_revs, revs, cap);
            for (q, &k) in self
                .stiffness_n_per_m
                .iter_mut()
                .zip(s.mesh_stiffness_n_per_m())
            {
                push(q, k as f32, cap);
            }
            if let Some(h) = healthy.get(i) {
                push(
                    &mut self.healthy_signal_m_per_s2,
                    h.analysed(sensor) as f32,
                    cap,
                );
                push(
                    &mut self.residual_m_per_s2,
                    (s.analysed(sensor) - h.analysed(sensor)) as f32,
                    cap,
                );
                for (q, &k) in self
                    .healthy_stiffness_n_per_m
                    .iter_mut()
                    .zip(h.mesh_stiffness_n_per_m())
                {
                    push(q, k as f32, cap);
                }
            }
        }
        for p in poses {
            push(&mut self.poses, p.clone(), self.pose_capacity);
        }
    }

    /// Oldest and newest sample times, s.
    pub fn span_s(&self) -> Option<(f64, f64)> {
        Some((*self.times_s.front()?, *self.times_s.back()?))
    }

    /// Indices of the samples with t0 ≤ t ≤ t1.
    pub fn range(&self, t0: f64, t1: f64) -> Range<usize> {
        let a = self.times_s.partition_point(|&t| t < t0);
        let b = self.times_s.partition_point(|&t| t <= t1);
        a..b.max(a)
    }

    /// The pose nearest to `t` (s), if any.
    pub fn pose_at(&self, t: f64) -> Option<&Pose> {
        let i = self.poses.partition_point(|p| p.time_s < t);
        let after = self.poses.get(i);
        let before = i.checked_sub(1).and_then(|j| self.poses.get(j));
        match (before, after) {
            (Some(b), Some(a)) => Some(if t - b.time_s <= a.time_s - t { b } else { a }),
            (b, a) => b.or(a),
        }
    }

    /// Oldest and newest pose times, s: the range the playhead may take ((0, 0) before
    /// the first pose).
    pub fn pose_span_s(&self) -> (f64, f64) {
        match (self.poses.front(), self.poses.back()) {
            (Some(a), Some(b)) => (a.time_s, b.time_s),
            _ => (0.0, 0.0),
        }
    }

    /// The newest `n` signal samples (fewer if the history is shorter), oldest first.
    pub fn last_signal(&self, n: usize) -> Vec<f64> {
        newest(&self.signal_m_per_s2, n)
    }

    /// The newest `n` healthy-twin samples.
    pub fn last_healthy_signal(&self, n: usize) -> Vec<f64> {
        newest(&self.healthy_signal_m_per_s2, n)
    }

    /// The newest `n` samples of the residual (run − healthy twin).
    pub fn last_residual(&self, n: usize) -> Vec<f64> {
        newest(&self.residual_m_per_s2, n)
    }

    /// Mean carrier speed of the newest `n` samples, rpm.
    pub fn mean_carrier_rpm(&self, n: usize) -> Option<f64> {
        let len = self.carrier_rpm.len();
        let tail = self.carrier_rpm.range(len.saturating_sub(n)..);
        let count = tail.len();
        (count > 0).then(|| tail.map(|&v| f64::from(v)).sum::<f64>() / count as f64)
    }
}

/// Min/max decimation of the points (x(i), y(i)), i in `range`, into at most `buckets`
/// columns: each column contributes its minimum and maximum, in order, so peaks survive.
/// Short ranges come back whole.
pub fn decimate(
    range: Range<usize>,
    buckets: usize,
    x: impl Fn(usize) -> f64,
    y: impl Fn(usize) -> f64,
) -> Vec<[f64; 2]> {
    let n = range.len();
    let buckets = buckets.max(1);
    if n <= 2 * buckets {
        return range.map(|i| [x(i), y(i)]).collect();
    }
    let mut out = Vec::with_capacity(2 * buckets);
    for b in 0..buckets {
        let lo = range.start + n * b / buckets;
        let hi = range.start + n * (b + 1) / buckets;
        if lo >= hi {
            continue;
        }
        let (mut imin, mut imax) = (lo, lo);
        let (mut vmin, mut vmax) = (y(lo), y(lo));
        for i in lo + 1..hi {
            let v = y(i);
            if v < vmin {
                (imin, vmin) = (i, v);
            }
            if v > vmax {
                (imax, vmax) = (i, v);
            }
        }
        let (first, second) = if imin <= imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push([x(first), y(first)]);
        if second != first {
            out.push([x(second), y(second)]);
        }
    }
    out
}

/// [`decimate`] of a history series `values` (indexed like `times_s`).
pub fn decimate_series(
    times_s: &VecDeque<f64>,
    values: &VecDeque<f32>,
    range: Range<usize>,
    buckets: usize,
) -> Vec<[f64; 2]> {
    let end = range.end.min(values.len()).min(times_s.len());
    decimate(
        range.start.min(end)..end,
        buckets,
        |i| times_s[i],
        |i| f64::from(values[i]),
    )
}

/// The newest `n` values of `q`, in f64.
fn newest(q: &VecDeque<f32>, n: usize) -> Vec<f64> {
    q.range(q.len().saturating_sub(n)..)
        .map(|&v| f64::from(v))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, v: f64) -> Sample {
        Sample::new(t, v, 237.0, 0.0, &[1.0e9, 2.0e9])
    }

    #[test]
    fn ring_buffer_keeps_the_newest_samples() {
        // 1 s at 100 Hz: 100 samples held, poses every 10 samples → 12.
        let mut h = History::new(1.0, 100.0, 10, 2);
        let samples: Vec<Sample> = (0..250)
            .map(|i| sample(f64::from(i) / 100.0, f64::from(i)))
            .collect();
        h.extend(&samples, &[], &[], SensorModel::Paper);
        assert_eq!(h.times_s.len(), 100);
        assert_eq!(h.span_s(), Some((1.5, 2.49)));
        assert_eq!(h.last_signal(3), vec![247.0, 248.0, 249.0]);
        assert_eq!(h.range(2.0, 2.1), 50..61);
        assert_eq!(h.stiffness_n_per_m[1].len(), 100);
        // The carrier angle counts from the run's first sample, not the oldest kept one:
        // 237 rpm for 2.49 s (249 steps of 1/100 s) is 9.8355 revolutions.
        let newest = *h.carrier_revs.back().unwrap();
        assert!((newest - 237.0 / 60.0 * 2.49).abs() < 1e-12, "{newest}");
        assert_eq!(h.carrier_revs.len(), 100);
        // The series says which sensor it holds (the waveform's legend reads it).
        assert_eq!(h.signal_sensor, SensorModel::Paper);
        let mut tp = samples[249];
        tp.transfer_path_m_per_s2 = -7.0;
        h.extend(&[tp], &[], &[], SensorModel::TransferPath);
        assert_eq!(h.signal_sensor, SensorModel::TransferPath);
        assert_eq!(
            h.last_signal(1),
            vec![-7.0],
            "the transfer path's value is kept"
        );
    }

    #[test]
    fn decimation_bounds_points_and_keeps_extremes() {
        let mut h = History::new(10.0, 1000.0, 10, 0);
        let samples: Vec<Sample> = (0..10_000)
            .map(|i| {
                let t = f64::from(i) / 1000.0;
                // A sine with one spike the decimation must not lose.
                let v = if i == 4321 { 50.0 } else { (t * 37.0).sin() };
                sample(t, v)
            })
            .collect();
        h.extend(&samples, &[], &[], SensorModel::Paper);
        let pts = decimate_series(&h.times_s, &h.signal_m_per_s2, 0..10_000, 400);
        assert!(pts.len() <= 800, "{} points", pts.len());
        assert!(pts.iter().any(|p| p[1] == 50.0));
        let min = pts.iter().map(|p| p[1]).fold(f64::MAX, f64::min);
        assert!((min + 1.0).abs() < 1e-3, "min {min}");
        // In time order.
        assert!(pts.windows(2).all(|w| w[0][0] < w[1][0]));
        // Short ranges are not decimated.
        assert_eq!(
            decimate_series(&h.times_s, &h.signal_m_per_s2, 10..20, 400).len(),
            10
        );
    }
}
