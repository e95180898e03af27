//! A measured record opened beside the simulation (`gearscope app --input F`, or a file
//! dropped on the window): its samples, sample rate and carrier angle, and the windows
//! of it that the plots and the analysis thread take at the simulation's newest instant
//! (the record plays along with the simulated time until its end, then stays at its last
//! window).

use std::ops::Range;
use std::path::{Path, PathBuf};

use super::settings::Settings;
use crate::io::{AngleError, AngleSource, ReadError, Selection, read_signal};
use crate::signal::angle::CarrierAngle;

/// What to open and how to read it (the options `analyze` takes for the same file).
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredSpec {
    /// The WAV or CSV file.
    pub path: PathBuf,
    /// WAV channel or CSV column (default: as `analyze` picks).
    pub selection: Selection,
    /// Sample rate, Hz (default: the WAV header's or the CSV time column's).
    pub fs_hz: Option<f64>,
    /// Where the carrier angle comes from (tach, speed column, constant speed).
    pub angle: AngleSource,
}

impl MeasuredSpec {
    /// A dropped file: its own sample rate, and its own speed column when it has one
    /// (a simulated CSV), else the constant `fallback_rpm` (the simulation's set speed).
    pub fn dropped(path: PathBuf, fallback_rpm: f64) -> Self {
        Self {
            path,
            selection: Selection::default(),
            fs_hz: None,
            angle: AngleSource::FileSpeedOr(fallback_rpm),
        }
    }
}

/// Why a record could not be opened.
#[derive(Debug, thiserror::Error)]
pub enum MeasuredError {
    /// The file could not be read.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// The CSV (its path) has no time column and no `--fs` was given.
    #[error("`{0}` has no time column: give the sample rate with --fs")]
    NoRate(String),
    /// The `--fs` given is not a finite rate above 0 Hz.
    #[error("--fs {0}: allowed a finite rate above 0 Hz")]
    BadRate(f64),
    /// The carrier angle could not be formed.
    #[error("`{path}`: {source}")]
    Angle {
        /// The file.
        path: String,
        /// Why not.
        source: AngleError,
    },
    /// The carrier angle covers fewer than two samples.
    #[error("`{path}` ({from}): the carrier angle spans no two samples")]
    NoAngle {
        /// The file.
        path: String,
        /// Where the angle came from (a phrase).
        from: String,
    },
}

/// The opened record.
#[derive(Debug, Clone)]
pub struct Measured {
    /// File name and channel/column, for legends.
    pub name: String,
    /// The record's samples, m/s² (or the file's own unit).
    pub samples_m_per_s2: Vec<f64>,
    /// Its sample rate, Hz.
    pub fs_hz: f64,
    /// The carrier angle at each sample.
    pub angle: CarrierAngle,
    /// Where the carrier angle came from (a phrase).
    pub angle_from: String,
    typical_rpm: f64,
}

fn shown(path: &Path) -> String {
    path.display().to_string()
}

impl Measured {
    /// Reads the record and its carrier angle.
    pub fn open(spec: &MeasuredSpec) -> Result<Self, MeasuredError> {
        let signal = read_signal(&spec.path, &spec.selection)?;
        let fs_hz = match spec.fs_hz.or(signal.fs_hz) {
            Some(fs) if fs.is_finite() && fs > 0.0 => fs,
            Some(fs) => return Err(MeasuredError::BadRate(fs)),
            None => return Err(MeasuredError::NoRate(shown(&spec.path))),
        };
        let (angle, angle_from) = spec
            .angle
            .carrier_angle(&spec.path, &signal, fs_hz)
            .map_err(|source| MeasuredError::Angle {
                path: shown(&spec.path),
                source,
            })?;
        if !angle.has_valid_span() {
            return Err(MeasuredError::NoAngle {
                path: shown(&spec.path),
                from: angle_from,
            });
        }
        let file = spec
            .path
            .file_name()
            .map_or_else(|| shown(&spec.path), |f| f.to_string_lossy().into_owned());
        Ok(Self {
            name: format!("{file} ({})", signal.source),
            samples_m_per_s2: signal.samples,
            fs_hz,
            typical_rpm: median_rpm(&angle),
            angle,
            angle_from,
        })
    }

