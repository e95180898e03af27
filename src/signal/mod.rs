//! Signal analysis shared by the CLI, the recorder and the app: statistics, amplitude
//! spectrum, zero-phase band-pass, Hilbert envelope spectrum, kurtogram band selection and
//! characteristic-frequency cursors; and the angle-domain diagnostics (carrier angle,
//! order tracking, TSA, planet separation, condition indicators).

pub mod angle;
mod cursors;
pub mod daq;
pub mod decimator;
pub mod diagnose;
mod filter;
pub mod indicators;
mod kurtogram;
mod lines;
pub mod options;
pub mod orders;
pub mod separation;
mod spectrum;
mod stats;
pub mod stft;
pub mod tsa;

use serde::Serialize;

pub use cursors::{Cursor, Peak, cursors, find_peaks, label_tolerance_hz};
pub use filter::BandPass;
pub use kurtogram::{KurtogramPick, kurtogram};
pub use lines::{LineValue, RESOLVED_BINS, line_amplitude, line_value};
pub use spectrum::{FftCache, Spectrum, Window};
pub use stats::Stats;

use crate::gearset::Kinematics;

/// Errors of the analysis; each names the offending value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SignalError {
    /// Fewer samples than the analysis needs.
    #[error("signal too short for {what}: {got} samples, need at least {need}")]
    TooShort {
        /// Samples given.
        got: usize,
        /// Samples needed.
        need: usize,
        /// The analysis that needs them.
        what: &'static str,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} is not finite ({value})")]
    NonFinite {
        /// Its index.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A band that is not inside (0, Nyquist) with low < high.
    #[error("band {lo_hz}:{hi_hz} Hz is not inside (0, {nyquist_hz}) Hz with low < high")]
    Band {
        /// Its low edge, Hz.
        lo_hz: f64,
        /// Its high edge, Hz.
        hi_hz: f64,
        /// The Nyquist frequency, Hz.
        nyquist_hz: f64,
    },
    /// A Butterworth order outside 1..=10 (the order given).
    #[error("filter order {0} is outside 1..=10")]
    Order(usize),
    /// A sample rate that is not finite and above 0 (the rate given, Hz).
    #[error("sample rate {0} Hz must be finite and > 0")]
    SampleRate(f64),
    /// A carrier speed at or below 0 where order tracking needs it above 0.
    #[error(
        "carrier speed {rpm} rpm at sample {index}: order tracking needs a speed above 0 throughout"
    )]
    Speed {
        /// The sample.
        index: usize,
        /// The speed there, rpm.
        rpm: f64,
    },
    /// Too few tach pulses for a carrier angle.
    #[error("the tach has {got} pulses; need at least {need}")]
    TachPulses {
        /// Pulses found.
        got: usize,
        /// Pulses needed.
        need: usize,
    },
    /// Samples per revolution that are not finite and ≥ 4 (the value given).
    #[error("samples per revolution {0} must be finite and ≥ 4")]
    SamplesPerRev(f64),
    /// Too few whole carrier revolutions in the window.
    #[error("{got} whole carrier revolutions in the window; need at least {need}")]
    Revolutions {
        /// Whole revolutions found.
        got: usize,
        /// Revolutions needed.
        need: usize,
    },
    /// NA4 records that would hold fewer than 3 revolutions each.
    #[error(
        "{records} NA4 records of the {revolutions} whole carrier revolutions would hold fewer than 3 revolutions each; allowed 1..={max} records"
    )]
    Records {
        /// Records asked for.
        records: usize,
        /// Whole revolutions available.
        revolutions: usize,
        /// The most records they allow.
        max: usize,
    },
    /// A planet whose separated average has record positions no pass covered.
    #[error(
        "planet {planet}: {uncovered} of its {len} record positions never came under its window: give more revolutions or a wider --separation-width"
    )]
    Separation {
        /// The planet, 1-based.
        planet: usize,
        /// Record positions never covered.
        uncovered: usize,
        /// The record's length, samples.
        len: usize,
    },
}

/// How the demodulation band is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BandChoice {
    /// [lo, hi] Hz.
    Fixed(f64, f64),
    /// By the kurtogram.
    Auto,
    /// By the kurtogram among the bands below this frequency, Hz (the pass band of an
    /// anti-alias filtered signal: above it lies filter residue, whose kurtosis means
    /// nothing).
    AutoBelow(f64),
    /// By the kurtogram among the bands inside [lo, hi] Hz (e.g. above the mesh
    /// frequency: below it lie the shaft and planet-pass modulations, not the resonances
    /// a fault's impulses ring).
    AutoIn(f64, f64),
}

