//! Where a read signal's carrier angle comes from (issue 13, item 1): a tachometer
//! channel or column, a speed column, a constant speed, or the `carrier_speed_rpm` column
//! a simulated CSV carries. Shared by `analyze` and the explorer's `--input`, so that
//! both read a measurement the same way and fail with the same messages.

use std::path::Path;

use super::{ReadError, Selection, Signal, read_signal};
use crate::signal::SignalError;
use crate::signal::angle::CarrierAngle;

/// The source of the carrier angle, in the order of precedence the CLI documents.
#[derive(Debug, Clone, PartialEq)]
pub enum AngleSource {
    /// `--tach CHANNEL|COLUMN --tach-ppr N`: a WAV channel (1-based) or a CSV column.
    Tach {
        /// The WAV channel (1-based) or the CSV column.
        name: String,
        /// Pulses per carrier revolution.
        ppr: u32,
    },
    /// `--speed-column NAME`: a CSV column in rpm.
    SpeedColumn(String),
    /// `--speed RPM`: constant.
    Constant(f64),
    /// The file's own `carrier_speed_rpm` column (a simulated CSV), else an error.
    FileSpeed,
    /// The file's own `carrier_speed_rpm` column when it has one, else this constant
    /// speed, rpm (a file dropped on the explorer).
    FileSpeedOr(f64),
}

/// Why no carrier angle could be made; each message names the option at fault.
#[derive(Debug, thiserror::Error)]
pub enum AngleError {
    /// `--tach` on a WAV input is not a channel number (the text given).
    #[error("invalid value `{0}` for --tach: a WAV input takes a channel number, 1-based")]
    TachChannel(String),
    /// The tach gave no carrier angle.
    #[error("--tach {name} (--tach-ppr {ppr}): {source}")]
    Tach {
        /// The tach's channel or column.
        name: String,
        /// Its pulses per revolution.
        ppr: u32,
        /// Why its pulses gave no angle.
        source: SignalError,
    },
    /// The speed column gave no carrier angle.
    #[error("--speed-column {name}: {source}")]
    SpeedColumn {
        /// The column.
        name: String,
        /// Why not.
        source: SignalError,
    },
    /// The constant speed gave no carrier angle.
    #[error("--speed {rpm}: {source}")]
    Constant {
        /// The speed given, rpm.
        rpm: f64,
        /// Why not.
        source: SignalError,
    },
    /// The file's `carrier_speed_rpm` column gave no carrier angle.
    #[error("column carrier_speed_rpm: {0}")]
    FileSpeed(SignalError),
    /// No source of the carrier angle was given, and the file has none.
    #[error(
        "no carrier angle: give --speed RPM, --speed-column NAME or --tach CHANNEL|COLUMN [--tach-ppr N]"
    )]
    Missing,
    /// The file (or its tach or speed column) could not be read.
    #[error(transparent)]
    Read(#[from] ReadError),
}

impl AngleSource {
    /// The source the options name: a tach before a speed column before a constant speed,
    /// else the file's own speed column.
    pub fn from_options(
        tach: Option<&str>,
        ppr: u32,
        speed_column: Option<&str>,
        speed_rpm: Option<f64>,
    ) -> Self {
        match (tach, speed_column, speed_rpm) {
            (Some(t), _, _) => Self::Tach {
                name: t.to_string(),
                ppr,
            },
            (None, Some(c), _) => Self::SpeedColumn(c.to_string()),
            (None, None, Some(rpm)) => Self::Constant(rpm),
            (None, None, None) => Self::FileSpeed,
        }
    }

