//! Streaming sample writers: CSV (every column) and WAV (32-bit float sensor signal).
//!
//! Samples go to disk as they are produced, so a run never holds its history in memory.
//! A run that stops early is still flushed and marked incomplete: CSV gets a final
//! `# incomplete: …` comment line; WAV gets a sidecar file `FILE.incomplete` with the
//! reason (the WAV itself stays valid and holds every sample written). A complete run
//! whose validity verdict is `invalid` is marked the same way with `# validity: …` or
//! `FILE.validity`.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::dynamics::Sample;
use crate::gearset::SensorModel;

/// Output format, chosen by the file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated text with a header line.
    Csv,
    /// 32-bit float WAV, one channel per sensor.
    Wav,
}

impl Format {
    /// The format of `path` by extension (`.csv` or `.wav`, any case).
    pub fn from_path(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "csv" => Some(Self::Csv),
            "wav" => Some(Self::Wav),
            _ => None,
        }
    }
}

/// Errors while writing an output file.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The file could not be created or written.
    #[error("cannot write `{path}`: {message}")]
    Io {
        /// The file.
        path: String,
        /// Why not.
        message: String,
    },
}

/// CSV header names of the 2N mesh stiffness columns: k_sp1.., then k_rp1...
pub fn mesh_column_names(planets: usize) -> Vec<String> {
    (1..=planets)
        .map(|p| format!("k_sp{p}_n_per_m"))
        .chain((1..=planets).map(|p| format!("k_rp{p}_n_per_m")))
        .collect()
}

enum Inner {
    Csv(BufWriter<File>),
    Wav(hound::WavWriter<BufWriter<File>>),
}

/// Writes [`Sample`]s to a CSV or WAV file.
pub struct SampleWriter {
    inner: Inner,
    path: PathBuf,
    sensor: SensorModel,
}

/// The CSV columns of each sensor model: `signal_m_per_s2` (Eq. 18) and/or
/// `transfer_path_m_per_s2`; a WAV holds the same signals as channels, in this order.
pub fn sensor_column_names(sensor: SensorModel) -> Vec<&'static str> {
    let mut v = Vec::new();
    if sensor.has_paper() {
        v.push("signal_m_per_s2");
    }
    if sensor.has_transfer_path() {
        v.push("transfer_path_m_per_s2");
    }
    v
}

impl SampleWriter {
    /// Creates `path` for a gear set with `planets` planets at `sample_rate_hz`, with the
    /// signals of `sensor`.
    pub fn create(
        path: &Path,
        format: Format,
        planets: usize,
        sample_rate_hz: f64,
        sensor: SensorModel,
    ) -> Result<Self, WriteError> {
        let err = |e: &dyn std::fmt::Display| WriteError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        let inner = match format {
            Format::Csv => {
                let mut w = BufWriter::new(File::create(path).map_err(|e| err(&e))?);
                let header = std::iter::once("time_s")
                    .chain(sensor_column_names(sensor))
                    .chain(["carrier_speed_rpm"])
                    .map(String::from)
                    .chain(mesh_column_names(planets))
                    .collect::<Vec<_>>()
                    .join(",");
                writeln!(w, "{header}").map_err(|e| err(&e))?;
                Inner::Csv(w)
            }
            Format::Wav => {
                let rate = sample_rate_hz.round();
                if (rate - sample_rate_hz).abs() > 1e-9 || !(1.0..=u32::MAX as f64).contains(&rate)
                {
                    return Err(err(&format!(
                        "WAV needs a whole-number sample rate in Hz, got {sample_rate_hz}"
                    )));
                }
                let spec = hound::WavSpec {
                    channels: sensor_column_names(sensor).len() as u16,
                    sample_rate: rate as u32,
                    bits_per_sample: 32,
                    sample_format: hound::SampleFormat::Float,
                };
                let file = BufWriter::new(File::create(path).map_err(|e| err(&e))?);
                Inner::Wav(hound::WavWriter::new(file, spec).map_err(|e| err(&e))?)
            }
        };
        Ok(Self {
            inner,
            path: path.to_path_buf(),
            sensor,
        })
    }

    fn err(&self, e: &dyn std::fmt::Display) -> WriteError {
        WriteError::Io {
            path: self.path.display().to_string(),
            message: e.to_string(),
        }
    }

    /// Appends one sample.
    pub fn write(&mut self, s: &Sample) -> Result<(), WriteError> {
        let sensor = self.sensor;
        let r = match &mut self.inner {
            Inner::Csv(w) => write_csv_row(w, s, sensor),
            Inner::Wav(w) => sensor_values(s, sensor).try_for_each(|v| {
                w.write_sample(v as f32)
                    .map_err(|e| std::io::Error::other(e.to_string()))
            }),
        };
        r.map_err(|e| self.err(&e))
    }

    /// Flushes and closes a complete file.
    pub fn finish(self) -> Result<(), WriteError> {
        self.close(None)
    }

    /// Flushes and closes a file whose run stopped early, marking it incomplete.
    pub fn finish_incomplete(self, reason: &str) -> Result<(), WriteError> {
        self.close(Some(("incomplete", reason)))
    }

    /// Flushes and closes a complete file whose validity verdict is `invalid`: a CSV gets
    /// a last line `# validity: TEXT`, a WAV a sidecar `FILE.validity` holding TEXT.
    pub fn finish_marked(self, validity: &str) -> Result<(), WriteError> {
        self.close(Some(("validity", validity)))
    }

    /// `mark` is (kind, text): a `# kind: text` line, or the sidecar `FILE.kind`.
    fn close(self, mark: Option<(&str, &str)>) -> Result<(), WriteError> {
        let path = self.path.clone();
        let err = |e: &dyn std::fmt::Display| WriteError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        match self.inner {
            Inner::Csv(mut w) => {
                if let Some((kind, text)) = mark {
                    writeln!(w, "# {kind}: {}", text.replace('\n', " ")).map_err(|e| err(&e))?;
                }
                w.flush().map_err(|e| err(&e))?;
            }
            Inner::Wav(w) => {
                w.finalize().map_err(|e| err(&e))?;
                if let Some((kind, text)) = mark {
                    let side = marker(&path, kind);
                    std::fs::write(&side, format!("{kind}: {text}\n")).map_err(|e| err(&e))?;
                }
            }
        }
        Ok(())
    }
}

/// The sidecar that marks a WAV file as incomplete: `FILE.incomplete`.
pub fn incomplete_marker(path: &Path) -> PathBuf {
    marker(path, "incomplete")
}

/// The sidecar `FILE.kind` of a WAV file.
pub fn marker(path: &Path, kind: &str) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".");
    s.push(kind);
    PathBuf::from(s)
}

/// The sensor values of `s` in the order of [`sensor_column_names`].
fn sensor_values(s: &Sample, sensor: SensorModel) -> impl Iterator<Item = f64> {
    [
        sensor.has_paper().then_some(s.signal_m_per_s2),
        sensor
            .has_transfer_path()
            .then_some(s.transfer_path_m_per_s2),
    ]
    .into_iter()
    .flatten()
}

fn write_csv_row(w: &mut impl Write, s: &Sample, sensor: SensorModel) -> std::io::Result<()> {
    write!(w, "{:.7}", s.time_s)?;
    for v in sensor_values(s, sensor) {
        write!(w, ",{v:e}")?;
    }
    write!(w, ",{:.6}", s.carrier_speed_rpm)?;
    for k in s.mesh_stiffness_n_per_m() {
        write!(w, ",{k:.6e}")?;
    }
    writeln!(w)
}
