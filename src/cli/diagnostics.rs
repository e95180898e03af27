//! `gearscope analyze`'s angle-domain options (issue 13): the carrier angle, order
//! tracking, TSA, planet separation and condition indicators.

use std::io::Write;
use std::path::{Path, PathBuf};

use gearscope::gearset::{GearSet, Kinematics};
use gearscope::io::{AngleError, AngleSource, Signal, csv_columns};
use gearscope::signal::angle::CarrierAngle;
use gearscope::signal::diagnose::{
    Diagnostics, DiagnosticsOptions, OrderPeak, SeparationOptions, diagnose,
};
use gearscope::signal::indicators::Indicators;
use gearscope::signal::orders::{OrderResampler, default_samples_per_rev};
use gearscope::signal::separation::SeparationWindow;
use gearscope::signal::tsa::TsaOrders;
use gearscope::signal::{Analyzer, BandChoice, Window, cursors};
use serde::Serialize;

use super::args::{positive, usage};
use super::parse::band_choice;

/// The CSV column of the housing sensor that planet separation reads by default.
pub const HOUSING_COLUMN: &str = "transfer_path_m_per_s2";

#[derive(Debug, Clone, clap::Args)]
pub struct DiagArgs {
    /// CSV column holding the carrier speed in rpm, for the carrier angle (default: a
    /// simulated CSV's carrier_speed_rpm; else give this, --tach or --speed).
    #[arg(long, value_name = "NAME", conflicts_with = "tach")]
    speed_column: Option<String>,
    /// Tachometer for the carrier angle: a WAV channel (1-based) or a CSV column. Pulses
    /// are rising edges through 60 % of its range after it fell below 40 % (hysteresis),
    /// the speed interpolated between pulses.
    #[arg(long, value_name = "CHANNEL|COLUMN")]
    tach: Option<String>,
    /// Tach pulses per carrier revolution.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    tach_ppr: u32,
    /// Order tracking: resample at constant carrier-angle steps (band-limited, with an
    /// anti-alias filter that follows the speed) and report the order spectrum and the
    /// order envelope spectrum.
    #[arg(long)]
    orders: bool,
    /// Demodulation band of the order envelope spectrum, `LO:HI` in carrier orders, or
    /// `auto` (the kurtogram of the order-tracked signal, below 0.8 × the Nyquist order).
    #[arg(long, default_value = "auto")]
    order_band: String,
    /// Samples per carrier revolution of the order-tracked signal (default z_r ⌈2.5 H⌉,
    /// H = --mesh-harmonics: 2.5× the highest mesh order of interest).
    #[arg(long, value_parser = clap::value_parser!(u32).range(8..=1_000_000))]
    samples_per_rev: Option<u32>,
    /// Highest mesh harmonic of interest, for the default --samples-per-rev.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    mesh_harmonics: u32,
    /// Time-synchronous average over whole carrier revolutions (at least 3), with its
    /// residual (mesh harmonics and shaft order 1 removed) and difference (their ±1..S
    /// sidebands removed too) signals.
    #[arg(long)]
    tsa: bool,
    /// Sidebands S removed around each mesh harmonic for the difference signal.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(0..=50))]
    sidebands: u32,
    /// Write the TSA to this CSV: angle_deg,tsa,residual,difference (one carrier
    /// revolution), and with --planet-separation planet_tooth,planet_1..planet_N (one
    /// planet revolution; the shorter columns end in empty cells). Implies --tsa.
    #[arg(long, value_name = "F.csv")]
    tsa_out: Option<PathBuf>,
    /// McFadden's planet separation: each planet's tooth-mesh average from the samples
    /// taken while it passes the sensor at --sensor-angle (default the preset's
    /// [sensor] angle_deg). On a simulated CSV it reads transfer_path_m_per_s2 unless
    /// --column says otherwise.
    #[arg(long)]
    planet_separation: bool,
    /// Window shape of the planet separation.
    #[arg(long, value_enum, default_value_t = SeparationWindow::Hann)]
    separation_window: SeparationWindow,
    /// Full width of the separation window, degrees in (0, 360] (default 360/N).
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    separation_width: Option<f64>,
    /// Condition indicators (RMS, peak, crest factor, kurtosis, FM0, FM4, M6A, M8A, NA4,
    /// ER, SLF) of the TSA, and of each planet when separated.
    #[arg(long)]
    indicators: bool,
    /// NA4 over a run history: cut the whole revolutions into M consecutive records (at
    /// least 3 revolutions each) and give each record's NA4, its residual normalised by
    /// the variance averaged over the records up to it (MATLAB's run ensemble). 1: the
    /// one record's NA4 only.
    #[arg(long, default_value_t = 1, requires = "indicators", value_name = "M", value_parser = clap::value_parser!(u32).range(1..=10_000))]
    na4_records: u32,
}

