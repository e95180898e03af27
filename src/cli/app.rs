//! `gearscope app` (also `gearscope` with no command): the desktop explorer.

use std::path::PathBuf;

use gearscope::app::lesson::Lesson;
use gearscope::app::measured::{Measured, MeasuredSpec};
use gearscope::app::pace::PaceChoice;
use gearscope::app::settings::Settings;
use gearscope::app::{AppError, AppOptions, run as run_window};
use gearscope::io::{AngleSource, Selection};
use gearscope::render::{AdapterSwitch, Msaa};
use gearscope::signal::BandChoice;

use super::args::{
    PresetArgs, check_output_dir, non_negative, positive, speed, unit_interval, usage,
};
use super::parse::band_choice;

/// Open the explorer window: the stage animated, the simulation live, linked plots.
///
/// Under a headless Linux box run `scripts/setup.sh` once, then start it under Xvfb (see
/// the README's set-up); `--exit-after` with `--screenshot` and `--stats-out` script a session.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub preset: PresetArgs,
    /// Set speed C of the carrier, rpm (default 237). With --input: the record's constant
    /// speed when it has no tach or speed column; the simulation runs at the record's
    /// typical (median) carrier speed either way.
    #[arg(long, value_parser = speed, allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Breakage size p in [0, 1] (0 = healthy).
    #[arg(long, default_value_t = 1.0, value_parser = unit_interval, allow_negative_numbers = true)]
    pub breakage: f64,
    /// Planet carrying the broken tooth, 1..=N.
    #[arg(long, default_value_t = 1)]
    pub planet: usize,
    /// Broken tooth number on that planet, 1..=z_p.
    #[arg(long, default_value_t = 1)]
    pub tooth: u32,
    /// A further tooth fault, repeatable (a spec as for `simulate --fault`, e.g.
    /// crack@planet1#3,depth=0.5 with --preset energy-demo); editable in the window.
    #[arg(long = "fault", value_name = "SPEC")]
    pub faults: Vec<String>,
    /// A manufacturing error, repeatable (a spec as for `simulate --error`, e.g.
    /// pin@planet1,tangential_um=10), added to the preset's [[errors]]; editable in the window.
    #[arg(long = "error", value_name = "SPEC")]
    pub errors: Vec<String>,
    #[arg(long, value_name = "MU", help = super::args::FRICTION_HELP, allow_negative_numbers = true)]
    pub friction: Option<f64>,
    /// Additive white noise on the sensor samples, m/s^2 RMS (over the preset's [daq]).
    #[arg(long, value_parser = non_negative, allow_negative_numbers = true)]
    pub noise_rms: Option<f64>,
    /// Accelerometer resonance f_n, Hz (over the preset's [daq]; the damping from
    /// --accel-damping, the preset's or 0.05).
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    pub accel_resonance: Option<f64>,
    /// Accelerometer damping ratio, (0, 1].
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    pub accel_damping: Option<f64>,
    /// ADC resolution, 2..=32 bits (the range from --adc-range, the preset's or ±1000).
    #[arg(long)]
    pub adc_bits: Option<u32>,
    /// ADC full scale, +-m/s^2.
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    pub adc_range: Option<f64>,
    /// Newmark time step, s.
    #[arg(long, default_value_t = 1e-6, value_parser = positive, allow_negative_numbers = true)]
    pub dt: f64,
    /// Sensor sample rate, Hz.
    #[arg(long, default_value_t = 40_000.0, value_parser = positive, allow_negative_numbers = true)]
    pub sample_rate: f64,
    /// Demodulation band `LO:HI` in Hz, or `auto` (kurtogram).
    #[arg(long, default_value = "1700:2500")]
    pub band: String,
    /// Also simulate p = 0 and overlay it in the plots.
    #[arg(long)]
    pub compare_healthy: bool,
    /// Run the paper's run-up (set speed 77 -> 317 rpm over 20 s, then held) instead of
    /// --speed, with the spectrogram panel against carrier speed.
    #[arg(long)]
    pub run_up: bool,
    /// History kept for scrubbing and plots, s of simulated time (a ring buffer).
    #[arg(long, default_value_t = 10.0, value_parser = positive, allow_negative_numbers = true)]
    pub history: f64,
    /// Stop the simulation at this simulated time, s (0: run until paused).
    #[arg(long, default_value_t = 0.0, value_parser = non_negative, allow_negative_numbers = true)]
    pub stop_at: f64,
    /// Sliding analysis window, s.
    #[arg(long, default_value_t = 0.5, value_parser = positive, allow_negative_numbers = true)]
    pub window: f64,
    /// Start the simulation at once: the default (kept for scripts that give it).
    #[arg(long, conflicts_with = "paused")]
    pub run: bool,
    /// Start with the simulation paused (press "Run simulation" or Space).
    #[arg(long)]
    pub paused: bool,
    /// Do not open the Help window (first steps and keys) at the first start (nor does a
    /// run with --exit-after); H or the toolbar's Help opens it.
    #[arg(long)]
    pub no_help: bool,
    /// Start from the default layout (tiles, the control panel's sections and width), not
    /// the one the last session saved; the View menu's Reset layout does the same.
    #[arg(long)]
    pub reset_layout: bool,
    /// Open a guided lesson (`gearscope lessons` lists them; or a lesson .toml file): its
    /// step applies the run and the views, replacing the run options given here.
    #[arg(long, value_name = "NAME")]
    pub lesson: Option<String>,
    /// The lesson's step to open, 1-based.
    #[arg(long, requires = "lesson", default_value_t = 1, value_name = "K")]
    pub step: usize,
    /// Where the Export menu writes its PNG, CSV and preset files (made when the first is
    /// written; files are numbered, none overwritten).
    #[arg(long, value_name = "DIR", default_value = gearscope::app::DEFAULT_EXPORT_DIR)]
    pub export_dir: PathBuf,
    /// Close the window after this many seconds of wall time.
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    pub exit_after: Option<f64>,
    /// Save a PNG of the window just before closing (needs --exit-after).
    #[arg(long, requires = "exit_after")]
    pub screenshot: Option<PathBuf>,
    /// Write frame-time and simulation-speed statistics (JSON) when the window closes.
    #[arg(long)]
    pub stats_out: Option<PathBuf>,
    /// Window size `WxH` in points.
    #[arg(long, default_value = "1280x800")]
    pub size: String,
    /// Start with the spectra in carrier orders (the *orders* view).
    #[arg(long)]
    pub orders: bool,
    /// Start with the TSA view (and the planets' averages with the transfer-path sensor).
    #[arg(long)]
    pub tsa: bool,
    /// Carrier revolutions the orders and TSA views take, at least 3.
    #[arg(long, default_value_t = gearscope::app::diagnostics::DEFAULT_REVOLUTIONS, value_parser = revolutions, allow_negative_numbers = true)]
    pub revolutions: f64,
    /// A measured record (WAV or CSV) to show beside the simulation: its waveform,
    /// spectra, orders and TSA in the same plots, the simulation at its typical
    /// (median) carrier speed. Also: drop a file on the window. Read as `analyze` reads it.
    #[arg(long, value_name = "F")]
    pub input: Option<PathBuf>,
    /// The record's sample rate, Hz (required for a CSV without a time column; overrides
    /// the file's).
    #[arg(long, requires = "input", value_parser = positive, allow_negative_numbers = true)]
    pub fs: Option<f64>,
    /// The record's WAV channel, 1-based.
    #[arg(long, requires = "input")]
    pub channel: Option<usize>,
    /// The record's CSV column (default: signal_m_per_s2, else the first non-time column).
    #[arg(long, requires = "input")]
    pub column: Option<String>,
    /// The record's tachometer: a WAV channel (1-based) or a CSV column (pulses as for
    /// `analyze --tach`).
    #[arg(long, requires = "input", value_name = "CHANNEL|COLUMN")]
    pub tach: Option<String>,
    /// Tach pulses per carrier revolution.
    #[arg(long, requires = "tach", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub tach_ppr: u32,
    /// The record's CSV column of carrier speed, rpm (default: carrier_speed_rpm when the
    /// file has it).
    #[arg(long, requires = "input", conflicts_with = "tach", value_name = "NAME")]
    pub speed_column: Option<String>,
    /// Multisample anti-aliasing: auto (off on a CPU adapter such as Mesa's lavapipe,
    /// where every sample costs the simulation's cores; 4 on a GPU), or 1 (off), 2, 4, 8
    /// samples per pixel (2 and 8 where the adapter supports them).
    #[arg(long, default_value = "auto")]
    pub msaa: Msaa,
    /// egui's anti-aliasing of lines and shapes (a blended one-pixel rim): auto (off on a
    /// CPU adapter, where the rims of the dense plot traces cost a third of the frame;
    /// on on a GPU), on, or off.
    #[arg(long, default_value = "auto")]
    pub feathering: AdapterSwitch,
    /// Square corners, no window shadows and the plots without their dark backgrounds:
    /// auto (on on a CPU adapter, where a rounded rectangle's fan of sliver triangles and
    /// a shadow's blurred rim cost several times their area, and every opaque pixel is
    /// shaded by the cores the simulation needs; off on a GPU), on, or off.
    #[arg(long, default_value = "auto")]
    pub flat_shapes: AdapterSwitch,
    /// Hold the simulation to at most this many × real time: auto (1.5 on a CPU adapter,
    /// where the stepper and the software rasteriser share the cores; unlimited on a
    /// GPU), off, or a multiple in [0.1, 1000]. Also a control in the window.
    #[arg(long, default_value = "auto")]
    pub pace: PaceChoice,
}

