//! Reading a signal back: WAV (16/24/32-bit integer, 32-bit float, any channel count)
//! or CSV (header row; `#` lines are comments).

use std::path::Path;

/// A signal read from a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// The samples (integer WAV samples scaled to [−1, 1)).
    pub samples: Vec<f64>,
    /// Sample rate from the file (WAV header, or the CSV time column), Hz.
    pub fs_hz: Option<f64>,
    /// The column or channel read, for messages.
    pub source: String,
    /// The CSV's `carrier_speed_rpm` column, when present (as `gearscope simulate` writes).
    pub carrier_speed_rpm: Option<Vec<f64>>,
}

/// Which channel or column to read.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Selection {
    /// WAV channel, 1-based.
    pub channel: Option<usize>,
    /// CSV column name.
    pub column: Option<String>,
}

/// Errors while reading a signal.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error("cannot read `{path}`: {message}")]
    Io {
        /// The file.
        path: String,
        /// Why not.
        message: String,
    },
    /// A WAV sample format gearscope does not read.
    #[error(
        "`{path}`: unsupported WAV format ({bits}-bit {format}); supported: 16/24/32-bit integer and 32-bit float"
    )]
    WavFormat {
        /// The file.
        path: String,
        /// Its bits per sample.
        bits: u16,
        /// Its sample format (integer or float).
        format: String,
    },
    /// A channel the file does not have.
    #[error("`{path}`: channel {channel} requested, the file has {channels} (1..={channels})")]
    Channel {
        /// The file.
        path: String,
        /// The channel asked for, 1-based.
        channel: usize,
        /// The channels it has.
        channels: usize,
    },
    /// A column the file does not have.
    #[error("`{path}`: no column `{column}`; columns: {available}")]
    Column {
        /// The file.
        path: String,
        /// The column asked for.
        column: String,
        /// The columns it has.
        available: String,
    },
    /// A cell that is not a number.
    #[error("`{path}` row {row}, column `{column}`: `{cell}` is not a number")]
    Cell {
        /// The file.
        path: String,
        /// Its row, 1-based after the header.
        row: usize,
        /// Its column.
        column: String,
        /// Its text.
        cell: String,
    },
    /// The file is not a signal gearscope can read.
    #[error("`{path}`: {message}")]
    Format {
        /// The file.
        path: String,
        /// What is wrong with it.
        message: String,
    },
}

/// The column names of a CSV's header row (the first line that is neither blank nor a
/// `#` comment), read without the rest of the file.
pub fn csv_columns(path: &Path) -> Result<Vec<String>, ReadError> {
    use std::io::BufRead;
    let p = path.display().to_string();
    let io = |e: std::io::Error| ReadError::Io {
        path: p.clone(),
        message: e.to_string(),
    };
    for line in std::io::BufReader::new(std::fs::File::open(path).map_err(io)?).lines() {
        let line = line.map_err(io)?;
        if !line.trim_start().starts_with('#') && !line.trim().is_empty() {
            return Ok(line.split(',').map(|s| s.trim().to_string()).collect());
        }
    }
    Err(ReadError::Format {
        path: p.clone(),
        message: "empty file (a header row is required)".into(),
    })
}

/// Reads `path` as WAV or CSV by extension.
pub fn read_signal(path: &Path, sel: &Selection) -> Result<Signal, ReadError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let misuse = |message: &str| ReadError::Format {
        path: path.display().to_string(),
        message: message.to_string(),
    };
    match ext.as_deref() {
        Some("wav") if sel.column.is_some() => Err(misuse(
            "--column applies to CSV files; a WAV takes --channel",
        )),
        Some("csv") if sel.channel.is_some() => Err(misuse(
            "--channel applies to WAV files; a CSV takes --column",
        )),
        Some("wav") => read_wav(path, sel.channel),
        Some("csv") => read_csv(path, sel.column.as_deref()),
        _ => Err(ReadError::Format {
            path: path.display().to_string(),
            message: "expected a .wav or .csv file".into(),
        }),
    }
}