/// What the angle-domain options add to `analyze --json`.
#[derive(Serialize)]
pub struct DiagJson {
    carrier_angle_from: String,
    samples_per_rev: usize,
    revolutions: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    order_band: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    order_spectrum_peaks: Option<Vec<OrderPeak>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    order_envelope_peaks: Option<Vec<OrderPeak>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    tsa: Option<TsaJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    planet_separation: Option<SeparationJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    indicators: Option<IndicatorsJson>,
}

#[derive(Serialize)]
struct TsaJson {
    revolutions: usize,
    samples_per_rev: usize,
}

#[derive(Serialize)]
struct SeparationJson {
    sensor_angle_deg: f64,
    window: SeparationWindow,
    width_deg: f64,
    mesh_order: f64,
    samples_per_mesh: usize,
    planets: Vec<PassJson>,
}

#[derive(Serialize)]
struct PassJson {
    planet: usize,
    passes: usize,
}

#[derive(Serialize)]
struct IndicatorsJson {
    tsa: Option<Indicators>,
    planets: Vec<PlanetIndicators>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    na4_run: Vec<Na4Record>,
}

#[derive(Serialize)]
struct Na4Record {
    /// 1-based, in time order.
    record: usize,
    revolutions: usize,
    na4: f64,
}

#[derive(Serialize)]
struct PlanetIndicators {
    planet: usize,
    #[serde(flatten)]
    indicators: Indicators,
}

/// The inputs `analyze` has already worked out.
pub struct Context<'a> {
    pub input: &'a Path,
    pub signal: &'a Signal,
    pub fs_hz: f64,
    /// The analysed samples, [i0, i1).
    pub range: [usize; 2],
    pub gear_set: &'a GearSet,
    /// `--speed`, when given.
    pub speed_rpm: Option<f64>,
    /// Kinematics at f_c = 1 Hz (frequencies = orders), mesh rate as for the Hz cursors.
    pub orders_kinematics: Kinematics,
    pub filter_order: usize,
    pub envelope_max_hz: f64,
    pub window: Window,
    pub peaks: usize,
}

impl DiagArgs {
    /// Whether planet separation was asked for (the only use of `--sensor-angle`).
    pub fn separates_planets(&self) -> bool {
        self.planet_separation
    }

    /// Whether any angle-domain output was asked for.
    pub fn any(&self) -> bool {
        self.orders
            || self.tsa
            || self.tsa_out.is_some()
            || self.planet_separation
            || self.indicators
    }

    /// The CSV column to analyse when none was named: the housing sensor for planet
    /// separation, when the file has it.
    pub fn default_column(&self, input: &Path) -> Option<String> {
        let csv = input
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
        (self.planet_separation
            && csv
            && csv_columns(input).is_ok_and(|c| c.iter().any(|n| n == HOUSING_COLUMN)))
        .then(|| HOUSING_COLUMN.to_string())
    }

    /// The carrier angle over the whole signal, and where it came from.
    pub fn carrier_angle(&self, c: &Context) -> anyhow::Result<(CarrierAngle, String)> {
        let source = AngleSource::from_options(
            self.tach.as_deref(),
            self.tach_ppr,
            self.speed_column.as_deref(),
            c.speed_rpm,
        );
        source
            .carrier_angle(c.input, c.signal, c.fs_hz)
            .map_err(|e| match e {
                AngleError::Missing => usage(
                    "--orders, --tsa, --planet-separation and --indicators need the carrier angle: give --speed RPM, --speed-column NAME or --tach CHANNEL|COLUMN [--tach-ppr N]",
                ),
                e => usage(e),
            })
    }