impl Default for Args {
    fn default() -> Self {
        use clap::Parser;
        #[derive(clap::Parser)]
        struct Wrap {
            #[command(flatten)]
            args: Args,
        }
        Wrap::parse_from(["gearscope"]).args
    }
}

fn window_size(s: &str) -> anyhow::Result<[f32; 2]> {
    let bad = || {
        usage(format!(
            "invalid value `{s}` for --size: expected WxH, each 200..=8000 points"
        ))
    };
    let (w, h) = s.split_once('x').ok_or_else(bad)?;
    let (w, h): (f32, f32) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    if !((200.0..=8000.0).contains(&w) && (200.0..=8000.0).contains(&h)) {
        return Err(bad());
    }
    Ok([w, h])
}

fn revolutions(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("`{s}` is not a number"))?;
    let min = gearscope::app::diagnostics::MIN_REVOLUTIONS;
    if (min..=100_000.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("must be in [{min}, 100000] revolutions, got {v}"))
    }
}

/// The explorer's default set speed, rpm (the paper's lowest-but-one, Fig. 7).
const DEFAULT_SPEED_RPM: f64 = 237.0;

fn path_of(a: &Args) -> String {
    a.input
        .as_ref()
        .map_or_else(String::new, |p| p.display().to_string())
}

/// Opens `--input` as `analyze` reads it.
fn measured(a: &Args, path: &std::path::Path) -> anyhow::Result<Measured> {
    let spec = MeasuredSpec {
        path: path.to_path_buf(),
        selection: Selection {
            channel: a.channel,
            column: a.column.clone(),
        },
        fs_hz: a.fs,
        angle: AngleSource::from_options(
            a.tach.as_deref(),
            a.tach_ppr,
            a.speed_column.as_deref(),
            a.speed,
        ),
    };
    Measured::open(&spec).map_err(|e| usage(format!("--input: {e}")))
}

