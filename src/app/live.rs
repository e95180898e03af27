//! The options that apply at once, without a new run: what the plots span, which views
//! are on, the simulation's pace. The control panel, a lesson's `[view]` and the keys edit
//! them; the views read them.

/// Analysis and view options that apply immediately.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiveOptions {
    /// Time plots' span, s.
    pub time_span_s: f64,
    /// Spectrum shown from, Hz (a zoom onto the mesh lines' sidebands).
    pub spectrum_min_hz: f64,
    /// Spectrum shown up to, Hz.
    pub spectrum_max_hz: f64,
    /// Envelope spectrum up to, Hz.
    pub envelope_max_hz: f64,
    /// Show the frame-time overlay (off by default: it covers part of the envelope
    /// spectrum; the controls' checkbox turns it on).
    pub debug_overlay: bool,
    /// Draw the plots' legends (off by default: egui_plot draws them over the curves;
    /// the captions name the colours).
    pub legends: bool,
    /// Show the spectrogram panel (switched on by a run-up).
    pub spectrogram: bool,
    /// The spectra in carrier orders (order-tracked).
    pub orders: bool,
    /// The TSA plot (and the planets' averages when separated).
    pub tsa: bool,
    /// Carrier revolutions the orders and TSA views take, newest first.
    pub revolutions: f64,
    /// With the healthy twin compared: the waveform and the Hz spectra show the residual
    /// (the run minus the twin), the fault's signature alone.
    pub residual: bool,
    /// The simulation held to at most this many × real time (None: as fast as it goes).
    pub pace_x: Option<f64>,
}

impl Default for LiveOptions {
    fn default() -> Self {
        Self {
            time_span_s: 0.02,
            spectrum_min_hz: 0.0,
            spectrum_max_hz: 5000.0,
            envelope_max_hz: 100.0,
            debug_overlay: false,
            legends: false,
            spectrogram: false,
            orders: false,
            tsa: false,
            revolutions: super::diagnostics::DEFAULT_REVOLUTIONS,
            residual: false,
            pace_x: None,
        }
    }
}
