//! The live spectrogram's data: the STFT of the newest seconds of the sensor signal,
//! worked out on the analysis thread with the rest of the analysis (the pane that shows
//! it: `panes/spectrogram.rs`).

use crate::signal::stft::{Spectrogram, StftOptions, spectrogram};

/// How many seconds of signal the panel shows.
pub const SPAN_S: f64 = 4.0;
/// Highest frequency shown, Hz.
pub const MAX_HZ: f64 = 4000.0;

/// What the analysis thread gets for the panel.
#[derive(Debug, Clone)]
pub struct Input {
    /// The newest seconds of the analysed signal, m/s².
    pub signal_m_per_s2: Vec<f64>,
    /// The carrier speed at each of those samples, rpm.
    pub carrier_rpm: Vec<f64>,
    /// Time of the first sample, s.
    pub t0_s: f64,
}

/// What it hands back: the STFT and each frame's time and mean carrier speed.
#[derive(Debug, Clone)]
pub struct Frames {
    /// The short-time spectra, dB-ready amplitudes.
    pub spectrogram: Spectrogram,
    /// Each frame's centre time, s.
    pub times_s: Vec<f64>,
    /// Each frame's mean carrier speed, rpm.
    pub rpm: Vec<f64>,
}

/// The STFT of `input` at `fs_hz` (2048-point Hann segments, 75 % overlap: 51 ms frames
/// and 19.5 Hz bins at 40 kHz), None when it is shorter than one segment.
pub fn compute(input: &Input, fs_hz: f64) -> Option<Frames> {
    let opts = StftOptions {
        segment: 2048,
        overlap: 0.75,
        ..StftOptions::default()
    };
    let sg = spectrogram(
        &input.signal_m_per_s2,
        fs_hz,
        &opts,
        Some(MAX_HZ.min(fs_hz / 2.0)),
    )
    .ok()?;
    let rpm = sg.frame_means(&input.carrier_rpm);
    let times_s = sg.times_s.iter().map(|t| t + input.t0_s).collect();
    Some(Frames {
        spectrogram: sg,
        times_s,
        rpm,
    })
}
