//! Fast-kurtogram band selection (Antoni 2007).
//!
//! The band grid is Antoni's 1/3-binary tree: at level k the band [0, fs/2] is split
//! into 2^k bands, and at the intermediate levels k + 0.6 into 3·2^(k−1) bands. For each
//! band the complex envelope is obtained in the frequency domain (the band's FFT bins,
//! inverse-transformed at the band's own rate, which is the decimation the tree filters
//! perform), and its spectral kurtosis K = E|c|⁴ / (E|c|²)² − 2 is computed. The band
//! with the largest K is the demodulation band.

use rustfft::num_complex::Complex64;
use serde::Serialize;

use super::spectrum::FftCache;

/// The band the kurtogram picked.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct KurtogramPick {
    /// Level in Antoni's tree (0, 1, 1.6, 2, 2.6, …).
    pub level: f64,
    /// Centre of the picked band, Hz.
    pub centre_hz: f64,
    /// Its bandwidth, Hz.
    pub bandwidth_hz: f64,
    /// Spectral kurtosis of the band's complex envelope (0 for Gaussian noise).
    pub kurtosis: f64,
}

/// Fewest envelope samples a band must have for its kurtosis to count.
const MIN_BAND_SAMPLES: usize = 32;

/// Picks the band of largest spectral kurtosis, levels up to `max_level` (clipped so every
/// band keeps at least 32 envelope samples), among the bands inside `[min_hz, max_hz]`
/// (0 and infinite: all).
pub fn kurtogram(
    fft: &mut FftCache,
    x: &[f64],
    fs_hz: f64,
    max_level: u32,
    [min_hz, max_hz]: [f64; 2],
) -> Option<KurtogramPick> {
    let n = x.len();
    if n < 4 * MIN_BAND_SAMPLES {
        return None;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut spec: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v - mean, 0.0)).collect();
    fft.forward(n).process(&mut spec);
    let half = n / 2; // bins 0..half cover [0, fs/2)
    let bin_hz = fs_hz / n as f64;
    let mut best: Option<KurtogramPick> = None;
    let mut buf = Vec::new();
    for level in 0..=max_level {
        for (bands, lvl) in [
            (1usize << level, f64::from(level)),
            (3usize << level.saturating_sub(1), f64::from(level) + 0.6),
        ] {
            if level == 0 && lvl > 0.0 {
                continue;
            }
            let width = half / bands;
            if width < MIN_BAND_SAMPLES {
                continue;
            }
            for b in 0..bands {
                let (lo, hi) = (b * width, (b + 1) * width);
                if hi as f64 * bin_hz > max_hz || (lo as f64) * bin_hz < min_hz {
                    continue;
                }
                buf.clear();
                buf.extend_from_slice(&spec[lo..hi]);
                fft.inverse(width).process(&mut buf);
                let (mut m2, mut m4) = (0.0, 0.0);
                for c in &buf {
                    let p = c.norm_sqr();
                    m2 += p;
                    m4 += p * p;
                }
                let w = width as f64;
                if m2 <= 0.0 {
                    continue;
                }
                let k = (m4 / w) / (m2 / w).powi(2) - 2.0;
                if best.is_none_or(|p| k > p.kurtosis) {
                    best = Some(KurtogramPick {
                        level: lvl,
                        centre_hz: (lo + hi) as f64 / 2.0 * bin_hz,
                        bandwidth_hz: width as f64 * bin_hz,
                        kurtosis: k,
                    });
                }
            }
        }
    }
    best
}
