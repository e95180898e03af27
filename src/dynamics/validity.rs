//! The validity verdict of a run (issue 11): computed while the run streams, from the
//! samples and the kernel's per-mesh contact-loss counters, at the cost of a few
//! additions per sample.
//!
//! What is judged, over the analysed window (from `analyze_from_s`, and never before the
//! load came on at t₀):
//! - **contact loss** per mesh: the share of the window's sensor samples (one state every
//!   25 steps at 40 kHz and 1 µs: an unbiased sample of the steps, at no cost to the step)
//!   in which a mesh that the stiffness function puts in contact (k > 0) has a negative
//!   compression along its line of action. With the `linear` contact law those are steps where the teeth *pull*:
//!   more than [`CONTACT_LOSS_WARNING`] is a warning. With `separation`/`backlash` the
//!   model handles it and the fraction is reported only.
//! - **carrier speed**: its mean against the set speed C (`speed_ratio`), its largest
//!   deviation from that mean as a fraction of C (`speed_deviation_max`), and whether it
//!   turns backwards (`reverses`). A deviation over [`SPEED_DEVIATION_INVALID`], a ratio
//!   off 1 by more than [`SPEED_RATIO_INVALID`] or a reversing carrier is `invalid`;
//!   over [`SPEED_DEVIATION_WARNING`] / [`SPEED_RATIO_WARNING`] a warning.
//! - **growth**: the sensor RMS of the run's last quarter over its second quarter, judged
//!   when the second quarter starts after t₀: over [`GROWTH_INVALID`] is `invalid` (the
//!   response is still growing: an instability), over [`GROWTH_WARNING`] a warning.
//! - a window that starts before t₀, or a carrier that never reached the set speed, is a
//!   warning: the numbers are of the start-up, not of the steady state.

use serde::Serialize;

use super::stepper::Sample;
use crate::gearset::ContactModel;

/// Contact loss above which a `linear` run is a warning (share of the analysed samples).
pub const CONTACT_LOSS_WARNING: f64 = 0.01;
/// Speed deviation (fraction of the set speed) above which a run is a warning.
pub const SPEED_DEVIATION_WARNING: f64 = 0.05;
/// Speed deviation (fraction of the set speed) above which a run is invalid.
pub const SPEED_DEVIATION_INVALID: f64 = 0.10;
/// |mean/set − 1| above which a run is a warning.
pub const SPEED_RATIO_WARNING: f64 = 0.05;
/// |mean/set − 1| above which a run is invalid.
pub const SPEED_RATIO_INVALID: f64 = 0.10;
/// RMS growth (last quarter / second quarter) above which a run is a warning.
pub const GROWTH_WARNING: f64 = 1.5;
/// RMS growth above which a run is invalid.
pub const GROWTH_INVALID: f64 = 3.0;

/// The three verdicts, in rising order of severity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Inside the model's assumptions.
    Valid,
    /// Usable with care: a reason is named.
    Warning,
    /// Outside the model: not a result.
    Invalid,
}

impl Verdict {
    /// `valid`, `warning` or `invalid`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Valid => "valid",
            Self::Warning => "warning",
            Self::Invalid => "invalid",
        }
    }
}

/// The verdict and the numbers behind it (JSON keys as issue 11 names them; NaN values
/// serialise as `null`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Validity {
    /// The verdict.
    pub verdict: Verdict,
    /// Why the run is not `valid`, in words (empty when it is).
    pub reasons: Vec<String>,
    /// Mean carrier speed over the judged window, rpm (NaN if the window is empty).
    pub carrier_rpm_mean: f64,
    /// carrier_rpm_mean / set speed.
    pub speed_ratio: f64,
    /// Largest |speed − mean| over the judged window, as a fraction of the set speed.
    pub speed_deviation_max: f64,
    /// Whether the carrier turned backwards in the judged window.
    pub reverses: bool,
    /// Sensor RMS of the last quarter of the run over the second quarter (NaN when the
    /// run is too short to have both).
    pub growth: f64,
    /// Per mesh (sun–planet 1..N, ring–planet 1..N, the CSV's order): share of the
    /// judged steps with the teeth apart.
    pub contact_loss_fraction: Vec<f64>,
    /// The largest of `contact_loss_fraction`.
    pub contact_loss_max: f64,
    /// The contact law of the run.
    pub contact: &'static str,
    /// The judged window, s.
    pub window_s: [f64; 2],
    /// Whether the judged window has begun (load on and past its start): before, the
    /// verdict only says the run is still starting up.
    pub judged: bool,
}

