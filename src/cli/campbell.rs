//! `gearscope campbell`: the spectrogram of a run-up against carrier speed, with the mesh
//! orders and the natural frequencies over it (the Campbell diagram), to PNG.

use std::path::PathBuf;
use std::time::Instant;

use gearscope::dynamics::natural_frequencies;
use gearscope::io::{Selection, read_signal};
use gearscope::report::campbell::{self, CampbellOptions};
use gearscope::signal::Window;
use gearscope::signal::stft::StftOptions;

use super::args::{PresetArgs, check_output_dir, positive, usage};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// A CSV with a time column, the signal and `carrier_speed_rpm` (as `gearscope
    /// simulate --speed-profile` writes).
    #[arg(long)]
    input: PathBuf,
    /// Signal column (default: signal_m_per_s2, else the first non-time column).
    #[arg(long)]
    column: Option<String>,
    /// Highest frequency shown, Hz (default: 4000, at most the Nyquist frequency).
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    fmax: Option<f64>,
    /// STFT segment length, samples (a power of two is fastest; at 40 kHz, 4096 gives
    /// 9.8 Hz bins and 0.1-s frames).
    #[arg(long, default_value_t = 4096)]
    segment: usize,
    /// Overlap of consecutive segments, in [0, 0.95].
    #[arg(long, default_value_t = 0.75, allow_negative_numbers = true)]
    overlap: f64,
    /// STFT window.
    #[arg(long, value_enum, default_value_t = Window::Hann)]
    stft_window: Window,
    /// Colour range below the largest cell, dB.
    #[arg(long, default_value_t = 60.0, value_parser = positive, allow_negative_numbers = true)]
    db_range: f64,
    /// Mesh harmonics drawn, k = 1..=ORDERS.
    #[arg(long, default_value_t = 10)]
    orders: u32,
    /// The gear set whose ring tooth count and natural frequencies (`gearscope modes`)
    /// are drawn.
    #[command(flatten)]
    preset: PresetArgs,
    /// Output PNG.
    #[arg(long)]
    out: PathBuf,
    /// Print the crossings as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    if !(16..=1 << 20).contains(&a.segment) {
        return Err(usage(format!(
            "invalid value {} for --segment: allowed 16..=1048576 samples",
            a.segment
        )));
    }
    if !(a.overlap.is_finite() && (0.0..=0.95).contains(&a.overlap)) {
        return Err(usage(format!(
            "invalid value {} for --overlap: allowed [0, 0.95]",
            a.overlap
        )));
    }
    if !(1..=100).contains(&a.orders) {
        return Err(usage(format!(
            "invalid value {} for --orders: allowed 1..=100",
            a.orders
        )));
    }
    check_output_dir(&a.out)?;
    let gs = a.preset.load()?;
    let started = Instant::now();
    let sel = Selection {
        channel: None,
        column: a.column.clone(),
    };
    let sig = read_signal(&a.input, &sel).map_err(usage)?;
    let fs = sig.fs_hz.ok_or_else(|| {
        usage(format!(
            "`{}` has no time column to give the sample rate",
            a.input.display()
        ))
    })?;
    let rpm = sig.carrier_speed_rpm.clone().ok_or_else(|| {
        usage(format!(
            "`{}` has no carrier_speed_rpm column: a Campbell diagram needs the speed of every sample",
            a.input.display()
        ))
    })?;
    let nyquist = fs / 2.0;
    let fmax = a.fmax.unwrap_or(4000.0_f64.min(nyquist));
    if fmax > nyquist {
        return Err(usage(format!(
            "invalid value {fmax} for --fmax: allowed (0, {nyquist}] Hz (the Nyquist frequency)"
        )));
    }
    let modal = natural_frequencies(&gs, gs.mass_matrix, 0.0)?;
    let modes: Vec<f64> = modal
        .rotational_hz
        .iter()
        .chain(&modal.translational_hz)
        .chain(&modal.planet_hz)
        .copied()
        .collect();
    let opts = CampbellOptions {
        stft: StftOptions {
            segment: a.segment,
            overlap: a.overlap,
            window: a.stft_window,
        },
        fmax_hz: fmax,
        orders: a.orders,
        db_range: a.db_range,
    };
    let c = campbell::compute(&sig.samples, &rpm, fs, gs.teeth.ring, &modes, &opts)
        .map_err(|e| usage(format!("`{}`: {e}", a.input.display())))?;
    let computed = started.elapsed();
    let title = format!(
        "Campbell diagram: {} ({}), {} frames of {} samples",
        a.input.display(),
        gs.name,
        c.spectrogram.times_s.len(),
        a.segment
    );
    campbell::draw(&a.out, &c, &title, a.db_range, None).map_err(anyhow::Error::msg)?;
    let (lo, hi) = c.speed_range_rpm();
    if a.json {
        let j = serde_json::json!({
            "speed_range_rpm": [lo, hi],
            "frames": c.spectrogram.times_s.len(),
            "resolution_hz": c.spectrogram.resolution_hz,
            "crossings": c.crossings,
            "seconds": started.elapsed().as_secs_f64(),
        });
        out!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        out!(
            "{}: {:.1}-{:.1} rpm, {} frames, {:.2} Hz bins; {} crossings of k f_m (k = 1..={}) with the modes below {fmax} Hz:",
            a.out.display(),
            lo,
            hi,
            c.spectrogram.times_s.len(),
            c.spectrogram.resolution_hz,
            c.crossings.len(),
            a.orders
        );
        for x in &c.crossings {
            out!(
                "  {:>2} f_m x {:8.1} Hz at {:7.1} rpm",
                x.order,
                x.mode_hz,
                x.speed_rpm
            );
        }
    }
    eprintln!(
        "computed in {:.3} s, drawn in {:.3} s",
        computed.as_secs_f64(),
        (started.elapsed() - computed).as_secs_f64()
    );
    Ok(())
}