fn read_wav(path: &Path, channel: Option<usize>) -> Result<Signal, ReadError> {
    let p = path.display().to_string();
    let io = |e: hound::Error| ReadError::Io {
        path: p.clone(),
        message: e.to_string(),
    };
    let reader = hound::WavReader::open(path).map_err(io)?;
    let spec = reader.spec();
    let channels = usize::from(spec.channels);
    let ch = channel.unwrap_or(1);
    if ch == 0 || ch > channels {
        return Err(ReadError::Channel {
            path: p,
            channel: ch,
            channels,
        });
    }
    let pick = |i: usize| i % channels == ch - 1;
    let samples: Vec<f64> = match (spec.sample_format, spec.bits_per_sample) {
        (hound::SampleFormat::Float, 32) => reader
            .into_samples::<f32>()
            .enumerate()
            .filter(|(i, _)| pick(*i))
            .map(|(_, s)| s.map(f64::from))
            .collect::<Result<_, _>>()
            .map_err(io)?,
        (hound::SampleFormat::Int, bits @ (16 | 24 | 32)) => {
            let scale = 1.0 / f64::from(1u32 << (bits - 1));
            reader
                .into_samples::<i32>()
                .enumerate()
                .filter(|(i, _)| pick(*i))
                .map(|(_, s)| s.map(|v| f64::from(v) * scale))
                .collect::<Result<_, _>>()
                .map_err(io)?
        }
        (format, bits) => {
            return Err(ReadError::WavFormat {
                path: p,
                bits,
                format: format!("{format:?}").to_lowercase(),
            });
        }
    };
    Ok(Signal {
        samples,
        fs_hz: Some(f64::from(spec.sample_rate)),
        source: format!("channel {ch} of {channels}"),
        carrier_speed_rpm: None,
    })
}

fn read_csv(path: &Path, column: Option<&str>) -> Result<Signal, ReadError> {
    let p = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ReadError::Io {
        path: p.clone(),
        message: e.to_string(),
    })?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim_start().starts_with('#') && !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(ReadError::Format {
            path: p,
            message: "empty file (a header row is required)".into(),
        });
    };
    let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
    let time_col = names
        .iter()
        .position(|n| n.to_ascii_lowercase().starts_with("time"));
    let col = match column {
        Some(c) => names
            .iter()
            .position(|n| n == c)
            .ok_or_else(|| ReadError::Column {
                path: p.clone(),
                column: c.to_string(),
                available: names.join(", "),
            })?,
        None => names
            .iter()
            .position(|n| n == "signal_m_per_s2")
            .or_else(|| (0..names.len()).find(|&i| Some(i) != time_col))
            .ok_or_else(|| ReadError::Format {
                path: p.clone(),
                message: "no data column besides time".into(),
            })?,
    };
    let rpm_col = names.iter().position(|n| n == "carrier_speed_rpm");
    let (mut samples, mut times, mut rpm) = (Vec::new(), Vec::new(), Vec::new());
    for (line_no, line) in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let cell = |i: usize| -> Result<f64, ReadError> {
            let raw = cells.get(i).map_or("", |c| c.trim());
            raw.parse::<f64>().map_err(|_| ReadError::Cell {
                path: p.clone(),
                row: line_no + 1,
                column: names[i].clone(),
                cell: raw.to_string(),
            })
        };
        samples.push(cell(col)?);
        if let Some(t) = time_col {
            times.push(cell(t)?);
        }
        if let Some(r) = rpm_col {
            rpm.push(cell(r)?);
        }
    }
    let fs_hz = if times.len() >= 2 {
        Some(rate_from_times(&times, &p)?)
    } else {
        None
    };
    Ok(Signal {
        samples,
        fs_hz,
        source: format!("column `{}`", names[col]),
        carrier_speed_rpm: rpm_col.map(|_| rpm),
    })
}

/// Sample rate from a time column: 1/median(Δt); every Δt must be within 1 % of it.
fn rate_from_times(t: &[f64], path: &str) -> Result<f64, ReadError> {
    let mut dts: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    dts.sort_by(f64::total_cmp);
    let median = dts[dts.len() / 2];
    let uniform = median > 0.0 && dts.iter().all(|d| (d - median).abs() <= 0.01 * median);
    if !uniform {
        return Err(ReadError::Format {
            path: path.to_string(),
            message: format!(
                "the time column is not uniformly sampled (steps from {} to {} s)",
                dts[0],
                dts[dts.len() - 1]
            ),
        });
    }
    // Times printed with finite decimals make 1/Δt slightly off a whole rate: snap it.
    let fs = 1.0 / median;
    Ok(if (fs - fs.round()).abs() <= 1e-6 * fs {
        fs.round()
    } else {
        fs
    })
}