impl Validity {
    /// The one-line summary printed after a run.
    pub fn summary(&self) -> String {
        // A run that never settled has no mean speed to report (NaN): said in words.
        let carrier = if self.carrier_rpm_mean.is_finite() {
            format!(
                "carrier {:.2} rpm = {:.4} x set, deviation {:.2} %",
                self.carrier_rpm_mean,
                self.speed_ratio,
                100.0 * self.speed_deviation_max
            )
        } else {
            "carrier not settled".to_string()
        };
        let mut s = format!(
            "validity: {} ({carrier}, growth {}, contact loss max {:.3} % [{}])",
            self.verdict.name(),
            if self.growth.is_finite() {
                format!("{:.2}", self.growth)
            } else {
                "n/a".into()
            },
            100.0 * self.contact_loss_max,
            self.contact,
        );
        for r in &self.reasons {
            s.push_str("\n  - ");
            s.push_str(r);
        }
        s
    }

    /// Adds a reason for a warning: a `valid` run becomes `warning`, an `invalid` one
    /// stays `invalid` (e.g. a convergence check that failed).
    pub fn add_warning(&mut self, reason: String) {
        if self.verdict == Verdict::Valid {
            self.verdict = Verdict::Warning;
        }
        self.reasons.push(reason);
    }
}

/// The signal's energy in blocks of samples, merged pairwise when they pass
/// [`MAX_BLOCKS`], so memory stays bounded however long the run.
#[derive(Debug, Clone)]
struct EnergyBlocks {
    /// (sum of squares, samples) per block.
    blocks: Vec<(f64, u64)>,
    block_len: u64,
}

const MAX_BLOCKS: usize = 1024;

impl EnergyBlocks {
    fn push(&mut self, x: f64) {
        match self.blocks.last_mut() {
            Some((e, n)) if *n < self.block_len => {
                *e += x * x;
                *n += 1;
            }
            _ => {
                if self.blocks.len() == MAX_BLOCKS {
                    self.blocks = self
                        .blocks
                        .chunks(2)
                        .map(|c| c.iter().fold((0.0, 0), |a, b| (a.0 + b.0, a.1 + b.1)))
                        .collect();
                    self.block_len *= 2;
                    return self.push(x);
                }
                self.blocks.push((x * x, 1));
            }
        }
    }

    /// RMS of the blocks that start in [lo, hi) of the sample count (fractions of it).
    fn rms(&self, lo: f64, hi: f64) -> f64 {
        let total: u64 = self.blocks.iter().map(|b| b.1).sum();
        let (mut e, mut n, mut start) = (0.0, 0u64, 0u64);
        for &(be, bn) in &self.blocks {
            let f = start as f64 / total as f64;
            if f >= lo && f < hi {
                e += be;
                n += bn;
            }
            start += bn;
        }
        if n == 0 {
            f64::NAN
        } else {
            (e / n as f64).sqrt()
        }
    }
}

/// Streams a run's samples into the numbers of its [`Validity`].
#[derive(Debug, Clone)]
pub struct ValidityMonitor {
    set_rpm: f64,
    analyze_from_s: f64,
    contact: ContactModel,
    /// Contact-loss counters and step count when the judged window opened.
    window_start: Option<(Vec<u64>, u64, f64)>,
    profiled: bool,
    n: u64,
    rpm_sum: f64,
    rpm_min: f64,
    rpm_max: f64,
    energy: EnergyBlocks,
    last_time_s: f64,
}

