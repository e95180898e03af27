//! The animation's clock: a playhead over the recorded history, advanced in slow motion
//! (1/1000 to 1× real time), paused, stepped by one mesh period, scrubbed, or following
//! the newest simulated instant.

/// Slowest and fastest playback, × real time.
pub const SLOWEST: f64 = 1e-3;
/// The fastest playback, × real time.
pub const FASTEST: f64 = 1.0;

/// Where the animation is and how it moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Playback {
    /// Shown instant, s of simulated time.
    pub time_s: f64,
    /// The animation moves by itself (at `speed` × real time).
    pub playing: bool,
    /// Stick to the newest simulated instant.
    pub live: bool,
    /// Simulated seconds per wall second while playing.
    pub speed: f64,
}

impl Default for Playback {
    fn default() -> Self {
        Self {
            time_s: 0.0,
            playing: true,
            live: true,
            speed: 0.01,
        }
    }
}

impl Playback {
    /// Moves on by `wall_dt_s` of wall time within the history [`t0`, `t1`] s.
    pub fn advance(&mut self, wall_dt_s: f64, (t0, t1): (f64, f64)) {
        if self.live {
            self.time_s = t1;
            return;
        }
        if self.playing {
            self.time_s += self.speed.clamp(SLOWEST, FASTEST) * wall_dt_s.max(0.0);
        }
        self.time_s = self.time_s.clamp(t0, t1);
    }

    /// One mesh period forwards (or backwards, with a negative count), paused.
    pub fn step(&mut self, mesh_period_s: f64, count: f64, (t0, t1): (f64, f64)) {
        self.playing = false;
        self.live = false;
        self.time_s = (self.time_s + count * mesh_period_s).clamp(t0, t1);
    }

    /// Jumps to `t` (a click in a time plot or the scrub bar), paused.
    pub fn seek(&mut self, t: f64, (t0, t1): (f64, f64)) {
        self.playing = false;
        self.live = false;
        self.time_s = t.clamp(t0, t1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slow_motion_steps_and_clamps() {
        let mut p = Playback {
            speed: 0.001,
            live: false,
            ..Playback::default()
        };
        // 1/1000 × 0.5 s of wall time = 0.5 ms of simulated time.
        p.advance(0.5, (0.0, 1.0));
        assert!((p.time_s - 5e-4).abs() < 1e-15);
        // One mesh period at 237 rpm (f_m = 96 × 237/60 = 379.2 Hz).
        let tm = 60.0 / (96.0 * 237.0);
        p.step(tm, 1.0, (0.0, 1.0));
        assert!(!p.playing && (p.time_s - (5e-4 + tm)).abs() < 1e-15);
        p.step(tm, -10.0, (0.0, 1.0));
        assert_eq!(p.time_s, 0.0);
        p.seek(7.0, (2.0, 3.0));
        assert_eq!(p.time_s, 3.0);
        p.live = true;
        p.advance(0.1, (2.0, 4.5));
        assert_eq!(p.time_s, 4.5);
    }
}
