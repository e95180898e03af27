//! The recording's final analysis (`analysis/*`): spectra, envelope, spectrogram, and the
//! order spectrum and TSA of the order-tracked signal.

use super::{RecordError, Recorder, SPECTROGRAM_MAX_HZ, rr, send_static};
use crate::gearset::Kinematics;
use crate::signal::angle::CarrierAngle;
use crate::signal::diagnose::{DiagnosticsOptions, diagnose};
use crate::signal::indicators::Indicators;
use crate::signal::orders::{OrderResampler, PASS_FRACTION, default_samples_per_rev};
use crate::signal::stft::{StftOptions, spectrogram};
use crate::signal::{AnalysisOptions, Analyzer, cursors, line_value};

/// A bar chart at `path`: amplitudes `v` over the abscissa `f`, in colour `rgb`.
fn chart(
    rec: &rerun::RecordingStream,
    path: &str,
    (f, v): (Vec<f64>, Vec<f64>),
    rgb: (u8, u8, u8),
) -> Result<(), RecordError> {
    let bars = rerun::BarChart::new(v)
        .with_abscissa(f)
        .with_color(rerun::Color::from_rgb(rgb.0, rgb.1, rgb.2));
    send_static(rec, path, &bars)
}

/// Table rows `| x | amplitude | label |` of labelled peaks.
fn peak_rows<'a>(md: &mut String, peaks: impl Iterator<Item = (f64, f64, &'a Option<String>)>) {
    for (x, amplitude, label) in peaks {
        md.push_str(&format!(
            "| {x:.3} | {amplitude:.4e} | {} |\n",
            label.as_deref().unwrap_or("")
        ));
    }
}

impl Recorder {
    /// `analysis/spectrogram`: the STFT of the analysed window as a tensor of shape
    /// [frames, bins] (dims `time_frame`, `frequency_bin`; amplitude, m/s²), up to
    /// [`SPECTROGRAM_MAX_HZ`] or the Nyquist frequency; `analysis/spectrogram_axes`
    /// gives frame i's centre time and bin k's frequency.
    fn log_spectrogram(&self) -> Result<(), RecordError> {
        let n = self.analysed.len();
        // 4096-point segments (0.1 s at 40 kHz), shorter for short windows; at most
        // about 1000 frames.
        let segment = (n / 4).clamp(256, 4096).next_power_of_two().min(n);
        let hop_at_most = (n / 1000).max(segment / 4);
        let opts = StftOptions {
            segment,
            overlap: 1.0 - hop_at_most as f64 / segment as f64,
            window: crate::signal::Window::Hann,
        };
        let fmax = SPECTROGRAM_MAX_HZ.min(self.fs_hz / 2.0);
        let sg = spectrogram(&self.analysed, self.fs_hz, &opts, Some(fmax)).map_err(rr)?;
        let frames = sg.times_s.len();
        let data = rerun::datatypes::TensorData::new(
            vec![frames as u64, sg.bins as u64],
            rerun::datatypes::TensorBuffer::F32(sg.amplitude.clone().into()),
        );
        send_static(
            &self.rec,
            "analysis/spectrogram",
            &rerun::Tensor::new(data).with_dim_names(["time_frame", "frequency_bin"]),
        )?;
        let t0 = self.opts.analyze_from_s;
        let md = format!(
            "## analysis/spectrogram axes\n\nShape [{frames}, {}] (time_frame, frequency_bin), amplitude in m/s² (a sine of amplitude A on a bin reads A).\n\n- frame i: centre time {:.6} + i × {:.6} s (segments of {segment} samples, Hann, hop {} samples)\n- bin k: k × {:.4} Hz, up to {fmax} Hz\n",
            sg.bins,
            t0 + sg.times_s.first().copied().unwrap_or(0.0),
            sg.hop as f64 / self.fs_hz,
            sg.hop,
            sg.resolution_hz
        );
        send_static(
            &self.rec,
            "analysis/spectrogram_axes",
            &rerun::TextDocument::from_markdown(md),
        )
    }