impl ValidityMonitor {
    /// A monitor for a run at `set_rpm` judged from `analyze_from_s` on.
    /// With `profiled`, the observed speeds are relative to a set-speed profile (scaled
    /// to its final speed `set_rpm`), and the messages say so.
    pub fn new(set_rpm: f64, analyze_from_s: f64, contact: ContactModel, profiled: bool) -> Self {
        Self {
            set_rpm,
            profiled,
            analyze_from_s,
            contact,
            window_start: None,
            n: 0,
            rpm_sum: 0.0,
            rpm_min: f64::INFINITY,
            rpm_max: f64::NEG_INFINITY,
            energy: EnergyBlocks {
                blocks: Vec::new(),
                block_len: 64,
            },
            last_time_s: 0.0,
        }
    }

    /// Starts over, judging from `analyze_from_s` on (same set speed and contact law).
    pub fn restart_from(&mut self, analyze_from_s: f64) {
        *self = Self::new(self.set_rpm, analyze_from_s, self.contact, self.profiled);
    }

    /// Takes one sample; `lost` (per mesh) and `counted` are the kernel's contact-loss
    /// counters after it and `load_on` whether t₀ has passed.
    pub fn observe(&mut self, s: &Sample, lost: &[u64], counted: u64, load_on: bool) {
        self.energy.push(s.signal_m_per_s2);
        self.last_time_s = s.time_s;
        if !(load_on && s.is_after(self.analyze_from_s)) {
            return;
        }
        if self.window_start.is_none() {
            self.window_start = Some((lost.to_vec(), counted, s.time_s));
        }
        let rpm = s.carrier_speed_rpm;
        self.n += 1;
        self.rpm_sum += rpm;
        self.rpm_min = self.rpm_min.min(rpm);
        self.rpm_max = self.rpm_max.max(rpm);
    }