/// The lesson `name` and its step `k` (1-based) as an index; an unknown name or step is a
/// usage error (exit 2) that lists what there is.
fn lesson(name: &str, k: usize) -> anyhow::Result<(Lesson, usize)> {
    let l = Lesson::load(name).map_err(|e| usage(format!("--lesson: {e}")))?;
    let n = l.steps.len();
    if !(1..=n).contains(&k) {
        return Err(usage(format!(
            "--step {k}: lesson `{name}` has {n} steps (1..={n})"
        )));
    }
    Ok((l, k - 1))
}

/// Opens the window; settings are checked before it opens.
pub fn run(a: Args) -> anyhow::Result<()> {
    let settings = Settings {
        preset: a.preset.preset.clone(),
        breakage_size: a.breakage,
        faulty_planet: a.planet,
        faulty_tooth: a.tooth,
        faults: a.faults.clone(),
        errors: a.errors.clone(),
        friction_coeff: a.friction,
        noise_m_per_s2_rms: a.noise_rms,
        accel_resonance_hz: a.accel_resonance,
        accel_damping_ratio: a.accel_damping,
        adc_bits: a.adc_bits,
        adc_range_m_per_s2: a.adc_range,
        stiffness_model: a.preset.stiffness_model,
        contact: a.preset.contact,
        backlash_um: a.preset.backlash_pair_um()?,
        set_speed_rpm: a.speed.unwrap_or(DEFAULT_SPEED_RPM),
        alpha_per_s: a.preset.alpha,
        beta_s: a.preset.beta,
        dt_us: a.dt * 1e6,
        sample_rate_hz: a.sample_rate,
        mass_matrix: a.preset.mass_matrix,
        band_hz: match band_choice(&a.band)? {
            BandChoice::Fixed(lo, hi) => Some([lo, hi]),
            BandChoice::Auto | BandChoice::AutoBelow(_) | BandChoice::AutoIn(..) => None,
        },
        compare_healthy: a.compare_healthy,
        history_s: a.history,
        duration_s: a.stop_at,
        analysis_window_s: a.window,
        run_up: a.run_up,
        sensor: a.preset.sensor,
        sampling: a.preset.sampling,
        sensor_angle_deg: a.preset.sensor_angle,
        ..Settings::default()
    };
    for (given, option, key) in [
        (
            a.preset.sensor_width.is_some(),
            "--sensor-width",
            "width_deg",
        ),
        (a.preset.mesh_force.is_some(), "--mesh-force", "mesh_force"),
    ] {
        if given {
            return Err(usage(format!(
                "{option} is not an explorer option: set [sensor] {key} in a preset file"
            )));
        }
    }
    let measured = a
        .input
        .as_ref()
        .map(|path| measured(&a, path))
        .transpose()?;
    let mut settings = settings;
    if let Some(m) = &measured {
        speed(&m.typical_rpm().to_string()).map_err(|e| {
            usage(format!(
                "--input {}: its typical carrier speed cannot be simulated: {e}",
                path_of(&a)
            ))
        })?;
        // Fitted here, the window starts with the run it shows (no restart at start-up).
        m.fit(&mut settings);
    }
    settings.setup().map_err(usage)?;
    let lesson = a
        .lesson
        .as_deref()
        .map(|name| lesson(name, a.step))
        .transpose()?;
    if let Some((l, k)) = &lesson {
        // The window starts with the step's run (no second start when it opens).
        settings = l.steps[*k].settings.clone();
    }
    for p in [&a.screenshot, &a.stats_out].into_iter().flatten() {
        check_output_dir(p)?;
    }
    let options = AppOptions {
        settings,
        // A lesson's step starts its own run when it opens (paused with --paused).
        run: !a.paused,
        // A scripted run (closed after a time, e.g. for a screenshot) shows the data only.
        help: !a.no_help && a.exit_after.is_none(),
        // A scripted run shows, and measures, the default layout, and leaves the saved one.
        persist: a.exit_after.is_none(),
        reset_layout: a.reset_layout,
        exit_after_s: a.exit_after,
        screenshot: a.screenshot,
        stats_out: a.stats_out,
        size: window_size(&a.size)?,
        msaa: a.msaa,
        feathering: a.feathering,
        flat_shapes: a.flat_shapes,
        pace: a.pace,
        measured,
        orders: a.orders,
        tsa: a.tsa,
        revolutions: a.revolutions,
        lesson,
        export_dir: a.export_dir,
    };
    run_window(options).map_err(|e| match e {
        AppError::Window(_) => anyhow::anyhow!(
            "{e} (on a headless box: scripts/setup.sh, then run under Xvfb as the README shows)"
        ),
        AppError::Output(_) | AppError::Adapter(_) => anyhow::anyhow!(e),
    })
}
