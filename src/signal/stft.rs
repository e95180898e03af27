//! The short-time Fourier transform: amplitude spectra of overlapping windowed segments
//! (the spectrogram of the Campbell diagram).
//!
//! Segment i covers samples [i·hop, i·hop + n); its amplitude spectrum is 2|X_k| / Σw
//! (a sine of amplitude A on a bin reads A, as [`super::Analyzer::spectrum`] does), and it
//! is stamped with the time of its centre. Allen & Rabiner, "A unified approach to
//! short-time Fourier analysis and synthesis", Proc. IEEE 65 (1977).

use realfft::RealFftPlanner;

use super::{SignalError, Window};

/// STFT settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StftOptions {
    /// Segment length, samples (≥ 16).
    pub segment: usize,
    /// Overlap of consecutive segments, fraction in [0, 0.95].
    pub overlap: f64,
    /// Each segment's window.
    pub window: Window,
}

impl Default for StftOptions {
    fn default() -> Self {
        Self {
            segment: 4096,
            overlap: 0.75,
            window: Window::Hann,
        }
    }
}

/// A spectrogram: `frames` amplitude spectra of `bins` bins each, frame-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrogram {
    /// Centre time of each frame, s (from the first sample).
    pub times_s: Vec<f64>,
    /// Bin spacing, Hz.
    pub resolution_hz: f64,
    /// Bins of each frame.
    pub bins: usize,
    /// Amplitude of frame i, bin k at `amplitude[i * bins + k]`, signal units.
    pub amplitude: Vec<f32>,
    /// Samples between frames.
    pub hop: usize,
    /// Samples per frame (the segment length).
    pub segment: usize,
}

impl Spectrogram {
    /// The mean of a per-sample quantity (e.g. the carrier speed) over each frame's
    /// samples (those of `per_sample` there are, when it is shorter than the signal).
    pub fn frame_means(&self, per_sample: &[f64]) -> Vec<f64> {
        (0..self.times_s.len())
            .map(|i| {
                let start = (i * self.hop).min(per_sample.len());
                let seg = &per_sample[start..(start + self.segment).min(per_sample.len())];
                seg.iter().sum::<f64>() / seg.len().max(1) as f64
            })
            .collect()
    }

    /// The spectrum of frame `i`.
    pub fn frame(&self, i: usize) -> &[f32] {
        &self.amplitude[i * self.bins..(i + 1) * self.bins]
    }

    /// The amplitude at `f_hz` in frame `i`: the largest of the two bins around it (a line
    /// between bins is not lost to the scalloping of either).
    pub fn at(&self, i: usize, f_hz: f64) -> Option<f32> {
        let k = (f_hz / self.resolution_hz).floor();
        if !(k >= 0.0 && (k as usize) + 1 < self.bins) {
            return None;
        }
        let f = self.frame(i);
        Some(f[k as usize].max(f[k as usize + 1]))
    }
}

/// The STFT of `x` at `fs_hz`, keeping the bins up to `fmax_hz` (the Nyquist frequency
/// when None).
pub fn spectrogram(
    x: &[f64],
    fs_hz: f64,
    opts: &StftOptions,
    fmax_hz: Option<f64>,
) -> Result<Spectrogram, SignalError> {
    super::Analyzer::check(x, fs_hz)?;
    let n = opts.segment;
    if n < 16 || x.len() < n {
        return Err(SignalError::TooShort {
            got: x.len(),
            need: n.max(16),
            what: "one STFT segment",
        });
    }
    let overlap = opts.overlap.clamp(0.0, 0.95);
    let hop = ((n as f64 * (1.0 - overlap)).round() as usize).max(1);
    let resolution_hz = fs_hz / n as f64;
    let all_bins = n / 2 + 1;
    let bins = fmax_hz.map_or(all_bins, |f| {
        ((f / resolution_hz).ceil() as usize + 1).clamp(2, all_bins)
    });
    let w: Vec<f64> = (0..n).map(|i| opts.window.at(i, n)).collect();
    let scale = 2.0 / w.iter().sum::<f64>();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let frames = (x.len() - n) / hop + 1;
    let mut buf = fft.make_input_vec();
    let mut out = fft.make_output_vec();
    let mut scratch = fft.make_scratch_vec();
    let mut amplitude = Vec::with_capacity(frames * bins);
    let mut times_s = Vec::with_capacity(frames);
    for i in 0..frames {
        let seg = &x[i * hop..i * hop + n];
        for ((b, &s), &wi) in buf.iter_mut().zip(seg).zip(&w) {
            *b = s * wi;
        }
        fft.process_with_scratch(&mut buf, &mut out, &mut scratch)
            .expect("buffers sized by the plan");
        amplitude.extend(out[..bins].iter().map(|c| (c.norm() * scale) as f32));
        times_s.push((i * hop) as f64 / fs_hz + n as f64 / (2.0 * fs_hz));
    }
    Ok(Spectrogram {
        times_s,
        resolution_hz,
        bins,
        amplitude,
        hop,
        segment: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chirp_ridge_follows_its_frequency() {
        // f(t) = 1000 + 25 t Hz over 2 s at 20 kHz: each frame's peak within two bins
        // (2 × 4.9 Hz) of the frequency at the frame's centre, amplitude 1 within the Hann
        // window's scalloping (15 %) and the chirp's 5-Hz sweep over a 0.2-s frame (5 %).
        let fs = 20_000.0;
        let x: Vec<f64> = (0..40_000)
            .map(|i| {
                let t = i as f64 / fs;
                (std::f64::consts::TAU * (1000.0 * t + 12.5 * t * t)).sin()
            })
            .collect();
        let s = spectrogram(&x, fs, &StftOptions::default(), Some(3000.0)).unwrap();
        assert!(s.times_s.len() > 30, "{}", s.times_s.len());
        for (i, &t) in s.times_s.iter().enumerate() {
            let f = s.frame(i);
            let k = (0..s.bins).max_by(|&a, &b| f[a].total_cmp(&f[b])).unwrap();
            let want = 1000.0 + 25.0 * t;
            assert!(
                (k as f64 * s.resolution_hz - want).abs() < 2.0 * s.resolution_hz,
                "{t}"
            );
            assert!((f[k] - 1.0).abs() < 0.2, "{t}: {}", f[k]);
        }
    }

    #[test]
    fn too_short_is_an_error() {
        assert!(spectrogram(&[0.0; 100], 1000.0, &StftOptions::default(), None).is_err());
    }
}