    /// The verdict so far; `lost`, `counted` and `t0` are the kernel's now.
    pub fn validity(&self, lost: &[u64], counted: u64, t0: Option<f64>) -> Validity {
        let mut invalid = Vec::new();
        let mut warnings = Vec::new();
        let set = self.set_rpm;
        let (fractions, from_s) = match &self.window_start {
            Some((start, counted0, t)) => {
                let n = counted.saturating_sub(*counted0).max(1) as f64;
                let f = lost
                    .iter()
                    .zip(start)
                    .map(|(now, then)| now.saturating_sub(*then) as f64 / n)
                    .collect();
                (f, *t)
            }
            None => (vec![0.0; lost.len()], f64::NAN),
        };
        let loss_max = fractions.iter().copied().fold(0.0, f64::max);
        let (mean, dev) = if self.n > 0 {
            let mean = self.rpm_sum / self.n as f64;
            let dev = (self.rpm_max - mean).max(mean - self.rpm_min) / set;
            (mean, dev)
        } else {
            (f64::NAN, f64::NAN)
        };
        let ratio = mean / set;
        let reverses = self.n > 0 && self.rpm_min < 0.0;
        match t0 {
            None => warnings.push(format!(
                "the carrier never reached the set speed {set} rpm (the run, {:.3} s, is \
                 start-up only): speed and contact checks not applied",
                self.last_time_s
            )),
            Some(t0) if t0 > self.analyze_from_s => warnings.push(format!(
                "the analysed window starts at {:.3} s, before the load came on at t0 = \
                 {t0:.4} s: judged from t0 on, and the statistics include the start-up",
                self.analyze_from_s
            )),
            Some(_) => {}
        }
        if self.n > 0 {
            if reverses {
                invalid.push(format!(
                    "the carrier reverses: its speed swings between {:.1} and {:.1} rpm \
                     (set {set} rpm)",
                    self.rpm_min, self.rpm_max
                ));
            }
            let relative = if self.profiled {
                " (speeds relative to the set-speed profile, scaled to its final speed)"
            } else {
                ""
            };
            let swing = format!(
                "the carrier speed swings by up to {:.1} % of the set speed ({:.1} to {:.1} \
                 rpm around a mean of {mean:.1} rpm{relative})",
                100.0 * dev,
                self.rpm_min,
                self.rpm_max
            );
            grade(
                dev,
                [SPEED_DEVIATION_WARNING, SPEED_DEVIATION_INVALID],
                [&mut warnings, &mut invalid],
                |t, _| format!("{swing}; more than {:.0} %", 100.0 * t),
            );
            let slip = format!(
                "the mean carrier speed {mean:.2} rpm is {:.4} x the set {set} rpm{relative}",
                ratio
            );
            grade(
                (ratio - 1.0).abs(),
                [SPEED_RATIO_WARNING, SPEED_RATIO_INVALID],
                [&mut warnings, &mut invalid],
                |t, _| format!("{slip}; off by more than {:.0} %", 100.0 * t),
            );
            if self.contact == ContactModel::Linear && loss_max > CONTACT_LOSS_WARNING {
                let worst = fractions
                    .iter()
                    .position(|&f| f == loss_max)
                    .unwrap_or_default();
                warnings.push(format!(
                    "teeth pull: a linear mesh spring is in tension in {:.2} % of the \
                     analysed samples (mesh {}), more than {:.0} %; try --contact separation",
                    100.0 * loss_max,
                    mesh_name(worst, fractions.len()),
                    100.0 * CONTACT_LOSS_WARNING
                ));
            }
        }
        let growth = self.energy.rms(0.75, 1.01) / self.energy.rms(0.25, 0.5);
        let quarter2_s = 0.25 * self.last_time_s;
        if self.profiled {
            // A run-up's response grows with its speed: growth says nothing of stability.
            warnings.push(
                "the growth check is not applied: the set speed follows a profile (use                  `gearscope stability` for the stability at each speed)"
                    .into(),
            );
        } else if t0.is_some_and(|t0| t0 <= quarter2_s) {
            let grow = format!(
                "the sensor RMS of the run's last quarter is {growth:.2} x that of its \
                 second quarter"
            );
            grade(
                growth,
                [GROWTH_WARNING, GROWTH_INVALID],
                [&mut warnings, &mut invalid],
                |t, is_invalid| {
                    if is_invalid {
                        format!("{grow}: still growing (more than {t}x), an instability")
                    } else {
                        format!("{grow}: more than {t}x")
                    }
                },
            );
        }
        let verdict = if !invalid.is_empty() {
            Verdict::Invalid
        } else if !warnings.is_empty() {
            Verdict::Warning
        } else {
            Verdict::Valid
        };
        invalid.extend(warnings);
        Validity {
            verdict,
            reasons: invalid,
            carrier_rpm_mean: mean,
            speed_ratio: ratio,
            speed_deviation_max: dev,
            reverses,
            growth,
            contact_loss_fraction: fractions,
            contact_loss_max: loss_max,
            contact: self.contact.name(),
            window_s: [from_s, self.last_time_s],
            judged: self.n > 0,
        }
    }
}

/// Files the reason `why(threshold, is_invalid)` under `lists[1]` (invalid) when `x`
/// passes `limits[1]` or is not finite, else under `lists[0]` (warnings) when it passes
/// `limits[0]`.
fn grade(
    x: f64,
    limits: [f64; 2],
    lists: [&mut Vec<String>; 2],
    why: impl Fn(f64, bool) -> String,
) {
    let [warnings, invalid] = lists;
    if !x.is_finite() || x > limits[1] {
        invalid.push(why(limits[1], true));
    } else if x > limits[0] {
        warnings.push(why(limits[0], false));
    }
}

