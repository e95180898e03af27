//! Why a run that ended in NaN/Inf ended (issue 42): the gear set ran away (physics: every
//! mesh open and the carrier far from its set speed), the motion grew without bound with
//! the teeth in contact (physics: an instability), or neither (numerics: the step). The
//! watch looks at the sensor samples the run already makes, so the step pays nothing.

/// A sample within this long before the divergence counts as its lead-up, s.
pub const RECENT_S: f64 = 0.2;

/// A carrier more than this many times its set speed away from it has left the
/// operating point: |θ̇_c − C(t)| > `FAR` · max(C(t), C_final), the larger of the set
/// speed then and the run's final one (a run-up from rest is not far at its start).
pub const FAR: f64 = 1.0;

/// Why the run diverged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Divergence {
    /// Before the first sample: the parameters overflow at once.
    AtOnce,
    /// Physics: within [`RECENT_S`] before it, every mesh was open (the contact law
    /// parted all teeth) with the carrier more than [`FAR`] × its set speed away from it.
    RanAway {
        /// The last such sample, s.
        at_s: f64,
        /// The carrier speed there, rpm.
        carrier_rpm: f64,
        /// The set speed there, rpm.
        set_rpm: f64,
    },
    /// Physics: the carrier was that far from its set speed with teeth in contact (the
    /// motion grew: an instability, see `gearscope stability`).
    Grew {
        /// The last finite sample, s.
        at_s: f64,
        /// The carrier speed there, rpm.
        carrier_rpm: f64,
        /// The set speed there, rpm.
        set_rpm: f64,
    },
    /// Likely numerics: until the last finite sample the carrier stayed near its set speed
    /// and no run-away was seen; the step size is the suspect (not a proof: the samples
    /// only rule out the two physical causes this watch knows).
    Step {
        /// The last finite sample, s.
        at_s: f64,
        /// The carrier speed there, rpm.
        carrier_rpm: f64,
    },
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::AtOnce => write!(
                f,
                "before the first sample: the parameters overflow at once (physics, not the step)"
            ),
            Self::RanAway {
                at_s,
                carrier_rpm,
                set_rpm,
            } => write!(
                f,
                "the gear set ran away (physics, not the step): every mesh was open at t = {at_s:.4} s with the carrier at {carrier_rpm:.0} rpm against a set speed of {set_rpm:.0} rpm"
            ),
            Self::Grew {
                at_s,
                carrier_rpm,
                set_rpm,
            } => write!(
                f,
                "the motion grew without bound with the teeth in contact (physics, not the step: an instability, see gearscope stability): the carrier at {carrier_rpm:.0} rpm against a set speed of {set_rpm:.0} rpm at t = {at_s:.4} s"
            ),
            Self::Step { at_s, carrier_rpm } => write!(
                f,
                "likely numerics (the step size): the samples showed no run-away and no growth; until t = {at_s:.4} s the carrier ran at {carrier_rpm:.0} rpm, near its set speed; a smaller --dt may keep the run finite"
            ),
        }
    }
}

/// What the run's samples showed, for [`Divergence`].
#[derive(Debug, Clone, Copy)]
pub struct DivergenceWatch {
    /// The run's final set speed, rpm.
    final_rpm: f64,
    /// (time s, carrier rpm) of the last finite sample.
    last: Option<(f64, f64)>,
    /// (time s, carrier rpm, set rpm) of the last sample with every mesh open and the
    /// carrier far from its set speed.
    ran_away: Option<(f64, f64, f64)>,
}

impl DivergenceWatch {
    /// A watch of a run whose set speed ends at `final_rpm`.
    pub fn new(final_rpm: f64) -> Self {
        Self {
            final_rpm,
            last: None,
            ran_away: None,
        }
    }

    /// Notes a finite sample: its time, carrier speed, whether every mesh was open in its
    /// step, and the set speed then (asked only where every mesh was open: each sample
    /// pays two stores and the test, ≈ 0.1 instructions a step).
    #[inline]
    pub fn observe(
        &mut self,
        time_s: f64,
        carrier_rpm: f64,
        all_open: bool,
        set_rpm: impl Fn(f64) -> f64,
    ) {
        self.last = Some((time_s, carrier_rpm));
        if all_open {
            let set = set_rpm(time_s);
            if self.far(carrier_rpm, set) {
                self.ran_away = Some((time_s, carrier_rpm, set));
            }
        }
    }

    /// Why a run that diverged at `time_s` did; `set_rpm` the set speed at a time.
    pub fn cause(&self, time_s: f64, set_rpm: impl Fn(f64) -> f64) -> Divergence {
        let Some((at_s, carrier_rpm)) = self.last else {
            return Divergence::AtOnce;
        };
        let set_rpm = set_rpm(at_s);
        match self.ran_away {
            Some((at_s, carrier_rpm, set_rpm)) if time_s - at_s <= RECENT_S => {
                Divergence::RanAway {
                    at_s,
                    carrier_rpm,
                    set_rpm,
                }
            }
            _ if self.far(carrier_rpm, set_rpm) => Divergence::Grew {
                at_s,
                carrier_rpm,
                set_rpm,
            },
            _ => Divergence::Step { at_s, carrier_rpm },
        }
    }

    /// The carrier more than [`FAR`] × the set speed away from it.
    fn far(&self, carrier_rpm: f64, set_rpm: f64) -> bool {
        (carrier_rpm - set_rpm).abs() > FAR * set_rpm.abs().max(self.final_rpm.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lead_up_names_the_cause() {
        let set = |_| 237.0;
        let mut w = DivergenceWatch::new(237.0);
        assert_eq!(w.cause(0.0, set), Divergence::AtOnce);
        // Near the set speed, teeth in contact: the step.
        w.observe(0.5, 236.0, false, set);
        assert!(matches!(w.cause(0.5001, set), Divergence::Step { .. }));
        // Every mesh open but the carrier near its speed: not a run-away (rattle).
        w.observe(0.6, 300.0, true, set);
        assert!(matches!(w.cause(0.6001, set), Divergence::Step { .. }));
        // Every mesh open, the carrier at −4000 rpm: a run-away, for 0.2 s after it.
        w.observe(0.7, -4000.0, true, set);
        w.observe(0.8, 200.0, false, set);
        let c = w.cause(0.85, set);
        assert!(matches!(c, Divergence::RanAway { at_s: 0.7, .. }), "{c:?}");
        assert!(c.to_string().contains("-4000 rpm"), "{c}");
        assert!(matches!(w.cause(0.95, set), Divergence::Step { .. }));
        // Far from the set speed with teeth in contact: grew.
        w.observe(1.0, 900.0, false, set);
        assert!(matches!(w.cause(1.0001, set), Divergence::Grew { .. }));
        // A run-up from rest: at 0 rpm set, 100 rpm is not far from the final 237.
        let mut up = DivergenceWatch::new(237.0);
        up.observe(0.1, 100.0, true, |_| 0.0);
        assert!(matches!(up.cause(0.11, |_| 0.0), Divergence::Step { .. }));
    }
}
