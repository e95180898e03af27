//! The angle-domain diagnostics of issue 13 in one call: order tracking, order spectrum
//! and order envelope spectrum, TSA and its decomposition, planet separation and the
//! condition indicators, for `analyze`, the sweep and the recorder alike.

use serde::Serialize;

use super::angle::CarrierAngle;
use super::indicators::{Indicators, na4_run};
use super::orders::{AngleSignal, OrderResampler, PASS_FRACTION};
pub use super::separation::SeparationOptions;
use super::separation::separate;
use super::tsa::{TsaOrders, TsaParts, average};
use super::{Analyzer, BandChoice, Cursor, Peak, SignalError, Spectrum, Window, find_peaks};

/// What to compute and how.
#[derive(Debug, Clone, PartialEq)]
pub struct DiagnosticsOptions {
    /// Samples per carrier revolution of the order-tracked signal.
    pub samples_per_rev: usize,
    /// Order spectrum and order envelope spectrum.
    pub orders: bool,
    /// TSA (and its decomposition).
    pub tsa: bool,
    /// Condition indicators of the TSA (and of each planet's average).
    pub indicators: bool,
    /// The orders the TSA decomposition removes (mesh_bin = z_r).
    pub tsa_orders: TsaOrders,
    /// Envelope band, in orders (`Auto`: the kurtogram of the angle-domain signal).
    pub order_band: BandChoice,
    /// Butterworth prototype order of the envelope band-pass.
    pub filter_order: usize,
    /// Order envelope spectrum searched up to this order.
    pub envelope_max_order: f64,
    /// The spectra's window.
    pub window: Window,
    /// Peaks reported per spectrum.
    pub peaks: usize,
    /// Cursors in orders (frequencies at f_c = 1 Hz), for the labels.
    pub cursors: Vec<Cursor>,
    /// Planet separation, when asked for (the mesh grid is chosen by [`diagnose`]).
    pub separation: Option<SeparationOptions>,
    /// NA4 over a run history: the whole revolutions cut into this many consecutive
    /// records (each of ⌊revolutions / records⌋, at least 3), NA4 of each normalised by
    /// the records up to it ([`na4_run`]); 1: none.
    pub na4_records: usize,
}

impl DiagnosticsOptions {
    /// Orders, TSA and indicators at `samples_per_rev`, the TSA decomposed around mesh
    /// order `ring_teeth` ([`TsaOrders::standard`]), the order envelope band by the
    /// kurtogram below 0.8 × the Nyquist order, searched to order 30, Hann, 10 peaks,
    /// labelled with `cursors` (in orders); no planet separation.
    pub fn all(samples_per_rev: usize, ring_teeth: u32, cursors: Vec<Cursor>) -> Self {
        Self {
            samples_per_rev,
            orders: true,
            tsa: true,
            indicators: true,
            tsa_orders: TsaOrders::standard(ring_teeth as usize),
            order_band: BandChoice::Auto.within(PASS_FRACTION * samples_per_rev as f64 / 2.0),
            filter_order: 4,
            envelope_max_order: 30.0,
            window: Window::Hann,
            peaks: 10,
            cursors,
            separation: None,
            na4_records: 1,
        }
    }
}

/// A peak of an order spectrum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrderPeak {
    /// The peak's carrier order.
    pub order: f64,
    /// Its amplitude, in the signal's unit.
    pub amplitude: f64,
    /// The nearest cursor within the tolerance, if any.
    pub label: Option<String>,
}

impl From<Peak> for OrderPeak {
    fn from(p: Peak) -> Self {
        Self {
            order: p.hz,
            amplitude: p.amplitude,
            label: p.label,
        }
    }
}

/// One planet's separated average.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanetDiagnostics {
    /// The planet, 1-based.
    pub planet: usize,
    /// Passes of the planet under the sensor window that went into the average.
    pub passes: usize,
    /// The average (z_p × samples per mesh samples, one planet revolution relative to the
    /// carrier) and its decomposition (mesh order z_p).
    pub parts: TsaParts,
    /// The condition indicators of the average, when asked for.
    pub indicators: Option<Indicators>,
}

/// Everything [`diagnose`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostics {
    /// Samples per carrier revolution of the order-tracked signal.
    pub samples_per_rev: usize,
    /// Whole carrier revolutions in the order-tracked signal.
    pub revolutions: usize,
    /// Amplitude vs order (resolution 1/revolutions).
    pub order_spectrum: Option<Spectrum>,
    /// The order spectrum's strongest peaks, labelled.
    pub order_spectrum_peaks: Vec<OrderPeak>,
    /// Envelope band used, orders.
    pub order_band: Option<[f64; 2]>,
    /// The order envelope spectrum's strongest peaks, labelled.
    pub order_envelope_peaks: Vec<OrderPeak>,
    /// Order envelope spectrum up to [`DiagnosticsOptions::envelope_max_order`].
    pub order_envelope: Option<Spectrum>,
    /// The synchronous average over the whole revolutions and its decomposition.
    pub tsa: Option<TsaParts>,
    /// The condition indicators of the TSA, when asked for.
    pub tsa_indicators: Option<Indicators>,
    /// NA4 of each record of the run history (see [`DiagnosticsOptions::na4_records`])
    /// and the revolutions in each; empty for one record.
    pub na4_run: Vec<f64>,
    /// Revolutions in each record of `na4_run`.
    pub revolutions_per_record: usize,
    /// Samples per mesh period (of the separation's mesh grid).
    pub samples_per_mesh: usize,
    /// Each planet's separated average, when planet separation was asked for.
    pub planets: Vec<PlanetDiagnostics>,
}