/// `sun-planet 2`, `ring-planet 1`: mesh `j` of `meshes` (sun meshes first).
fn mesh_name(j: usize, meshes: usize) -> String {
    let n = (meshes / 2).max(1);
    if j < n {
        format!("sun-planet {}", j + 1)
    } else {
        format!("ring-planet {}", j - n + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, signal: f64, rpm: f64) -> Sample {
        Sample::new(t, signal, rpm, 0.0, &[1.0; 6])
    }

    #[test]
    fn a_steady_run_is_valid_and_a_swinging_one_invalid() {
        let mut steady = ValidityMonitor::new(100.0, 0.1, ContactModel::Linear, false);
        let mut swing = ValidityMonitor::new(100.0, 0.1, ContactModel::Linear, false);
        for i in 0..4000u64 {
            let t = i as f64 * 1e-3;
            let wobble = (t * 50.0).sin();
            steady.observe(&sample(t, wobble, 99.0 + 0.5 * wobble), &[0; 6], i, true);
            swing.observe(
                &sample(t, wobble, 86.0 + 300.0 * wobble),
                &[i / 2; 6],
                i,
                true,
            );
        }
        let v = steady.validity(&[0; 6], 4000, Some(0.05));
        assert_eq!(v.verdict, Verdict::Valid, "{:?}", v.reasons);
        // Mean 99 rpm (to the sine's leftover over whole periods), deviation 0.5 % of set.
        assert!((v.speed_ratio - 0.99).abs() < 1e-3, "{}", v.speed_ratio);
        assert!((v.speed_deviation_max - 0.005).abs() < 1e-3);
        // A steady sine: equal RMS in every quarter (4 periods of 0.126 s per quarter).
        assert!((v.growth - 1.0).abs() < 0.02, "{}", v.growth);
        let v = swing.validity(&[2000; 6], 4000, Some(0.05));
        assert_eq!(v.verdict, Verdict::Invalid);
        assert!(v.reverses);
        assert!(
            v.reasons.iter().any(|r| r.contains("swings")),
            "{:?}",
            v.reasons
        );
        // Half of the states counted after the window opened (at the 101st) lost contact.
        assert!(
            (v.contact_loss_max - 0.5).abs() < 0.02,
            "{}",
            v.contact_loss_max
        );
        assert!(v.reasons.iter().any(|r| r.contains("teeth pull")));
    }

    #[test]
    fn growth_and_start_up_are_judged() {
        let mut m = ValidityMonitor::new(100.0, 0.0, ContactModel::Separation, false);
        for i in 0..4000u64 {
            let t = i as f64 * 1e-3;
            // Amplitude doubles every second: last quarter / second quarter ≈ 2^2 = 4.
            let x = (t * 300.0).sin() * 2f64.powf(t);
            m.observe(&sample(t, x, 100.0), &[i; 6], i, true);
        }
        let v = m.validity(&[4000; 6], 4000, Some(0.0));
        assert!((v.growth - 4.0).abs() < 0.3, "{}", v.growth);
        assert_eq!(v.verdict, Verdict::Invalid);
        // Separation: contact loss is the model's, reported but not a reason.
        assert!(v.contact_loss_max > 0.9);
        assert!(!v.reasons.iter().any(|r| r.contains("pull")));
        let v = m.validity(&[4000; 6], 4000, None);
        assert!(v.reasons.iter().any(|r| r.contains("never reached")));
    }

    #[test]
    fn energy_blocks_stay_bounded() {
        let mut e = EnergyBlocks {
            blocks: Vec::new(),
            block_len: 1,
        };
        for i in 0..100_000 {
            e.push(if i < 50_000 { 1.0 } else { 2.0 });
        }
        assert!(e.blocks.len() <= MAX_BLOCKS);
        // Blocks of 128 samples: the one that straddles the half mixes 80 ones with 48
        // twos, so each half is off by at most 48 samples' worth (< 0.3 %).
        assert_eq!(e.block_len, 128);
        assert!((e.rms(0.0, 0.5) - 1.0).abs() < 3e-3, "{}", e.rms(0.0, 0.5));
        assert!((e.rms(0.5, 1.01) - 2.0).abs() < 3e-3);
    }
}