impl BandChoice {
    /// `Auto` limited to bands below `max_hz` (a fixed band, or an infinite limit, stays
    /// as it is).
    pub fn within(self, max_hz: f64) -> Self {
        match self {
            Self::Auto if max_hz.is_finite() => Self::AutoBelow(max_hz),
            Self::AutoIn(lo, hi) if max_hz.is_finite() => Self::AutoIn(lo, hi.min(max_hz)),
            other => other,
        }
    }

    /// An automatic choice limited to bands whose lower edge is at least `min_hz` (a
    /// fixed band stays as it is).
    pub fn above(self, min_hz: f64) -> Self {
        match self {
            Self::Auto => Self::AutoIn(min_hz, f64::INFINITY),
            Self::AutoBelow(hi) | Self::AutoIn(_, hi) => Self::AutoIn(min_hz, hi),
            fixed @ Self::Fixed(..) => fixed,
        }
    }
}

/// Options of [`Analyzer::analyze`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalysisOptions {
    /// The spectra's window.
    pub window: Window,
    /// Zero-pad the FFT to at least this many points (0: none).
    pub min_fft_len: usize,
    /// The envelope's band: fixed, or picked by the kurtogram.
    pub band: BandChoice,
    /// Butterworth prototype order.
    pub filter_order: usize,
    /// Envelope spectrum shown and searched up to this frequency, Hz.
    pub envelope_max_hz: f64,
    /// Peaks reported per spectrum.
    pub peaks: usize,
    /// Kinematics for the cursors and labels, if the gear set and speed are known.
    pub kinematics: Option<Kinematics>,
}

impl Default for AnalysisOptions {
    /// The paper's experimental band 1700–2500 Hz, order 4, Hann, 10 peaks, 0–100 Hz.
    fn default() -> Self {
        Self {
            window: Window::Hann,
            min_fft_len: 0,
            band: BandChoice::Fixed(1700.0, 2500.0),
            filter_order: 4,
            envelope_max_hz: 100.0,
            peaks: 10,
            kinematics: None,
        }
    }
}

/// Everything the analysis found.
#[derive(Debug, Clone, Serialize)]
pub struct Analysis {
    /// Sample rate, Hz.
    pub fs_hz: f64,
    /// Samples analysed.
    pub n_samples: usize,
    /// RMS, peak, peak-to-peak, crest factor and kurtosis.
    pub stats: Stats,
    /// [lo, hi] Hz actually used for demodulation.
    pub band_hz: [f64; 2],
    /// The kurtogram's pick, when the band was chosen automatically.
    pub kurtogram: Option<KurtogramPick>,
    /// The amplitude spectrum.
    #[serde(skip)]
    pub spectrum: Spectrum,
    /// Envelope spectrum up to `envelope_max_hz`.
    #[serde(skip)]
    pub envelope: Spectrum,
    /// The spectrum's strongest peaks, labelled.
    pub spectrum_peaks: Vec<Peak>,
    /// The envelope spectrum's strongest peaks, labelled.
    pub envelope_peaks: Vec<Peak>,
    /// The cursors used for labels (empty without kinematics).
    #[serde(skip)]
    pub cursors: Vec<Cursor>,
}

/// Runs analyses, reusing FFT plans between calls.
#[derive(Debug, Default)]
pub struct Analyzer {
    fft: FftCache,
    // Scratch buffers of the envelope path, kept between calls.
    filtered: Vec<f64>,
    analytic: Vec<rustfft::num_complex::Complex64>,
    envelope: Vec<f64>,
}