    /// The carrier angle of every sample of `signal` (read from `input` at `fs_hz`), and
    /// a phrase saying where it came from.
    pub fn carrier_angle(
        &self,
        input: &Path,
        signal: &Signal,
        fs_hz: f64,
    ) -> Result<(CarrierAngle, String), AngleError> {
        match self {
            Self::Tach { name, ppr } => {
                let wav = input
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("wav"));
                let sel = match (wav, name.parse::<usize>()) {
                    (true, Ok(ch)) => Selection {
                        channel: Some(ch),
                        column: None,
                    },
                    (true, Err(_)) => return Err(AngleError::TachChannel(name.clone())),
                    (false, _) => Selection {
                        channel: None,
                        column: Some(name.clone()),
                    },
                };
                let tach = read_signal(input, &sel)?;
                let a = CarrierAngle::from_tach(&tach.samples, fs_hz, *ppr).map_err(|source| {
                    AngleError::Tach {
                        name: name.clone(),
                        ppr: *ppr,
                        source,
                    }
                })?;
                Ok((a, format!("tach {name}, {ppr} pulses/rev")))
            }
            Self::SpeedColumn(name) => {
                let sel = Selection {
                    channel: None,
                    column: Some(name.clone()),
                };
                let rpm = read_signal(input, &sel)?;
                let a = CarrierAngle::from_speed_rpm(&rpm.samples, fs_hz).map_err(|source| {
                    AngleError::SpeedColumn {
                        name: name.clone(),
                        source,
                    }
                })?;
                Ok((a, format!("speed column {name}")))
            }
            Self::Constant(rpm) => {
                let a = CarrierAngle::constant(*rpm, signal.samples.len(), fs_hz)
                    .map_err(|source| AngleError::Constant { rpm: *rpm, source })?;
                Ok((a, format!("constant speed {rpm} rpm")))
            }
            Self::FileSpeedOr(rpm) => match signal.carrier_speed_rpm {
                Some(_) => Self::FileSpeed.carrier_angle(input, signal, fs_hz),
                None => Self::Constant(*rpm).carrier_angle(input, signal, fs_hz),
            },
            Self::FileSpeed => {
                let rpm = signal
                    .carrier_speed_rpm
                    .as_ref()
                    .ok_or(AngleError::Missing)?;
                let a = CarrierAngle::from_speed_rpm(rpm, fs_hz).map_err(AngleError::FileSpeed)?;
                Ok((a, "speed column carrier_speed_rpm".into()))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signal(n: usize, rpm: Option<f64>) -> Signal {
        Signal {
            samples: vec![0.0; n],
            fs_hz: Some(1000.0),
            source: "x".into(),
            carrier_speed_rpm: rpm.map(|r| vec![r; n]),
        }
    }

    #[test]
    fn the_options_pick_the_source_in_their_documented_order() {
        let s = AngleSource::from_options(Some("tach"), 4, Some("rpm"), Some(60.0));
        assert_eq!(
            s,
            AngleSource::Tach {
                name: "tach".into(),
                ppr: 4
            }
        );
        assert_eq!(
            AngleSource::from_options(None, 1, Some("rpm"), Some(60.0)),
            AngleSource::SpeedColumn("rpm".into())
        );
        assert_eq!(
            AngleSource::from_options(None, 1, None, Some(60.0)),
            AngleSource::Constant(60.0)
        );
        assert_eq!(
            AngleSource::from_options(None, 1, None, None),
            AngleSource::FileSpeed
        );
    }

    #[test]
    fn a_constant_or_file_speed_turns_once_a_second_at_60_rpm() {
        let p = Path::new("x.csv");
        // 1000 samples at 1 kHz and 60 rpm: the last sample is 999/1000 of a revolution
        // on (exact in binary to 1e-12: a product and a sum of 1000 equal steps).
        let (a, from) = AngleSource::Constant(60.0)
            .carrier_angle(p, &signal(1000, None), 1000.0)
            .unwrap();
        assert!((a.revs[999] - 0.999).abs() < 1e-12, "{}", a.revs[999]);
        assert_eq!(from, "constant speed 60 rpm");
        let (b, _) = AngleSource::FileSpeed
            .carrier_angle(p, &signal(1000, Some(60.0)), 1000.0)
            .unwrap();
        assert!((b.revs[999] - 0.999).abs() < 1e-12, "{}", b.revs[999]);
    }

    /// A dropped file: its own speed column when it has one (120 rpm, 2 rev/s), else the
    /// constant (60 rpm, 1 rev/s); 1000 samples at 1 kHz.
    #[test]
    fn a_dropped_file_prefers_its_own_speed_column() {
        let p = Path::new("x.csv");
        let source = AngleSource::FileSpeedOr(60.0);
        let (own, from) = source
            .carrier_angle(p, &signal(1000, Some(120.0)), 1000.0)
            .unwrap();
        assert!((own.revs[999] - 1.998).abs() < 1e-12, "{}", own.revs[999]);
        assert_eq!(from, "speed column carrier_speed_rpm");
        let (constant, from) = source
            .carrier_angle(p, &signal(1000, None), 1000.0)
            .unwrap();
        assert!((constant.revs[999] - 0.999).abs() < 1e-12);
        assert_eq!(from, "constant speed 60 rpm");
    }

    #[test]
    fn a_missing_or_bad_speed_names_the_option() {
        let p = Path::new("x.csv");
        let e = AngleSource::FileSpeed
            .carrier_angle(p, &signal(10, None), 1000.0)
            .unwrap_err();
        assert!(e.to_string().contains("--speed RPM"), "{e}");
        let e = AngleSource::Constant(-5.0)
            .carrier_angle(p, &signal(10, None), 1000.0)
            .unwrap_err();
        assert!(e.to_string().starts_with("--speed -5"), "{e}");
        let e = AngleSource::Tach {
            name: "left".into(),
            ppr: 1,
        }
        .carrier_angle(Path::new("x.wav"), &signal(10, None), 1000.0)
        .unwrap_err();
        assert!(e.to_string().contains("channel number"), "{e}");
    }
}