    /// Length of the record, s.
    pub fn duration_s(&self) -> f64 {
        self.samples_m_per_s2.len() as f64 / self.fs_hz
    }

    /// The record's typical carrier speed, rpm: the median of its speed over the span
    /// where the angle is known (a start-up from rest, as a simulated CSV has, or a
    /// short stop does not pull it down as it would a mean).
    pub fn typical_rpm(&self) -> f64 {
        self.typical_rpm
    }

    /// Sets `s` to run beside this record: at its typical carrier speed and, when `s`
    /// would run until paused, to stop at the record's end (so that the record stays
    /// beside the run in the time plots). True if that changed `s`.
    pub fn fit(&self, s: &mut Settings) -> bool {
        let before = (s.set_speed_rpm, s.duration_s);
        s.set_speed_rpm = self.typical_rpm;
        if s.duration_s == 0.0 {
            s.duration_s = self.duration_s();
        }
        (s.set_speed_rpm, s.duration_s) != before
    }

    /// Sample indices with t0 ≤ i/fs ≤ t1 (s), within the record.
    pub fn range(&self, t0_s: f64, t1_s: f64) -> Range<usize> {
        let n = self.samples_m_per_s2.len();
        let a = (t0_s * self.fs_hz).ceil().clamp(0.0, n as f64) as usize;
        let b = ((t1_s * self.fs_hz).floor() + 1.0).clamp(0.0, n as f64) as usize;
        a..b.max(a)
    }

    /// End (exclusive sample index) of the window shown at simulated time `t_s`: the
    /// record's own instant t_s, at most its end, at least one sample.
    fn end_at(&self, t_s: f64) -> usize {
        let n = self.samples_m_per_s2.len();
        ((t_s * self.fs_hz).round().max(1.0) as usize).min(n)
    }

    /// The newest `length_s` of the record at simulated time `t_s` (for the Hz spectra).
    pub fn window(&self, t_s: f64, length_s: f64) -> Vec<f64> {
        let end = self.end_at(t_s);
        let n = (length_s * self.fs_hz).round() as usize;
        self.samples_m_per_s2[end.saturating_sub(n)..end].to_vec()
    }

    /// The newest `revolutions` carrier revolutions of the record at simulated time `t_s`
    /// that have a known angle (fewer where the record is shorter), with their angle.
    pub fn last_revolutions(&self, t_s: f64, revolutions: f64) -> (Vec<f64>, CarrierAngle) {
        let [a, b] = self.angle.valid;
        let end = self.end_at(t_s).clamp(a + 1, b + 1);
        let target = self.angle.revs[end - 1] - revolutions;
        let start = a + self.angle.revs[a..end].partition_point(|&r| r < target);
        (
            self.samples_m_per_s2[start..end].to_vec(),
            self.angle.slice(start, end),
        )
    }
}

