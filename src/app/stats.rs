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

/// CPU time of the UI code per frame, and the simulation's pace.
#[derive(Debug, Clone, Default)]
pub struct FrameStats {
    recent_ms: VecDeque<f64>,
    all_ms: Vec<f64>,
    /// Simulated seconds per wall second, smoothed.
    pub sim_speed_x: f64,
    speed_samples: Vec<f64>,
}

/// A summary, for the overlay and the JSON report.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Summary {
    pub frames: usize,
    pub cpu_ms_mean: f64,
    pub cpu_ms_p95: f64,
    pub cpu_ms_max: f64,
    /// Mean simulation speed while it ran, × real time.
    pub sim_speed_x_mean: f64,
}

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
    /// Records one frame's UI CPU time, ms.
    pub fn frame(&mut self, cpu_ms: f64) {
        if !cpu_ms.is_finite() {
            return;
        }
        if self.recent_ms.len() == ROLLING {
            self.recent_ms.pop_front();
        }
        self.recent_ms.push_back(cpu_ms);
        // An hour at 60 fps is 216 000 f64s (1.7 MB): bounded enough.
        if self.all_ms.len() < 216_000 {
            self.all_ms.push(cpu_ms);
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
        let ms: Vec<f64> = self.recent_ms.iter().copied().collect();
        self.make(&ms)
    }

    /// The whole session.
    pub fn session(&self) -> Summary {
        self.make(&self.all_ms)
    }

    fn make(&self, ms: &[f64]) -> Summary {
        let (mean, p95, max) = summary(ms);
        let n = self.speed_samples.len();
        Summary {
            frames: ms.len(),
            cpu_ms_mean: mean,
            cpu_ms_p95: p95,
            cpu_ms_max: max,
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
            s.frame(f64::from(i));
        }
        let all = s.session();
        assert_eq!(all.frames, 300);
        assert!((all.cpu_ms_mean - 150.5).abs() < 1e-9);
        // Nearest-rank 95th percentile of 1..=300: index round(299 × 0.95) = 284 → 285.
        assert_eq!(all.cpu_ms_p95, 285.0);
        assert_eq!(all.cpu_ms_max, 300.0);
        // The rolling window holds the last 240 frames: 61..=300.
        assert!((s.rolling().cpu_ms_mean - 180.5).abs() < 1e-9);
        s.speed(3.0);
        s.speed(0.0);
        s.speed(1.0);
        assert!((s.session().sim_speed_x_mean - 2.0).abs() < 1e-12);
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