    /// Runs the diagnostics on the analysed range; writes --tsa-out.
    pub fn run(&self, c: &Context) -> anyhow::Result<DiagJson> {
        let (full, from) = self.carrier_angle(c)?;
        let [i0, i1] = c.range;
        let angle = full.slice(i0, i1);
        let gs = c.gear_set;
        let z = gs.teeth;
        let spr = self.samples_per_rev.map_or_else(
            || default_samples_per_rev(z.ring, self.mesh_harmonics),
            |s| s as usize,
        );
        let Some(mean_rpm) = angle.mean_rpm() else {
            return Err(usage(
                "the tach's pulses do not span the analysed --window: no carrier angle inside it",
            ));
        };
        let mean_rev_s = mean_rpm / 60.0;
        let nyq = spr as f64 / 2.0;
        let order_band = match band_choice(&self.order_band)? {
            BandChoice::Fixed(lo, hi) if hi >= nyq => {
                return Err(usage(format!(
                    "invalid value {lo}:{hi} for --order-band: allowed LO < HI below the Nyquist order {nyq} (--samples-per-rev {spr} / 2)"
                )));
            }
            other => other.within(gearscope::signal::orders::PASS_FRACTION * nyq),
        };
        let separation = self.planet_separation.then(|| SeparationOptions {
            window: self.separation_window,
            width_rad: self.separation_width.map_or(
                std::f64::consts::TAU / gs.planet_count() as f64,
                f64::to_radians,
            ),
            ..SeparationOptions::of_gear_set(
                gs,
                c.orders_kinematics.mesh_hz / c.orders_kinematics.carrier_hz,
            )
        });
        if let Some(w) = self.separation_width.filter(|w| *w > 360.0) {
            return Err(usage(format!(
                "invalid value {w} for --separation-width: allowed (0, 360] degrees"
            )));
        }
        let opts = DiagnosticsOptions {
            samples_per_rev: spr,
            orders: self.orders,
            tsa: self.tsa || self.tsa_out.is_some(),
            indicators: self.indicators,
            tsa_orders: TsaOrders {
                sidebands: self.sidebands as usize,
                ..TsaOrders::standard(z.ring as usize)
            },
            order_band,
            filter_order: c.filter_order,
            envelope_max_order: c.envelope_max_hz / mean_rev_s,
            window: c.window,
            peaks: c.peaks,
            cursors: cursors(&c.orders_kinematics, nyq),
            separation,
            na4_records: self.na4_records as usize,
        };
        let x = &c.signal.samples[i0..i1];
        let d = diagnose(
            &mut Analyzer::default(),
            &OrderResampler::default(),
            x,
            &angle,
            &opts,
        )
        .map_err(|e| usage(format!("{}: {e}", self.what())))?;
        if let Some(path) = &self.tsa_out {
            write_tsa(path, &d).map_err(|e| usage(format!("--tsa-out {}: {e}", path.display())))?;
        }
        let json = DiagJson {
            carrier_angle_from: from,
            samples_per_rev: spr,
            revolutions: d.revolutions,
            order_band: d.order_band,
            order_spectrum_peaks: self.orders.then(|| d.order_spectrum_peaks.clone()),
            order_envelope_peaks: self.orders.then(|| d.order_envelope_peaks.clone()),
            tsa: opts.tsa.then_some(TsaJson {
                revolutions: d.revolutions,
                samples_per_rev: spr,
            }),
            planet_separation: opts.separation.as_ref().map(|s| SeparationJson {
                sensor_angle_deg: s.sensor_angle_rad.to_degrees(),
                window: s.window,
                width_deg: s.width_rad.to_degrees(),
                mesh_order: s.mesh_order,
                samples_per_mesh: d.samples_per_mesh,
                planets: d
                    .planets
                    .iter()
                    .map(|p| PassJson {
                        planet: p.planet,
                        passes: p.passes,
                    })
                    .collect(),
            }),
            indicators: self.indicators.then(|| IndicatorsJson {
                tsa: d.tsa_indicators,
                planets: d
                    .planets
                    .iter()
                    .filter_map(|p| {
                        p.indicators.map(|indicators| PlanetIndicators {
                            planet: p.planet,
                            indicators,
                        })
                    })
                    .collect(),
                na4_run: d
                    .na4_run
                    .iter()
                    .enumerate()
                    .map(|(k, &na4)| Na4Record {
                        record: k + 1,
                        revolutions: d.revolutions_per_record,
                        na4,
                    })
                    .collect(),
            }),
        };
        Ok(json)
    }

