//! The plot column of the explorer: mesh stiffness and sensor waveform over the time
//! window, the spectrogram, the spectrum and envelope spectrum (in Hz, or in carrier
//! orders with the *orders* view), and the TSA views.

use super::analysis::TraceOutcome;
use super::export::PlotId;
use super::{Explorer, plots, tsa_plot};
use crate::mesh::MeshKind;
use crate::signal::diagnose::Diagnostics;
use crate::signal::{Analysis, Spectrum};

const ERROR: egui::Color32 = egui::Color32::from_rgb(255, 110, 110);

/// Where a plot was drawn: from `top` (the cursor's y before it) to the cursor's y after
/// it, across the column (the *Export* menu's PNG of a plot).
fn drawn(ui: &egui::Ui, top: f32) -> egui::Rect {
    egui::Rect::from_x_y_ranges(ui.max_rect().x_range(), top..=ui.cursor().min.y)
}

/// The diagnostics of a trace, when they were computed and succeeded.
fn diag(t: Option<&TraceOutcome>) -> Option<&Diagnostics> {
    t?.diagnostics.as_ref()?.as_ref().ok()
}

impl Explorer {
    pub(super) fn plots(&mut self, ui: &mut egui::Ui, height: f32) {
        plots::set_legends(ui.ctx(), self.live.legends);
        // Four plots (five with the spectrogram, one or two more with the TSA views) and
        // their captions (about 22 points each) share the height.
        let tsa_plots = if !self.live.tsa {
            0.0
        } else if self.loaded.diagnostics.separation.is_some() {
            2.0
        } else {
            1.0
        };
        let plots = if self.live.spectrogram { 5.0 } else { 4.0 } + tsa_plots;
        // With the TSA views the column scrolls (see `central`): plots stay readable.
        let min_h = if self.live.tsa { 130.0 } else { 80.0 };
        let h = ((height - plots * 22.0 - 24.0) / plots).max(min_h);
        let window = self.time_window();
        let compare = self.applied.compare_healthy && !self.loaded.mesh.faults.is_empty();
        // The healthy twin is drawn over the first planet whose meshes a fault changes.
        let faulty = (0..self.loaded.gs().planet_count()).find(|&p| {
            self.loaded.mesh.is_faulted(MeshKind::Sun, p)
                || self.loaded.mesh.is_faulted(MeshKind::Ring, p)
        });
        let shown = self.shown_time_s();
        let colours: Vec<String> = (0..self.loaded.gs().planet_count())
            .map(|p| {
                let names = plots::PLANET_COLOR_NAMES;
                format!("{} {}", p + 1, names[p % names.len()])
            })
            .collect();
        ui.label(format!(
            "Mesh stiffness (Fig. 3) of planet {}: sun–planet solid, ring–planet dashed, faulted meshes thick{}",
            colours.join(", "),
            if compare { ", healthy twin grey" } else { "" }
        ));
        let n = self.loaded.gs().planet_count();
        let affected: Vec<bool> = [MeshKind::Sun, MeshKind::Ring]
            .into_iter()
            .flat_map(|k| (0..n).map(move |p| (k, p)))
            .map(|(k, p)| self.loaded.mesh.is_faulted(k, p))
            .collect();
        let top = ui.cursor().min.y;
        let a = plots::stiffness(
            ui,
            (&self.history, &mut self.plot_cache),
            window,
            shown,
            faulty.filter(|_| compare),
            &affected,
            h,
        );
        self.plot_rects[PlotId::Stiffness as usize] = Some(drawn(ui, top));
        let residual = compare && self.live.residual;
        let sensor = match (residual, self.loaded.gs().sensor.model) {
            (true, _) => "Residual: the run minus its healthy twin (the fault's signature)",
            (_, crate::gearset::SensorModel::TransferPath) => "Housing sensor (transfer path)",
            _ => "Ring sensor (Fig. 7)",
        };
        let key = match (residual, compare, self.measured.is_some()) {
            (true, ..) => "",
            (_, true, true) => ": blue, healthy twin grey, measured record white",
            (_, true, false) => ": blue, healthy twin grey",
            (_, false, true) => ": blue, measured record white",
            _ => "",
        };
        ui.label(format!("{sensor}{key}; the playhead red"));
        let top = ui.cursor().min.y;
        let b = plots::waveform(
            ui,
            (&self.history, &mut self.plot_cache),
            window,
            shown,
            (compare, residual),
            self.measured.as_ref(),
            h,
        );
        self.plot_rects[PlotId::Waveform as usize] = Some(drawn(ui, top));
        self.hover_s = a.hover_s.or(b.hover_s);
        if let Some(t) = a.clicked_s.or(b.clicked_s) {
            let pose_span = self.history.pose_span_s();
            self.playback.seek(t, pose_span);
        }
        if self.live.spectrogram {
            if self.spectrogram_stale {
                if let Some(f) = self
                    .latest_analysis
                    .as_ref()
                    .and_then(|o| o.spectrogram.as_ref())
                {
                    self.spectrogram.update(ui.ctx(), f, self.applied.run_up);
                }
                self.spectrogram_stale = false;
            }
            ui.label(if self.applied.run_up {
                "Spectrogram of the newest 4 s against carrier speed, mesh orders k f_m (Campbell)"
            } else {
                "Spectrogram of the newest 4 s (dB re its largest cell)"
            });
            self.spectrogram.show(ui, h, self.loaded.gs().teeth.ring);
        }
        self.spectra(ui, h);
        if self.live.tsa {
            self.tsa_views(ui, h);
        }
    }

