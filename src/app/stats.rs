//! Frame-time and simulation-speed statistics of an explorer session (the debug overlay
//! and `gearscope app --stats-out`).

use std::collections::VecDeque;

use serde::Serialize;

/// CPU time consumed by the calling thread so far, s (what the frame budget counts: a
/// frame preempted by the simulation or the software rasteriser does not count their
/// time). None where the platform has no per-thread clock.
pub fn thread_cpu_s() -> Option<f64> {
    #[cfg(unix)]
    {
        let mut ts = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: clock_gettime writes one timespec through a valid pointer.
        let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
        (rc == 0).then_some(ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9)
    }
    #[cfg(not(unix))]
    {
        None
    }
}

/// Frames kept for the rolling figures.
const ROLLING: usize = 240;

/// One drawn frame: the UI code's CPU and wall time and when the frame began.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Frame {
    cpu_ms: f64,
    wall_ms: f64,
    /// Wall time since the window opened, s.
    at_s: f64,
}

/// CPU time of the UI code per frame, the frame rate, and the simulation's pace.
#[derive(Debug, Clone, Default)]
pub struct FrameStats {
    recent: VecDeque<Frame>,
    all: Vec<Frame>,
    /// Simulated seconds per wall second, smoothed.
    pub sim_speed_x: f64,
    speed_samples: Vec<f64>,
}

/// A summary, for the overlay and the JSON report.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Summary {
    /// Frames drawn after the first second.
    pub frames: usize,
    /// Mean CPU time of the UI code a frame, ms.
    pub cpu_ms_mean: f64,
    /// 95th percentile of it, ms.
    pub cpu_ms_p95: f64,
    /// Longest of it, ms.
    pub cpu_ms_max: f64,
    /// Frames per second of wall time: (frames − 1) over the time from the first frame's
    /// start to the last one's (0 with fewer than two frames).
    pub fps_mean: f64,
    /// The 5th percentile of the per-frame rate 1/interval (the rate the slowest 5 % of
    /// frames fall below), from the 95th-percentile interval between frame starts.
    pub fps_p5: f64,
    /// The longest interval between two frame starts, ms, among frames that began after
    /// the first second (start-up excluded: the first frames compile shaders).
    pub interval_ms_max_after_1s: f64,
    /// The longest wall time of the UI code of one frame, ms, after the first second: a
    /// UI thread that blocks (on a lock, a channel, the disk) shows here, whatever the
    /// rasteriser's pace.
    pub ui_wall_ms_max_after_1s: f64,
    /// Mean simulation speed while it ran, × real time.
    pub sim_speed_x_mean: f64,
}

/// Mean, nearest-rank 95th percentile and maximum (zeros when empty).
fn summary(ms: &[f64]) -> (f64, f64, f64) {
    if ms.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    let mut sorted = ms.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mean = ms.iter().sum::<f64>() / ms.len() as f64;
    let p95 = sorted[((sorted.len() - 1) as f64 * 0.95).round() as usize];
    (mean, p95, sorted[sorted.len() - 1])
}

impl FrameStats {
    /// Records one frame: its UI code's CPU and wall time, ms, and its start, s of wall
    /// time since the window opened (non-decreasing).
    pub fn frame(&mut self, cpu_ms: f64, wall_ms: f64, at_s: f64) {
        if ![cpu_ms, wall_ms, at_s].iter().all(|x| x.is_finite()) {
            return;
        }
        let f = Frame {
            cpu_ms,
            wall_ms,
            at_s,
        };
        if self.recent.len() == ROLLING {
            self.recent.pop_front();
        }
        self.recent.push_back(f);
        // An hour at 60 fps is 216 000 frames (3.5 MB): bounded enough.
        if self.all.len() < 216_000 {
            self.all.push(f);
        }
    }

    /// Records a batch's simulation speed (× real time); 0 while paused is ignored.
    pub fn speed(&mut self, x: f64) {
        if x > 0.0 && x.is_finite() {
            self.sim_speed_x = if self.sim_speed_x > 0.0 {
                0.9 * self.sim_speed_x + 0.1 * x
            } else {
                x
            };
            if self.speed_samples.len() < 1_000_000 {
                self.speed_samples.push(x);
            }
        }
    }

    /// The last few seconds.
    pub fn rolling(&self) -> Summary {
        let frames: Vec<Frame> = self.recent.iter().copied().collect();
        self.make(&frames)
    }

    /// The whole session.
    pub fn session(&self) -> Summary {
        self.make(&self.all)
    }

