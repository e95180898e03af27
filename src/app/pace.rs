//! Holding the simulation thread to a multiple of real time (`gearscope app --pace`). On
//! a machine without a GPU the stepper and the software rasteriser share the same cores:
//! a stepper running flat out at 2–3× real time leaves the rasteriser one core, so every
//! frame waits for it. Paced, the stepper sleeps between batches once it is ahead of
//! `limit × wall time`, and the rasteriser gets the rest.

use std::time::{Duration, Instant};

/// Falling behind the pace by more than this (a slow batch, a paused UI) starts the count
/// again instead of running flat out to catch up, s.
const CATCH_UP_S: f64 = 0.1;

/// The pace *auto* holds a run to on a CPU adapter, × real time.
pub const CPU_ADAPTER_PACE_X: f64 = 1.5;

/// Slowest and fastest pace the options take, × real time.
pub const PACE_RANGE_X: std::ops::RangeInclusive<f64> = 0.1..=1000.0;

/// `gearscope app --pace`: auto, off, or a multiple of real time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum PaceChoice {
    /// [`CPU_ADAPTER_PACE_X`] on a CPU adapter (the rasteriser needs the cores), none on
    /// a GPU.
    #[default]
    Auto,
    /// No pacing: the simulation runs as fast as it can.
    Off,
    /// At most this many × real time.
    Times(f64),
}

impl std::str::FromStr for PaceChoice {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "invalid pace `{s}`: expected auto, off or a multiple of real time in [{}, {}]",
                PACE_RANGE_X.start(),
                PACE_RANGE_X.end()
            )
        };
        match s.trim() {
            "auto" => Ok(Self::Auto),
            "off" => Ok(Self::Off),
            t => {
                let x: f64 = t.parse().map_err(|_| bad())?;
                if PACE_RANGE_X.contains(&x) {
                    Ok(Self::Times(x))
                } else {
                    Err(bad())
                }
            }
        }
    }
}

impl PaceChoice {
    /// The limit on an adapter that is (`cpu_adapter`) or is not a CPU rasteriser.
    pub fn limit_x(self, cpu_adapter: bool) -> Option<f64> {
        match self {
            Self::Auto => cpu_adapter.then_some(CPU_ADAPTER_PACE_X),
            Self::Off => None,
            Self::Times(x) => Some(x),
        }
    }
}

/// The pace of one run: its limit and where its count started.
#[derive(Debug, Clone, Default)]
pub struct Pace {
    /// Simulated seconds per wall second at most (None: as fast as it goes).
    limit_x: Option<f64>,
    /// Wall instant and simulated time the count starts from.
    origin: Option<(Instant, f64)>,
}

impl Pace {
    /// A pace of at most `limit_x` × real time (None: unlimited), clamped to
    /// [`PACE_RANGE_X`].
    pub fn new(limit_x: Option<f64>) -> Self {
        Self {
            limit_x: limit_x.map(|x| x.clamp(*PACE_RANGE_X.start(), *PACE_RANGE_X.end())),
            origin: None,
        }
    }

    /// Changes the limit; the count starts again.
    pub fn set(&mut self, limit_x: Option<f64>) {
        *self = Self::new(limit_x);
    }

    /// The count starts again (a run resumed or reset).
    pub fn restart(&mut self) {
        self.origin = None;
    }

    /// How long to wait at `now`, the simulation at `sim_s`, to stay within the limit.
    pub fn wait_at(&mut self, now: Instant, sim_s: f64) -> Duration {
        let Some(limit) = self.limit_x else {
            return Duration::ZERO;
        };
        let &mut (t0, s0) = self.origin.get_or_insert((now, sim_s));
        let ahead_s = (sim_s - s0) / limit - now.duration_since(t0).as_secs_f64();
        if ahead_s < -CATCH_UP_S {
            self.origin = Some((now, sim_s));
        }
        Duration::from_secs_f64(ahead_s.max(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At 1.5× real time, 0.3 s simulated in the first 0.1 s of wall time is 0.1 s ahead
    /// (0.3 / 1.5 − 0.1); behind by more than 0.1 s the count starts again, so nothing is
    /// owed; unlimited never waits.
    #[test]
    fn the_pace_waits_by_how_far_ahead_the_simulation_is() {
        let t0 = Instant::now();
        let at = |s: f64| t0 + Duration::from_secs_f64(s);
        let mut p = Pace::new(Some(1.5));
        assert_eq!(p.wait_at(at(0.0), 2.0), Duration::ZERO);
        let w = p.wait_at(at(0.1), 2.3).as_secs_f64();
        assert!((w - 0.1).abs() < 1e-9, "{w}");
        // 0.5 s later with only 0.15 s more simulated: 0.4 s behind, the count restarts.
        assert_eq!(p.wait_at(at(0.6), 2.45), Duration::ZERO);
        let w = p.wait_at(at(0.7), 2.75).as_secs_f64();
        assert!((w - 0.1).abs() < 1e-9, "{w}");
        let mut free = Pace::new(None);
        assert_eq!(free.wait_at(at(0.1), 100.0), Duration::ZERO);
    }

    #[test]
    fn auto_paces_only_a_cpu_adapter_and_bad_values_name_the_range() {
        assert_eq!(PaceChoice::Auto.limit_x(true), Some(CPU_ADAPTER_PACE_X));
        assert_eq!(PaceChoice::Auto.limit_x(false), None);
        assert_eq!("off".parse::<PaceChoice>().unwrap().limit_x(true), None);
        assert_eq!("2".parse(), Ok(PaceChoice::Times(2.0)));
        let e = "0".parse::<PaceChoice>().unwrap_err();
        assert!(e.contains("[0.1, 1000]"), "{e}");
        // A limit of 0 from elsewhere is clamped, not a thread that sleeps for ever.
        let mut p = Pace::new(Some(0.0));
        let t0 = Instant::now();
        p.wait_at(t0, 0.0);
        let w = p.wait_at(t0, 0.01).as_secs_f64();
        assert!((w - 0.1).abs() < 1e-9, "{w}");
    }
}