    /// The spectrum and envelope spectrum of the newest window, in Hz or (with the
    /// orders view) in carrier orders.
    fn spectra(&mut self, ui: &mut egui::Ui, h: f32) {
        // Not drawn in Hz (no analysis yet, the orders view): nothing to take a PNG of.
        self.plot_rects[PlotId::Spectrum as usize] = None;
        self.plot_rects[PlotId::Envelope as usize] = None;
        let Some(o) = self.latest_analysis.as_ref() else {
            ui.label("Spectra appear once a tenth of the analysis window has been simulated.");
            return;
        };
        let measured_name = self.measured.as_ref().map_or("", |m| m.name.as_str());
        if self.live.orders {
            return self.order_spectra(ui, o, measured_name, h);
        }
        let shown = match o.hz_traces(self.live.residual) {
            Ok(t) => t,
            Err(e) => {
                ui.colored_label(ERROR, format!("analysis: {e}"));
                return;
            }
        };
        let (an, healthy, measured) = (shown.main, shown.healthy, shown.measured);
        let residual = shown.residual;
        let run_label = if residual {
            "faulty − healthy"
        } else {
            self.run_label()
        };
        if let Some(Err(e)) = o.measured.as_ref().map(|t| &t.analysis) {
            ui.colored_label(ERROR, format!("measured record: {e}"));
        }
        let of_run = o.run.analysis.as_ref().map_or(f64::NAN, |a| a.stats.rms);
        ui.label(if residual {
            format!(
                "Spectrum of the residual (run − healthy twin), newest {:.2} s · RMS {:.4} m/s² ({:.2} % of the run's {:.3})",
                an.n_samples as f64 / an.fs_hz,
                an.stats.rms,
                100.0 * an.stats.rms / of_run,
                of_run
            )
        } else {
            format!(
                "Spectrum (Fig. 8) of the newest {:.2} s · RMS {:.3} m/s²{}",
                an.n_samples as f64 / an.fs_hz,
                an.stats.rms,
                measured.map_or_else(String::new, |m| format!(" (measured {:.3})", m.stats.rms))
            )
        });
        // The colours, as the legends (off by default) would name them.
        let mut key = vec![format!("{run_label} blue")];
        key.extend(healthy.map(|_| "healthy twin grey".to_string()));
        key.extend(measured.map(|_| "measured white".to_string()));
        key.push("labelled peaks red".into());
        key.extend(
            self.highlight
                .as_ref()
                .map(|c| format!("lesson's {} green", c.label)),
        );
        ui.label(egui::RichText::new(key.join(", ")).small());
        let plot = |ui: &mut egui::Ui,
                    id,
                    pick: fn(&Analysis) -> &Spectrum,
                    peaks,
                    [min_x, max_x]: [f64; 2],
                    y_label| {
            let top = ui.cursor().min.y;
            plots::SpectrumPlot {
                id,
                spectrum: pick(an),
                healthy: healthy.map(pick),
                measured: measured.map(|x| (measured_name, pick(x))),
                cursors: &an.cursors,
                marked: plots::labelled(peaks),
                min_x,
                max_x,
                x_label: "f (Hz)",
                y_label,
                run_label,
                highlight: self.highlight.as_ref(),
            }
            .show(ui, h);
            drawn(ui, top)
        };
        let spectrum: fn(&Analysis) -> &Spectrum = |a| &a.spectrum;
        let envelope: fn(&Analysis) -> &Spectrum = |a| &a.envelope;
        let at_spectrum = plot(
            ui,
            "spectrum",
            spectrum,
            &an.spectrum_peaks,
            [self.live.spectrum_min_hz, self.live.spectrum_max_hz],
            "|S| (m/s²)",
        );
        ui.label(format!(
            "Envelope spectrum (Fig. 9), band {:.0}–{:.0} Hz",
            an.band_hz[0], an.band_hz[1]
        ));
        let at_envelope = plot(
            ui,
            "envelope",
            envelope,
            &an.envelope_peaks,
            [0.0, self.live.envelope_max_hz],
            "|E| (m/s²)",
        );
        self.plot_rects[PlotId::Spectrum as usize] = Some(at_spectrum);
        self.plot_rects[PlotId::Envelope as usize] = Some(at_envelope);
    }

