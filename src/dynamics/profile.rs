//! Set-speed profiles: C(t) of Eqs. 15–16 as a piecewise-linear function of time.
//!
//! A profile is a list of (time, speed) points with strictly increasing times; the speed
//! is interpolated linearly between them, held at the first point's value before it and
//! at the last point's value after it. The drive torque of Eq. 15 and the load of Eq. 16
//! follow the instantaneous set speed: T_d(t) = c C(t), T_s(t) = −(T_d(t)/ratio)
//! (θ̇_c/Ω(t))² once the carrier has first reached Ω(t) = 2π C(t)/60. A constant speed is
//! the one-point profile.

use serde::Serialize;

/// The paper's run-up for the Campbell diagram: 77 → 317 rpm over 20 s (the range of its
/// Table 3 speeds).
pub const PAPER_RUN_UP: &str = "0:77,20:317";

/// A piecewise-linear set speed, rpm against s.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedProfile {
    /// (t_s, rpm), times strictly increasing, speeds in (0, 100000].
    points: Vec<(f64, f64)>,
}

/// A profile that cannot be used; the message names the bad point and the rule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid value `{text}` for --speed-profile: {reason}")]
pub struct ProfileError {
    /// The profile as given.
    pub text: String,
    /// What is wrong with it.
    pub reason: String,
}

impl SpeedProfile {
    /// The constant set speed `rpm`.
    pub fn constant(rpm: f64) -> Self {
        Self {
            points: vec![(0.0, rpm)],
        }
    }

    /// Parses `T0:RPM0,T1:RPM1,...` (seconds, rpm).
    pub fn parse(text: &str) -> Result<Self, ProfileError> {
        let fail = |reason: String| ProfileError {
            text: text.to_string(),
            reason,
        };
        let mut points = Vec::new();
        for item in text.split(',') {
            let (t, c) = item
                .trim()
                .split_once(':')
                .ok_or_else(|| fail(format!("`{item}` is not TIME_S:RPM (e.g. 0:77,20:317)")))?;
            let num = |s: &str, what: &str| {
                s.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| fail(format!("{what} `{s}` in `{item}` is not a finite number")))
            };
            points.push((num(t, "time")?, num(c, "speed")?));
        }
        Self::from_points(points).map_err(fail)
    }

    /// A profile from points; the error says which rule a point breaks.
    pub fn from_points(points: Vec<(f64, f64)>) -> Result<Self, String> {
        if points.is_empty() {
            return Err("give at least one TIME_S:RPM point".into());
        }
        for (i, &(t, c)) in points.iter().enumerate() {
            if !(t.is_finite() && t >= 0.0) {
                return Err(format!("point {} has time {t} s; allowed >= 0", i + 1));
            }
            if !(c.is_finite() && c > 0.0 && c <= 100_000.0) {
                return Err(format!(
                    "point {} has speed {c} rpm; allowed (0, 100000] rpm",
                    i + 1
                ));
            }
            if i > 0 && t <= points[i - 1].0 {
                return Err(format!(
                    "times must increase: point {} at {t} s does not come after {} s",
                    i + 1,
                    points[i - 1].0
                ));
            }
        }
        Ok(Self { points })
    }

    /// Whether the speed never changes.
    pub fn is_constant(&self) -> bool {
        self.points.iter().all(|p| p.1 == self.points[0].1)
    }

    /// The points (t_s, rpm).
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// The set speed at `t_s`, rpm.
    pub fn rpm_at(&self, t_s: f64) -> f64 {
        let p = &self.points;
        let i = p.partition_point(|q| q.0 <= t_s);
        if i == 0 {
            p[0].1
        } else if i == p.len() {
            p[i - 1].1
        } else {
            let (t0, c0) = p[i - 1];
            let (t1, c1) = p[i];
            c0 + (c1 - c0) * (t_s - t0) / (t1 - t0)
        }
    }

    /// The speed held after the last point, rpm.
    pub fn final_rpm(&self) -> f64 {
        self.points[self.points.len() - 1].1
    }

    /// The lowest and highest set speed, rpm.
    pub fn range_rpm(&self) -> (f64, f64) {
        self.points
            .iter()
            .fold((f64::INFINITY, 0.0), |(lo, hi), p| {
                (lo.min(p.1), hi.max(p.1))
            })
    }

    /// `T0:RPM0,...` as parsed.
    pub fn text(&self) -> String {
        self.points
            .iter()
            .map(|(t, c)| format!("{t}:{c}"))
            .collect::<Vec<_>>()
            .join(",")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds() {
        let p = SpeedProfile::parse(PAPER_RUN_UP).unwrap();
        assert_eq!(p.rpm_at(0.0), 77.0);
        assert!((p.rpm_at(10.0) - 197.0).abs() < 1e-12);
        assert_eq!(p.rpm_at(25.0), 317.0);
        assert_eq!(p.range_rpm(), (77.0, 317.0));
        assert!(!p.is_constant() && SpeedProfile::constant(237.0).is_constant());
        let q = SpeedProfile::parse("1:100, 2:200").unwrap();
        assert_eq!(q.rpm_at(0.5), 100.0);
        assert_eq!(SpeedProfile::parse(&q.text()).unwrap(), q);
    }

    #[test]
    fn bad_profiles_say_why() {
        for (text, needle) in [
            ("0:77,0:100", "times must increase"),
            ("0:77,5:60,4:80", "times must increase"),
            ("0:0", "allowed (0, 100000]"),
            ("0:-5", "allowed (0, 100000]"),
            ("-1:77", "allowed >= 0"),
            ("0:77,x", "TIME_S:RPM"),
            ("0:fast", "not a finite number"),
        ] {
            let e = SpeedProfile::parse(text).unwrap_err().to_string();
            assert!(e.contains(needle) && e.contains(text), "{text}: {e}");
        }
    }
}