    fn make(&self, frames: &[Frame]) -> Summary {
        let cpu: Vec<f64> = frames.iter().map(|f| f.cpu_ms).collect();
        let (mean, p95, max) = summary(&cpu);
        // Each interval between frame starts, ms, with the start of its first frame, s.
        let intervals: Vec<(f64, f64)> = frames
            .windows(2)
            .map(|w| (w[0].at_s, (w[1].at_s - w[0].at_s) * 1e3))
            .collect();
        let intervals_ms: Vec<f64> = intervals.iter().map(|i| i.1).collect();
        let (_, interval_p95, _) = summary(&intervals_ms);
        let span_s = match (frames.first(), frames.last()) {
            (Some(a), Some(b)) => b.at_s - a.at_s,
            _ => 0.0,
        };
        let n = self.speed_samples.len();
        Summary {
            frames: frames.len(),
            cpu_ms_mean: mean,
            cpu_ms_p95: p95,
            cpu_ms_max: max,
            fps_mean: if span_s > 0.0 {
                (frames.len() - 1) as f64 / span_s
            } else {
                0.0
            },
            fps_p5: if interval_p95 > 0.0 {
                1e3 / interval_p95
            } else {
                0.0
            },
            interval_ms_max_after_1s: intervals
                .iter()
                .filter(|i| i.0 >= 1.0)
                .map(|i| i.1)
                .fold(0.0, f64::max),
            ui_wall_ms_max_after_1s: frames
                .iter()
                .filter(|f| f.at_s >= 1.0)
                .map(|f| f.wall_ms)
                .fold(0.0, f64::max),
            sim_speed_x_mean: if n > 0 {
                self.speed_samples.iter().sum::<f64>() / n as f64
            } else {
                0.0
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_and_rolling_window() {
        let mut s = FrameStats::default();
        for i in 1..=300 {
            s.frame(f64::from(i), f64::from(i), f64::from(i) * 0.01);
        }
        let all = s.session();
        assert_eq!(all.frames, 300);
        assert!((all.cpu_ms_mean - 150.5).abs() < 1e-9);
        // Nearest-rank 95th percentile of 1..=300: index round(299 × 0.95) = 284 → 285.
        assert_eq!(all.cpu_ms_p95, 285.0);
        assert_eq!(all.cpu_ms_max, 300.0);
        // The rolling window holds the last 240 frames: 61..=300.
        assert!((s.rolling().cpu_ms_mean - 180.5).abs() < 1e-9);
        // 300 frames 10 ms apart: 100 fps, every interval 10 ms.
        assert!((all.fps_mean - 100.0).abs() < 1e-6, "{}", all.fps_mean);
        assert!((all.fps_p5 - 100.0).abs() < 1e-6, "{}", all.fps_p5);
        assert!((all.interval_ms_max_after_1s - 10.0).abs() < 1e-6);
        s.speed(3.0);
        s.speed(0.0);
        s.speed(1.0);
        assert!((s.session().sim_speed_x_mean - 2.0).abs() < 1e-12);
    }

    #[test]
    fn frame_rate_percentile_and_the_slowest_frame_after_start_up() {
        let mut s = FrameStats::default();
        // Two 500-ms start-up intervals (before 1 s: not in the maximum), then 100 frames
        // from 1 s, 20 ms apart but for one 120-ms stall: of the 101 intervals sorted, the
        // 95th-percentile one (index 95) is 20 ms → fps_p5 = 50.
        s.frame(1.0, 400.0, 0.0);
        s.frame(1.0, 300.0, 0.5);
        let mut t = 1.0;
        for i in 0..100 {
            s.frame(1.0, if i == 50 { 90.0 } else { 2.0 }, t);
            t += if i == 50 { 0.12 } else { 0.02 };
        }
        let a = s.session();
        assert!((a.interval_ms_max_after_1s - 120.0).abs() < 1e-9, "{a:?}");
        assert!((a.fps_p5 - 50.0).abs() < 1e-9, "{a:?}");
        // The stall's frame took 90 ms of UI wall time; the start-up ones are excluded.
        assert_eq!(a.ui_wall_ms_max_after_1s, 90.0, "{a:?}");
        // (frames − 1) / span: 101 intervals from 0 s to the last frame (t − 0.02).
        let span = t - 0.02;
        assert!((a.fps_mean - 101.0 / span).abs() < 1e-9, "{a:?}");
    }

    #[test]
    fn thread_clock_counts_this_threads_work() {
        let Some(t0) = thread_cpu_s() else { return };
        // Busy for ≥ 20 ms of wall time: the thread clock advances by most of it.
        let start = std::time::Instant::now();
        let mut x = 0u64;
        while start.elapsed().as_secs_f64() < 0.02 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
        }
        std::hint::black_box(x);
        let used = thread_cpu_s().unwrap() - t0;
        // ≥ 5 ms even if the machine's other threads took most of the core; ≤ the wall time.
        assert!(
            used > 0.005 && used <= start.elapsed().as_secs_f64() + 1e-3,
            "{used} s"
        );
    }
}