    /// The options that asked for the diagnostics, for error messages.
    fn what(&self) -> String {
        [
            (self.orders, "--orders"),
            (self.tsa || self.tsa_out.is_some(), "--tsa"),
            (self.planet_separation, "--planet-separation"),
            (self.indicators, "--indicators"),
        ]
        .iter()
        .filter(|(on, _)| *on)
        .map(|(_, name)| *name)
        .collect::<Vec<_>>()
        .join(" ")
    }
}

/// The --tsa-out CSV (see [`DiagArgs`]).
fn write_tsa(path: &Path, d: &Diagnostics) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut header = vec!["angle_deg", "tsa", "residual", "difference"];
    let planet_names: Vec<String> = d
        .planets
        .iter()
        .map(|p| format!("planet_{}", p.planet))
        .collect();
    if !d.planets.is_empty() {
        header.push("planet_tooth");
        header.extend(planet_names.iter().map(String::as_str));
    }
    writeln!(w, "{}", header.join(","))?;
    let tsa = d.tsa.as_ref();
    let spr = tsa.map_or(0, |t| t.tsa.len());
    let plen = d.planets.first().map_or(0, |p| p.parts.tsa.len());
    let m = d.samples_per_mesh.max(1) as f64;
    for i in 0..spr.max(plen) {
        let mut cells: Vec<String> = Vec::with_capacity(header.len());
        match tsa.filter(|_| i < spr) {
            Some(t) => cells.extend([
                format!("{:.6}", 360.0 * i as f64 / spr as f64),
                format!("{:e}", t.tsa[i]),
                format!("{:e}", t.residual[i]),
                format!("{:e}", t.difference[i]),
            ]),
            None => cells.extend(std::iter::repeat_n(String::new(), 4)),
        }
        if !d.planets.is_empty() {
            if i < plen {
                cells.push(format!("{:.6}", i as f64 / m));
                cells.extend(d.planets.iter().map(|p| format!("{:e}", p.parts.tsa[i])));
            } else {
                cells.extend(std::iter::repeat_n(String::new(), 1 + d.planets.len()));
            }
        }
        writeln!(w, "{}", cells.join(","))?;
    }
    w.flush()
}

/// An indicator to 4 decimals, or "undefined" (a zero denominator: NaN).
fn number_or_undefined(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.4}")
    } else {
        "undefined".into()
    }
}

/// Prints the diagnostics' summary lines.
pub fn print_summary(j: &DiagJson) {
    out!(
        "  carrier angle from {}: {} whole revolutions at {} samples/rev",
        j.carrier_angle_from,
        j.revolutions,
        j.samples_per_rev
    );
    let peaks = |title: &str, p: &Option<Vec<OrderPeak>>| {
        if let Some(p) = p {
            out!("  {title}, strongest peaks:");
            for p in p {
                out!(
                    "    order {:>9.3}  {:>12.5e}  {}",
                    p.order,
                    p.amplitude,
                    p.label.as_deref().unwrap_or("")
                );
            }
        }
    };
    peaks("order spectrum", &j.order_spectrum_peaks);
    if let Some([lo, hi]) = j.order_band {
        peaks(
            &format!("order envelope spectrum of band {lo:.2}–{hi:.2} orders"),
            &j.order_envelope_peaks,
        );
    }
    if let Some(s) = &j.planet_separation {
        out!(
            "  planet separation: sensor at {:.1}°, {:?} window {:.1}° wide, mesh order {:.4}, {} samples per mesh",
            s.sensor_angle_deg,
            s.window,
            s.width_deg,
            s.mesh_order,
            s.samples_per_mesh
        );
    }
    if let Some(ind) = &j.indicators {
        out!("  condition indicators:");
        let names = Indicators::NAMES.map(|n| format!("{n:>13}"));
        out!("    {:<10} {}", "", names.join(""));
        let row = |name: String, i: &Indicators| {
            let v = i
                .values()
                .map(|v| format!("{:>13}", number_or_undefined(v)));
            out!("    {name:<10} {}", v.join(""));
        };
        if let Some(t) = &ind.tsa {
            row("tsa".into(), t);
        }
        for p in &ind.planets {
            row(format!("planet {}", p.planet), &p.indicators);
        }
        if let Some(first) = ind.na4_run.first() {
            let v: Vec<String> = ind
                .na4_run
                .iter()
                .map(|r| number_or_undefined(r.na4))
                .collect();
            out!(
                "  NA4 over {} records of {} revolutions (each normalised by the records up to it): {}",
                ind.na4_run.len(),
                first.revolutions,
                v.join(" ")
            );
        }
    }
}