impl Analyzer {
    /// Checks that `x` is analysable at `fs_hz`.
    pub fn check(x: &[f64], fs_hz: f64) -> Result<(), SignalError> {
        if !(fs_hz.is_finite() && fs_hz > 0.0) {
            return Err(SignalError::SampleRate(fs_hz));
        }
        if x.len() < 64 {
            return Err(SignalError::TooShort {
                got: x.len(),
                need: 64,
                what: "analysis",
            });
        }
        if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SignalError::NonFinite { index, value });
        }
        Ok(())
    }

    /// Amplitude spectrum (see [`FftCache::amplitude_spectrum`]).
    pub fn spectrum(
        &mut self,
        x: &[f64],
        fs_hz: f64,
        window: Window,
        min_fft_len: usize,
    ) -> Spectrum {
        self.fft.amplitude_spectrum(x, fs_hz, window, min_fft_len)
    }

    /// The demodulation band for `choice`, with the kurtogram's pick when automatic. The
    /// automatic band is kept inside (0, fs/2): its edges are clipped to [1 Hz, 0.98 fs/2].
    pub fn band(
        &mut self,
        x: &[f64],
        fs_hz: f64,
        choice: BandChoice,
    ) -> Result<([f64; 2], Option<KurtogramPick>), SignalError> {
        match choice {
            BandChoice::Fixed(lo, hi) => Ok(([lo, hi], None)),
            BandChoice::Auto | BandChoice::AutoBelow(_) | BandChoice::AutoIn(..) => {
                let range = match choice {
                    BandChoice::AutoBelow(f) => [0.0, f],
                    BandChoice::AutoIn(lo, hi) => [lo, hi],
                    _ => [0.0, f64::INFINITY],
                };
                let max_level = ((x.len() as f64 / 64.0).log2().floor() as u32).min(8);
                let pick = kurtogram(&mut self.fft, x, fs_hz, max_level, range).ok_or(
                    SignalError::TooShort {
                        got: x.len(),
                        need: 128,
                        what: "the kurtogram",
                    },
                )?;
                let nyq = fs_hz / 2.0;
                let lo = (pick.centre_hz - pick.bandwidth_hz / 2.0).max(1.0);
                let hi = (pick.centre_hz + pick.bandwidth_hz / 2.0).min(0.98 * nyq);
                Ok(([lo, hi], Some(pick)))
            }
        }
    }

    /// Envelope spectrum: zero-phase band-pass, FFT Hilbert transform, envelope with its
    /// mean removed, amplitude spectrum.
    pub fn envelope_spectrum(
        &mut self,
        x: &[f64],
        fs_hz: f64,
        band: [f64; 2],
        order: usize,
        window: Window,
        min_fft_len: usize,
    ) -> Result<Spectrum, SignalError> {
        BandPass::new(band[0], band[1], order, fs_hz)?.filtfilt_into(x, &mut self.filtered)?;
        self.fft.analytic_into(&self.filtered, &mut self.analytic);
        // |z| as √(re² + im²): no overflow is possible here, and it is 3× faster than hypot.
        self.envelope.clear();
        self.envelope
            .extend(self.analytic.iter().map(|c| c.norm_sqr().sqrt()));
        let mean = self.envelope.iter().sum::<f64>() / self.envelope.len() as f64;
        self.envelope.iter_mut().for_each(|v| *v -= mean);
        Ok(self
            .fft
            .amplitude_spectrum(&self.envelope, fs_hz, window, min_fft_len))
    }

    /// The full analysis of `x` sampled at `fs_hz`.
    pub fn analyze(
        &mut self,
        x: &[f64],
        fs_hz: f64,
        opts: &AnalysisOptions,
    ) -> Result<Analysis, SignalError> {
        Self::check(x, fs_hz)?;
        let stats = Stats::of(x);
        let spectrum = self.spectrum(x, fs_hz, opts.window, opts.min_fft_len);
        let (band_hz, pick) = self.band(x, fs_hz, opts.band)?;
        let mut envelope = self.envelope_spectrum(
            x,
            fs_hz,
            band_hz,
            opts.filter_order,
            opts.window,
            opts.min_fft_len,
        )?;
        let keep = ((opts.envelope_max_hz / envelope.resolution_hz).floor() as usize + 1)
            .min(envelope.amplitude.len());
        envelope.amplitude.truncate(keep);
        let nyq = fs_hz / 2.0;
        let cursors = opts
            .kinematics
            .map(|k| cursors(&k, nyq))
            .unwrap_or_default();
        // Below 0.5 Hz lie the window's DC leakage and speed drift, not gear lines.
        let spectrum_peaks = find_peaks(&spectrum, 0.5, nyq, opts.peaks, &cursors);
        let envelope_peaks = find_peaks(&envelope, 0.5, opts.envelope_max_hz, opts.peaks, &cursors);
        Ok(Analysis {
            fs_hz,
            n_samples: x.len(),
            stats,
            band_hz,
            kurtogram: pick,
            spectrum,
            envelope,
            spectrum_peaks,
            envelope_peaks,
            cursors,
        })
    }
}