    /// The run's name in the spectra's legends.
    fn run_label(&self) -> &'static str {
        if self.loaded.mesh.faults.is_empty() {
            "run"
        } else {
            "faulty run"
        }
    }

    /// The order spectrum and order envelope spectrum of the newest revolutions.
    fn order_spectra(&self, ui: &mut egui::Ui, o: &super::analysis::Outcome, name: &str, h: f32) {
        let d = match &o.run.diagnostics {
            Some(Ok(d)) => d,
            Some(Err(e)) => {
                ui.colored_label(ERROR, format!("orders: {e}"));
                return;
            }
            None => {
                ui.label("Order spectra appear with the next analysis.");
                return;
            }
        };
        // An outcome from before the view was switched on has none yet.
        let (Some(spectrum), Some(envelope)) = (&d.order_spectrum, &d.order_envelope) else {
            ui.label("Order spectra appear with the next analysis.");
            return;
        };
        if let Some(Some(Err(e))) = o.measured.as_ref().map(|t| &t.diagnostics) {
            ui.colored_label(ERROR, format!("measured record, orders: {e}"));
        }
        let healthy = diag(o.healthy.as_ref());
        let measured = diag(o.measured.as_ref());
        let rpm = self
            .history
            .mean_carrier_rpm(4000)
            .unwrap_or(self.applied.set_speed_rpm);
        let cursors = &self.loaded.diagnostics.cursors;
        let marked = |p: &[crate::signal::diagnose::OrderPeak]| -> Vec<[f64; 2]> {
            p.iter()
                .filter(|p| p.label.is_some())
                .map(|p| [p.order, p.amplitude])
                .collect()
        };
        let clean = crate::signal::orders::PASS_FRACTION * d.samples_per_rev as f64 / 2.0;
        ui.label(format!(
            "Order spectrum of the newest {} whole carrier revolutions (resolution 1/{} order; alias-free to order {clean:.0})",
            d.revolutions, d.revolutions
        ));
        plots::SpectrumPlot {
            id: "order spectrum",
            spectrum,
            healthy: healthy.and_then(|x| x.order_spectrum.as_ref()),
            measured: measured.and_then(|x| Some((name, x.order_spectrum.as_ref()?))),
            cursors,
            marked: marked(&d.order_spectrum_peaks),
            // At most 0.8 × the Nyquist order: above it the resampler's transition band
            // may fold aliases in (as analyze and the recorder, which stop there too).
            min_x: 0.0,
            max_x: (self.live.spectrum_max_hz / (rpm / 60.0)).min(clean),
            x_label: "carrier order",
            y_label: "|S| (m/s²)",
            run_label: self.run_label(),
            highlight: None,
        }
        .show(ui, h);
        let [lo, hi] = d.order_band.unwrap_or([0.0, 0.0]);
        ui.label(format!(
            "Order envelope spectrum, band {lo:.1}–{hi:.1} orders"
        ));
        plots::SpectrumPlot {
            id: "order envelope",
            spectrum: envelope,
            healthy: healthy.and_then(|x| x.order_envelope.as_ref()),
            measured: measured.and_then(|x| Some((name, x.order_envelope.as_ref()?))),
            cursors,
            marked: marked(&d.order_envelope_peaks),
            min_x: 0.0,
            max_x: envelope.resolution_hz * envelope.amplitude.len().saturating_sub(1) as f64,
            x_label: "carrier order",
            y_label: "|E| (m/s²)",
            run_label: self.run_label(),
            highlight: None,
        }
        .show(ui, h);
    }

    /// The carrier TSA and, when separated, the planets' averages.
    fn tsa_views(&self, ui: &mut egui::Ui, h: f32) {
        let Some(o) = self.latest_analysis.as_ref() else {
            return;
        };
        match &o.run.diagnostics {
            // An outcome from before the view was switched on has no TSA yet.
            Some(Ok(d)) if d.tsa.is_none() => {
                ui.label("The TSA appears with the next analysis.");
            }
            Some(Ok(d)) => {
                let name = self.measured.as_ref().map_or("", |m| m.name.as_str());
                let t = tsa_plot::TsaTraces {
                    run: d,
                    healthy: diag(o.healthy.as_ref()),
                    measured: diag(o.measured.as_ref()).map(|m| (name, m)),
                };
                if let Some(Some(Err(e))) = o.measured.as_ref().map(|t| &t.diagnostics) {
                    ui.colored_label(ERROR, format!("measured record, TSA: {e}"));
                }
                tsa_plot::carrier(ui, t, h);
                tsa_plot::planets(ui, t, h);
            }
            Some(Err(e)) => {
                ui.colored_label(ERROR, format!("TSA: {e}"));
            }
            None => {
                ui.label("The TSA appears with the next analysis.");
            }
        }
    }
}