    pub(super) fn log_analysis(&self) -> Result<(), RecordError> {
        let rpm = self.analysed_rpm / self.analysed.len() as f64;
        let k = Kinematics::new(&self.gs, rpm)
            .at_model_mesh_rate(&self.gs)
            .with_faulty_central(self.faulty_central);
        let opts = AnalysisOptions {
            band: self
                .opts
                .band
                .within(self.gs.sensor.pass_band_hz(self.fs_hz)),
            kinematics: Some(k),
            peaks: 12,
            ..AnalysisOptions::default()
        };
        let a = Analyzer::default()
            .analyze(&self.analysed, self.fs_hz, &opts)
            .map_err(rr)?;
        let bars = |s: &crate::signal::Spectrum, max_hz: f64| -> (Vec<f64>, Vec<f64>) {
            s.amplitude
                .iter()
                .enumerate()
                .map(|(i, &v)| (s.frequency_hz(i), v))
                .take_while(|p| p.0 <= max_hz)
                .unzip()
        };
        let chart = |path: &str, bars, rgb| chart(&self.rec, path, bars, rgb);
        self.log_spectrogram()?;
        chart(
            "analysis/spectrum",
            bars(&a.spectrum, self.fs_hz / 2.0),
            (31, 119, 180),
        )?;
        chart(
            "analysis/envelope_spectrum",
            bars(&a.envelope, opts.envelope_max_hz),
            (214, 39, 40),
        )?;
        let wanted = [
            "f_c", "2f_c", "f_s", "f_p", "2f_p", "3f_p", "f_p-f_c", "f_p+f_c",
        ];
        // Only resolved lines become bars; the others are named in analysis/peaks.
        let mut unresolved = Vec::new();
        let cursors = a
            .cursors
            .iter()
            .filter(|c| wanted.contains(&c.label.as_str()) && c.hz <= opts.envelope_max_hz)
            .filter_map(|c| {
                let v = line_value(&a.envelope, c.hz, &c.label, &a.cursors);
                unresolved.extend(v.warning(&c.label));
                v.or_nan().is_finite().then(|| (c.hz, v.or_nan()))
            })
            .unzip();
        chart("analysis/envelope_cursors", cursors, (120, 120, 120))?;
        let mut md = format!(
            "## Analysis of {:.3} s (from {} s), mean carrier speed {rpm:.2} rpm\n\nRMS {:.4} m/s², peak {:.3}, crest factor {:.3}, kurtosis {:.3}; envelope band {:.0}–{:.0} Hz.\n\nCursors: f_c = {:.3} Hz, f_s = {:.3} Hz, f_p = {:.3} Hz, f_m = {:.2} Hz.\n\n### Spectrum peaks\n\n| Hz | amplitude | label |\n|---|---|---|\n",
            self.analysed.len() as f64 / self.fs_hz,
            crate::io::text::seconds(self.opts.analyze_from_s),
            a.stats.rms,
            a.stats.peak,
            a.stats.crest_factor,
            a.stats.kurtosis,
            a.band_hz[0],
            a.band_hz[1],
            k.carrier_hz,
            k.sun_hz,
            k.planet_hz,
            k.mesh_hz
        );
        peak_rows(
            &mut md,
            a.spectrum_peaks
                .iter()
                .map(|p| (p.hz, p.amplitude, &p.label)),
        );
        if !unresolved.is_empty() {
            md.push_str("\n### Unresolved envelope cursors (not in analysis/envelope_cursors)\n\n");
            for w in &unresolved {
                md.push_str(&format!("- {w}\n"));
            }
        }
        md.push_str("\n### Envelope peaks\n\n| Hz | amplitude | label |\n|---|---|---|\n");
        peak_rows(
            &mut md,
            a.envelope_peaks
                .iter()
                .map(|p| (p.hz, p.amplitude, &p.label)),
        );
        self.log_orders(&mut md)?;
        send_static(
            &self.rec,
            "analysis/peaks",
            &rerun::TextDocument::from_markdown(md),
        )
    }

    /// `analysis/order_spectrum` and `analysis/tsa` (see the module docs of
    /// [`super`]); their summary, or why there is none, appended to `md`.
    fn log_orders(&self, md: &mut String) -> Result<(), RecordError> {
        let n = self.analysed_revs.len();
        let angle = CarrierAngle {
            revs: self.analysed_revs.clone(),
            fs_hz: self.fs_hz,
            valid: [0, n.saturating_sub(1)],
        };
        let z = self.gs.teeth;
        let spr = default_samples_per_rev(z.ring, 3);
        let k = Kinematics::new(&self.gs, 60.0)
            .at_model_mesh_rate(&self.gs)
            .with_faulty_central(self.faulty_central);
        let opts = DiagnosticsOptions::all(spr, z.ring, cursors(&k, spr as f64 / 2.0));
        let d = match diagnose(
            &mut Analyzer::default(),
            &OrderResampler::default(),
            &self.analysed,
            &angle,
            &opts,
        ) {
            Ok(d) => d,
            Err(e) => {
                md.push_str(&format!("\n### Orders and TSA\n\nNot computed: {e}.\n"));
                return Ok(());
            }
        };
        if let Some(s) = &d.order_spectrum {
            let max_order = PASS_FRACTION * spr as f64 / 2.0;
            let bars = s
                .amplitude
                .iter()
                .enumerate()
                .map(|(i, &v)| (s.frequency_hz(i), v))
                .take_while(|p| p.0 <= max_order)
                .unzip();
            chart(&self.rec, "analysis/order_spectrum", bars, (44, 160, 44))?;
        }
        if let Some(t) = &d.tsa {
            let bars = t
                .tsa
                .iter()
                .enumerate()
                .map(|(i, &v)| (360.0 * i as f64 / spr as f64, v))
                .unzip();
            chart(&self.rec, "analysis/tsa", bars, (148, 103, 189))?;
        }
        md.push_str(&format!(
            "\n### Orders and TSA\n\n{} whole carrier revolutions at {spr} samples per revolution (carrier angle from the carrier speed).\n\n| order | amplitude | label |\n|---|---|---|\n",
            d.revolutions
        ));
        peak_rows(
            md,
            d.order_spectrum_peaks
                .iter()
                .map(|p| (p.order, p.amplitude, &p.label)),
        );
        if let Some(ind) = &d.tsa_indicators {
            md.push_str(&format!(
                "\nTSA condition indicators: {}\n",
                Indicators::NAMES
                    .iter()
                    .zip(ind.values())
                    .map(|(n, v)| format!("{n} {v:.4}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        Ok(())
    }
}
