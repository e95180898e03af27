//! The spectrum and the envelope spectrum in carrier orders (the *orders* view): the
//! newest whole revolutions resampled at constant carrier angle, as `analyze --orders`.

use super::super::plots;
use super::super::request::Requests;
use super::super::state::State;
use crate::signal::diagnose::OrderPeak;

/// Which of the two order spectra.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Which {
    /// The order spectrum.
    Spectrum,
    /// The order envelope spectrum.
    Envelope,
}

/// Draws the order spectrum or the order envelope spectrum of the newest outcome.
pub(super) fn show(ui: &mut egui::Ui, state: &State, which: Which) -> Requests {
    let pending = "Order spectra appear with the next analysis.";
    let Some(o) = state.outcome.as_ref() else {
        ui.label(pending);
        return Requests::new();
    };
    let d = match &o.run.diagnostics {
        Some(Ok(d)) => d,
        Some(Err(e)) => {
            ui.colored_label(super::ERROR, format!("orders: {e}"));
            return Requests::new();
        }
        None => {
            ui.label(pending);
            return Requests::new();
        }
    };
    // An outcome from before the view was switched on has none yet.
    let (Some(spectrum), Some(envelope)) = (&d.order_spectrum, &d.order_envelope) else {
        ui.label(pending);
        return Requests::new();
    };
    if let Some(Some(Err(e))) = o.measured.as_ref().map(|t| &t.diagnostics) {
        ui.colored_label(super::ERROR, format!("measured record, orders: {e}"));
    }
    let healthy = super::diag(o.healthy.as_ref());
    let measured = super::diag(o.measured.as_ref());
    let name = state.measured.as_ref().map_or("", |m| m.name.as_str());
    let marked = |p: &[OrderPeak]| -> Vec<[f64; 2]> {
        p.iter()
            .filter(|p| p.label.is_some())
            .map(|p| [p.order, p.amplitude])
            .collect()
    };
    let clean = crate::signal::orders::PASS_FRACTION * d.samples_per_rev as f64 / 2.0;
    let (id, shown, of_healthy, of_measured, peaks, max_x, y_label) = match which {
        Which::Spectrum => {
            ui.label(format!(
                "Order spectrum of the newest {} whole carrier revolutions (resolution 1/{} order; alias-free to order {clean:.0})",
                d.revolutions, d.revolutions
            ));
            (
                "order spectrum",
                spectrum,
                healthy.and_then(|x| x.order_spectrum.as_ref()),
                measured.and_then(|x| x.order_spectrum.as_ref()),
                &d.order_spectrum_peaks,
                // At most 0.8 × the Nyquist order: above it the resampler's transition
                // band may fold aliases in (as analyze and the recorder, which stop there).
                (state.live.spectrum_max_hz / (state.carrier_rpm() / 60.0)).min(clean),
                "|S| (m/s²)",
            )
        }
        Which::Envelope => {
            let [lo, hi] = d.order_band.unwrap_or([0.0, 0.0]);
            ui.label(format!(
                "Order envelope spectrum, band {lo:.1}–{hi:.1} orders"
            ));
            (
                "order envelope",
                envelope,
                healthy.and_then(|x| x.order_envelope.as_ref()),
                measured.and_then(|x| x.order_envelope.as_ref()),
                &d.order_envelope_peaks,
                envelope.resolution_hz * envelope.amplitude.len().saturating_sub(1) as f64,
                "|E| (m/s²)",
            )
        }
    };
    let h = super::plot_height(ui);
    plots::SpectrumPlot {
        id,
        spectrum: shown,
        healthy: of_healthy,
        measured: of_measured.map(|x| (name, x)),
        cursors: &state.loaded.diagnostics.cursors,
        marked: marked(peaks),
        min_x: 0.0,
        max_x,
        x_label: "carrier order",
        y_label,
        run_label: state.run_label(),
        highlight: None,
    }
    .show(ui, h);
    Requests::new()
}