/// The diagnostics of `x`, whose carrier angle is `angle`.
pub fn diagnose(
    analyzer: &mut Analyzer,
    resampler: &OrderResampler,
    x: &[f64],
    angle: &CarrierAngle,
    o: &DiagnosticsOptions,
) -> Result<Diagnostics, SignalError> {
    let spr = o.samples_per_rev;
    let tracked = resampler.resample(x, angle, spr as f64)?;
    let (whole, revolutions) = tracked.whole_revolutions();
    let mut d = Diagnostics {
        samples_per_rev: spr,
        revolutions,
        order_spectrum: None,
        order_spectrum_peaks: Vec::new(),
        order_band: None,
        order_envelope_peaks: Vec::new(),
        order_envelope: None,
        tsa: None,
        tsa_indicators: None,
        na4_run: Vec::new(),
        revolutions_per_record: 0,
        samples_per_mesh: 0,
        planets: Vec::new(),
    };
    if o.orders {
        if revolutions < 1 {
            return Err(SignalError::Revolutions { got: 0, need: 1 });
        }
        // Above 0.8 × the Nyquist order the resampler's transition band may fold content
        // back: no peak is reported there.
        let clean = PASS_FRACTION * spr as f64 / 2.0;
        let spectrum = analyzer.spectrum(whole, spr as f64, o.window, 0);
        d.order_spectrum_peaks = find_peaks(&spectrum, 0.5, clean, o.peaks, &o.cursors)
            .into_iter()
            .map(OrderPeak::from)
            .collect();
        let (band, _) = analyzer.band(whole, spr as f64, o.order_band)?;
        let mut env =
            analyzer.envelope_spectrum(whole, spr as f64, band, o.filter_order, o.window, 0)?;
        let keep = ((o.envelope_max_order / env.resolution_hz).floor() as usize + 1)
            .min(env.amplitude.len());
        env.amplitude.truncate(keep);
        d.order_envelope_peaks = find_peaks(&env, 0.5, o.envelope_max_order, o.peaks, &o.cursors)
            .into_iter()
            .map(OrderPeak::from)
            .collect();
        d.order_band = Some(band);
        d.order_spectrum = Some(spectrum);
        d.order_envelope = Some(env);
    }
    if o.tsa || o.indicators {
        let parts = TsaParts::of(average(whole, spr)?, o.tsa_orders);
        d.tsa_indicators = o
            .indicators
            .then(|| Indicators::of(&parts, o.tsa_orders.mesh_bin));
        d.tsa = Some(parts);
        if o.indicators && o.na4_records > 1 {
            let per = revolutions / o.na4_records;
            if per < 3 {
                return Err(SignalError::Records {
                    records: o.na4_records,
                    revolutions,
                    max: (revolutions / 3).max(1),
                });
            }
            let residuals = whole
                .chunks_exact(per * spr)
                .take(o.na4_records)
                .map(|record| Ok(TsaParts::of(average(record, spr)?, o.tsa_orders).residual))
                .collect::<Result<Vec<_>, SignalError>>()?;
            let records: Vec<&[f64]> = residuals.iter().map(Vec::as_slice).collect();
            d.na4_run = na4_run(&records);
            d.revolutions_per_record = per;
        }
    }
    if let Some(s) = &o.separation {
        // The mesh grid keeps the carrier grid's resolution: the same samples per mesh
        // period as spr / z_r (at least 4).
        let m = (spr as f64 / s.mesh_order).round().max(4.0) as usize;
        let grid = resampler.resample(x, angle, m as f64 * s.mesh_order)?;
        d.samples_per_mesh = m;
        d.planets = separate_planets(&grid, s, m, o)?;
    }
    Ok(d)
}

fn separate_planets(
    grid: &AngleSignal,
    s: &SeparationOptions,
    m: usize,
    o: &DiagnosticsOptions,
) -> Result<Vec<PlanetDiagnostics>, SignalError> {
    let orders = TsaOrders {
        mesh_bin: s.planet_teeth as usize,
        ..o.tsa_orders
    };
    Ok(separate(grid, s, m)?
        .into_iter()
        .map(|p| {
            let parts = TsaParts::of(p.average, orders);
            PlanetDiagnostics {
                planet: p.planet,
                passes: p.passes,
                indicators: o
                    .indicators
                    .then(|| Indicators::of(&parts, orders.mesh_bin)),
                parts,
            }
        })
        .collect())
}
