//! Amplitude spectra with reusable FFT plans, and the FFT Hilbert transform.

use std::collections::HashMap;
use std::sync::Arc;

use realfft::{RealFftPlanner, RealToComplex};
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftDirection, FftPlanner};

/// Window applied before the FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    /// Hann (default): good leakage suppression, ±15 % scalloping between bins.
    #[default]
    Hann,
    /// No window: exact on-bin amplitudes, heavy leakage otherwise.
    Rectangular,
    /// Flat-top (HFT/SRS 5-term): amplitude accurate to 0.1 dB anywhere, wide peaks.
    Flattop,
}

impl Window {
    /// Window coefficient i of n.
    pub fn at(self, i: usize, n: usize) -> f64 {
        let x = std::f64::consts::TAU * i as f64 / n as f64;
        match self {
            Self::Rectangular => 1.0,
            Self::Hann => 0.5 - 0.5 * x.cos(),
            Self::Flattop => {
                1.0 - 1.93 * x.cos() + 1.29 * (2.0 * x).cos() - 0.388 * (3.0 * x).cos()
                    + 0.028 * (4.0 * x).cos()
            }
        }
    }
}

/// A one-sided amplitude spectrum: a sine of amplitude A on a bin reads A.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin spacing, Hz (fs / FFT length, after zero-padding).
    pub resolution_hz: f64,
    /// The analysis resolution, Hz: fs / the window's length before zero-padding (padding
    /// interpolates between bins; it does not separate lines closer than this).
    pub window_resolution_hz: f64,
    /// Amplitude of bin k (at k · resolution), signal units.
    pub amplitude: Vec<f64>,
}

impl Spectrum {
    /// Frequency of bin k, Hz.
    pub fn frequency_hz(&self, k: usize) -> f64 {
        k as f64 * self.resolution_hz
    }
}

/// FFT plans, kept and reused across calls of the same length.
pub struct FftCache {
    real: RealFftPlanner<f64>,
    complex: FftPlanner<f64>,
    real_plans: HashMap<usize, Arc<dyn RealToComplex<f64>>>,
    forward: HashMap<usize, Arc<dyn Fft<f64>>>,
    inverse: HashMap<usize, Arc<dyn Fft<f64>>>,
    windows: HashMap<(Window, usize), Arc<[f64]>>,
    // Scratch buffers, kept between calls: large allocations cost page faults each time.
    real_buf: Vec<f64>,
    half_buf: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl Default for FftCache {
    fn default() -> Self {
        Self {
            real: RealFftPlanner::new(),
            complex: FftPlanner::new(),
            real_plans: HashMap::new(),
            forward: HashMap::new(),
            inverse: HashMap::new(),
            windows: HashMap::new(),
            real_buf: Vec::new(),
            half_buf: Vec::new(),
            scratch: Vec::new(),
        }
    }
}

impl std::fmt::Debug for FftCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FftCache")
            .field("lengths", &self.real_plans.keys().collect::<Vec<_>>())
            .finish()
    }
}

impl FftCache {
    fn real(&mut self, n: usize) -> Arc<dyn RealToComplex<f64>> {
        let planner = &mut self.real;
        self.real_plans
            .entry(n)
            .or_insert_with(|| planner.plan_fft_forward(n))
            .clone()
    }

    /// Forward complex FFT plan of length n.
    pub fn forward(&mut self, n: usize) -> Arc<dyn Fft<f64>> {
        self.complex_plan(n, FftDirection::Forward)
    }

    /// Inverse complex FFT plan of length n (unnormalised).
    pub fn inverse(&mut self, n: usize) -> Arc<dyn Fft<f64>> {
        self.complex_plan(n, FftDirection::Inverse)
    }