/// The median of the carrier speed over the angle's valid span, rpm.
fn median_rpm(angle: &CarrierAngle) -> f64 {
    let [a, b] = angle.valid;
    let mut rpm: Vec<f64> = (a..=b).map(|i| angle.speed_rev_s(i) * 60.0).collect();
    let mid = rpm.len() / 2;
    *rpm.select_nth_unstable_by(mid, f64::total_cmp).1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(seconds: f64, rpm: f64, fs: f64) -> Measured {
        let n = (seconds * fs) as usize;
        let angle = CarrierAngle::constant(rpm, n, fs).unwrap();
        Measured {
            name: "test".into(),
            samples_m_per_s2: (0..n).map(|i| i as f64).collect(),
            fs_hz: fs,
            typical_rpm: median_rpm(&angle),
            angle,
            angle_from: "constant".into(),
        }
    }

    /// A start-up from rest over the first 0.2 s, then 235 rpm for 4.8 s: the median is
    /// the plateau's speed, where the mean would read 1.9 % low.
    #[test]
    fn the_typical_speed_ignores_a_start_up() {
        let fs = 1000.0;
        let rpm: Vec<f64> = (0..5000)
            .map(|i| 235.0 * (f64::from(i) / 200.0).clamp(0.001, 1.0))
            .collect();
        let angle = CarrierAngle::from_speed_rpm(&rpm, fs).unwrap();
        assert!((median_rpm(&angle) - 235.0).abs() < 1e-9);
        assert!(angle.mean_rpm().unwrap() < 0.985 * 235.0);
    }

    /// Fitting sets the speed and, for a run without a stop time, the record's length;
    /// fitting again changes nothing; a stop time already set stays.
    #[test]
    fn settings_are_fitted_to_the_record_once() {
        let m = record(2.0, 60.0, 1000.0);
        let mut s = Settings::default();
        assert!(m.fit(&mut s));
        assert_eq!((s.set_speed_rpm, s.duration_s), (m.typical_rpm(), 2.0));
        assert!(!m.fit(&mut s));
        let mut stopped = Settings {
            duration_s: 0.5,
            ..Settings::default()
        };
        assert!(m.fit(&mut stopped));
        assert_eq!(stopped.duration_s, 0.5);
    }

    #[test]
    fn windows_follow_the_simulated_time_and_stop_at_the_end() {
        let m = record(2.0, 60.0, 1000.0);
        // 0.25 s ending at t = 1 s: samples 750..1000.
        let w = m.window(1.0, 0.25);
        assert_eq!((w.len(), w[0], w[249]), (250, 750.0, 999.0));
        // Past the end: the last 0.25 s.
        let w = m.window(5.0, 0.25);
        assert_eq!((w.len(), w[249]), (250, 1999.0));
        // Before enough has been "played": what there is.
        assert_eq!(m.window(0.1, 0.25).len(), 100);
        assert_eq!(m.range(0.5, 0.6), 500..601);
        assert_eq!(m.range(3.0, 4.0), 2000..2000);
    }

    /// At 60 rpm and 1024 Hz (angles exact binary fractions, 1/1024 rev a sample) 1.5
    /// revolutions ending at t = 2 s start at the first sample within 1.5 rev of the last
    /// one: 2047/1024 − 1.5 = 511/1024, sample 511.
    #[test]
    fn the_last_revolutions_are_counted_by_angle() {
        let m = record(2.0, 60.0, 1024.0);
        let (x, a) = m.last_revolutions(2.0, 1.5);
        assert_eq!((x.len(), x[0]), (2048 - 511, 511.0));
        assert_eq!(a.revs.len(), x.len());
        assert_eq!(a.revs[a.revs.len() - 1] - a.revs[0], 1.5);
        assert!((m.typical_rpm() - 60.0).abs() < 1e-9);
    }

    #[test]
    fn a_csv_without_a_time_column_needs_fs() {
        let dir = std::env::temp_dir().join(format!("gearscope-measured-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("x.csv");
        std::fs::write(&path, "x\n1\n2\n3\n").unwrap();
        let spec = MeasuredSpec::dropped(path.clone(), 237.0);
        assert_eq!(spec.angle, AngleSource::FileSpeedOr(237.0));
        let e = Measured::open(&spec).unwrap_err();
        assert!(e.to_string().contains("--fs"), "{e}");
        let e = Measured::open(&MeasuredSpec {
            fs_hz: Some(-1.0),
            ..spec.clone()
        })
        .unwrap_err();
        assert!(e.to_string().contains("--fs -1"), "{e}");
        let m = Measured::open(&MeasuredSpec {
            fs_hz: Some(100.0),
            ..spec
        })
        .unwrap();
        assert_eq!(m.samples_m_per_s2, vec![1.0, 2.0, 3.0]);
        assert!(m.name.starts_with("x.csv"), "{}", m.name);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