    fn complex_plan(&mut self, n: usize, direction: FftDirection) -> Arc<dyn Fft<f64>> {
        let planner = &mut self.complex;
        let cache = match direction {
            FftDirection::Forward => &mut self.forward,
            FftDirection::Inverse => &mut self.inverse,
        };
        cache
            .entry(n)
            .or_insert_with(|| planner.plan_fft(n, direction))
            .clone()
    }

    /// Window coefficients of length n, computed once per (window, length).
    fn window(&mut self, window: Window, n: usize) -> Arc<[f64]> {
        self.windows
            .entry((window, n))
            .or_insert_with(|| (0..n).map(|i| window.at(i, n)).collect())
            .clone()
    }

    /// Amplitude spectrum of `x` sampled at `fs_hz`, zero-padded to at least `min_len`
    /// points (0 = no padding). Amplitude-correct for the window's coherent gain.
    pub fn amplitude_spectrum(
        &mut self,
        x: &[f64],
        fs_hz: f64,
        window: Window,
        min_len: usize,
    ) -> Spectrum {
        let n = x.len();
        let len = n.max(min_len).max(2);
        let plan = self.real(len);
        let coeffs = self.window(window, n);
        self.real_buf.clear();
        self.real_buf.resize(len, 0.0);
        let mut gain = 0.0;
        for ((dst, &v), &w) in self.real_buf.iter_mut().zip(x).zip(coeffs.iter()) {
            gain += w;
            *dst = v * w;
        }
        self.forward_real(&plan);
        let out = &self.half_buf;
        let scale = if gain > 0.0 { 2.0 / gain } else { 0.0 };
        let last = len / 2;
        let amplitude = out
            .iter()
            .enumerate()
            .map(|(k, c)| {
                // DC (and Nyquist for even lengths) appear once, not twice.
                let once = k == 0 || (len.is_multiple_of(2) && k == last);
                c.norm_sqr().sqrt() * if once { scale / 2.0 } else { scale }
            })
            .collect();
        Spectrum {
            resolution_hz: fs_hz / len as f64,
            window_resolution_hz: fs_hz / n.max(1) as f64,
            amplitude,
        }
    }

    /// Real forward FFT of `real_buf` into `half_buf`.
    fn forward_real(&mut self, plan: &Arc<dyn RealToComplex<f64>>) {
        self.half_buf
            .resize(plan.complex_len(), Complex64::new(0.0, 0.0));
        self.scratch
            .resize(plan.get_scratch_len(), Complex64::new(0.0, 0.0));
        plan.process_with_scratch(&mut self.real_buf, &mut self.half_buf, &mut self.scratch)
            .expect("buffer lengths come from the plan");
    }

    /// Analytic signal x + i H\[x\] by FFT (negative frequencies zeroed, positive doubled).
    pub fn analytic(&mut self, x: &[f64]) -> Vec<Complex64> {
        let mut out = Vec::new();
        self.analytic_into(x, &mut out);
        out
    }

    /// [`Self::analytic`] into a caller's buffer: a real forward FFT, then one complex
    /// inverse FFT.
    pub fn analytic_into(&mut self, x: &[f64], out: &mut Vec<Complex64>) {
        let n = x.len();
        out.clear();
        if n < 2 {
            out.extend(x.iter().map(|&v| Complex64::new(v, 0.0)));
            return;
        }
        let plan = self.real(n);
        self.real_buf.clear();
        self.real_buf.extend_from_slice(x);
        self.forward_real(&plan);
        let scale = 1.0 / n as f64;
        out.resize(n, Complex64::new(0.0, 0.0));
        for (k, (dst, c)) in out.iter_mut().zip(&self.half_buf).enumerate() {
            let once = k == 0 || (n.is_multiple_of(2) && k == n / 2);
            *dst = c * if once { scale } else { 2.0 * scale };
        }
        let inverse = self.inverse(n);
        self.scratch
            .resize(inverse.get_inplace_scratch_len(), Complex64::new(0.0, 0.0));
        inverse.process_with_scratch(out, &mut self.scratch);
    }
}
