//! `gearscope sweep`: the breakage × speed grid in parallel, shards, and `sweep merge`.

use std::path::{Path, PathBuf};

use gearscope::sweep::{
    COLUMNS, FORMAT_VERSION, Grid, Shard, SweepFile, SweepSettings, breakage_template, merge,
    read_csv, run_sweep, write_csv, write_json,
};

use super::args::{PresetArgs, check_output_dir, positive, preset_faults, usage, with_errors};
use super::parse::{band_choice, float_list};
use super::verdict::{ConvergenceArgs, analyze_from};

#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    #[command(subcommand)]
    merge: Option<MergeCommand>,
    #[command(flatten)]
    run: RunSweep,
}

#[derive(Debug, clap::Subcommand)]
enum MergeCommand {
    /// Combine the CSV files of a sharded sweep (same grid, settings and version).
    Merge(MergeArgs),
}

#[derive(Debug, clap::Args)]
struct MergeArgs {
    /// Shard files written by `gearscope sweep --shard K/N --out PART.csv`.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Merged output: .csv or .json.
    #[arg(long)]
    out: PathBuf,
}

#[derive(Debug, clap::Args)]
pub struct RunSweep {
    #[command(flatten)]
    preset: PresetArgs,
    /// Sizes, comma-separated (default: the paper's 8 breakage sizes): the values that
    /// replace `{}` in --fault (the breakage p by default), each in [0, 1], and in the
    /// --error templates (µm for a run-out or pin error: any finite values when no
    /// --fault is given, each template checking its own range).
    #[arg(
        long,
        visible_alias = "size",
        default_value = "0,0.1,0.2,0.5,0.7,0.8,0.9,1"
    )]
    breakage: String,
    /// The fault of every point, a spec with `{}` where each size goes, e.g.
    /// 'crack@planet1#1,depth={}' (default: break@planetP#T,size={} from --planet and
    /// --tooth). The preset's [[faults]] are added to every point.
    #[arg(long = "fault", value_name = "TEMPLATE")]
    fault: Option<String>,
    /// A manufacturing error on every point, repeatable (as simulate's --error), added to
    /// the preset's [[errors]]. With `{}` it is a template that takes each size, e.g.
    /// 'pin@planet1,tangential_um={}'; with an error template and no --fault, the points
    /// have no fault of their own (a sweep of the error's size).
    #[arg(long = "error", value_name = "SPEC")]
    errors: Vec<String>,
    #[command(flatten)]
    daq: super::args::DaqArgs,
    #[arg(long, value_name = "MU", help = super::args::FRICTION_HELP, allow_negative_numbers = true)]
    friction: Option<f64>,
    /// Set speeds in rpm, comma-separated (default: the paper's 7).
    #[arg(long, default_value = "77,117,157,197,237,277,317")]
    speed: String,
    /// One set-speed profile for every point instead of --speed: T0:RPM0,T1:RPM1,...
    /// (s, rpm, times increasing; linear between the points, held after the last). The
    /// rows' speed is the profile's final speed.
    #[arg(long, value_name = "T:RPM,...", value_parser = super::args::profile, allow_negative_numbers = true)]
    speed_profile: Option<gearscope::dynamics::SpeedProfile>,
    /// Simulated time per point, s.
    #[arg(long, default_value_t = 5.0, value_parser = positive, allow_negative_numbers = true)]
    duration: f64,
    /// Start of the analysed window, s (default: 1 s, the last 4 s of the paper's 5, for
    /// runs of at least 2 s; else the first 20 % of the run skipped).
    #[arg(long, allow_negative_numbers = true)]
    analyze_from: Option<f64>,
    /// Demodulation band `LO:HI` in Hz, or `auto`.
    #[arg(long, default_value = "1700:2500")]
    band: String,
    /// Planet carrying the broken tooth, 1..=N.
    #[arg(long, default_value_t = 1)]
    planet: usize,
    /// Broken tooth number, 1..=z_p.
    #[arg(long, default_value_t = 1)]
    tooth: u32,
    /// Parallel simulations (default: one per core).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only every N-th grid point starting at K (0 <= K < N), e.g. a Slurm array task.
    #[arg(long)]
    shard: Option<String>,
    /// Output: .csv (with the sweep's settings in its header, mergeable) or .json.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Add the condition indicators of each point's TSA (tsa_rms … tsa_slf columns before
    /// `fault`; the carrier angle from the run's carrier speed, 768 samples/rev for
    /// yang2017); with `--sensor transfer-path` also each planet's, separated at the
    /// sensor angle (planet1_rms … planetN_slf). Needs at least 3 carrier revolutions in
    /// the analysed window, else the point's indicators are NaN and a warning says why.
    #[arg(long)]
    indicators: bool,
    #[command(flatten)]
    convergence: ConvergenceArgs,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    match args.merge {
        Some(MergeCommand::Merge(m)) => run_merge(m),
        None => run_grid(args.run),
    }
}

fn out_format(path: &Path) -> anyhow::Result<bool> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("csv") => Ok(false),
        Some("json") => Ok(true),
        _ => Err(usage(format!(
            "invalid value `{}` for --out: allowed a .csv or .json file",
            path.display()
        ))),
    }
}

fn write(path: &Path, file: &SweepFile) -> anyhow::Result<()> {
    if out_format(path)? {
        write_json(path, &file.rows)?;
    } else {
        write_csv(path, file)?;
    }
    Ok(())
}

fn run_grid(a: RunSweep) -> anyhow::Result<()> {
    let (error_templates, errors): (Vec<String>, Vec<String>) =
        a.errors.iter().cloned().partition(|e| e.contains("{}"));
    let gs = super::args::with_friction(with_errors(a.preset.load()?, &errors)?, a.friction)?;
    let gs = a.daq.apply(gs)?;
    let speeds = match &a.speed_profile {
        Some(p) => vec![p.final_rpm()],
        None => float_list(&a.speed, "speed")?,
    };
    let sizes = float_list(&a.breakage, "breakage")?;
    // Without --fault, an error template makes the sizes the error's (no default break).
    let fault_template = match (&a.fault, error_templates.is_empty()) {
        (Some(f), _) => Some(f.clone()),
        (None, true) => Some(breakage_template(a.planet - 1, a.tooth)),
        (None, false) => None,
    };
    let grid = if fault_template.is_some() {
        Grid::new(sizes, speeds)
    } else {
        Grid::of_error_sizes(sizes, speeds)
    }
    .map_err(usage)?;
    let shard = match &a.shard {
        Some(s) => Shard::parse(s).map_err(usage)?,
        None => Shard::all(),
    };
    let from = analyze_from(a.analyze_from, a.duration)?;
    let n = gs.planet_count();
    if a.planet == 0 || a.planet > n {
        return Err(usage(format!(
            "invalid value {} for --planet: allowed 1..={n}",
            a.planet
        )));
    }
    if a.tooth == 0 || a.tooth > gs.teeth.planet {
        return Err(usage(format!(
            "invalid value {} for --tooth: allowed 1..={}",
            a.tooth, gs.teeth.planet
        )));
    }
    let settings = SweepSettings {
        duration_s: a.duration,
        analyze_from_s: from,
        band: band_choice(&a.band)?,
        fault_template,
        extra_faults: preset_faults(&gs)?,
        error_templates,
        speed_profile: a.speed_profile.clone(),
        indicators: a.indicators,
        check_convergence: a.convergence.check_convergence,
        ..SweepSettings::paper()
    };
    settings
        .check_templates(&gs, &grid)
        .map_err(|(option, e)| usage(format!("{option}: {e}")))?;
    if let Some(out) = &a.out {
        out_format(out)?;
        check_output_dir(out)?;
    }
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(usage("invalid value 0 for --jobs: allowed 1 or more"));
    }
    let points = grid.points().iter().filter(|p| shard.contains(p)).count();
    // Runs' worth of steps a point costs: a convergence check's halved run counts twice
    // (two steps for each of the run's).
    let runs_per_point: u64 = if settings.check_convergence { 3 } else { 1 };
    let per_point = (settings.duration_s * settings.sample_rate_hz).round() as u64 * runs_per_point;
    let bar = indicatif::ProgressBar::new(points as u64 * per_point);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "sweep {points} points on {jobs} threads [{{bar:40}}] {{percent:>3}}% ETA {{eta}}"
        ))?
        .progress_chars("=> "),
    );
    let start = std::time::Instant::now();
    let outcome = run_sweep(&gs, &grid, &settings, shard, jobs, &|k| bar.inc(k))?;
    bar.finish_and_clear();
    print_warnings(&outcome.warnings);
    let secs = start.elapsed().as_secs_f64();
    let steps = points as f64 * settings.duration_s / settings.dt_s * runs_per_point as f64;
    eprintln!(
        "{points} points in {secs:.1} s ({:.2} M steps/s per thread)",
        steps / secs / jobs.min(points.max(1)) as f64 / 1e6
    );
    let file = SweepFile {
        version: FORMAT_VERSION,
        settings: format!(
            "preset={} mass_matrix={:?} alpha={} beta={} contact={} backlash_um={},{} duration_s={} analyze_from_s={} band={} dt_s={} sample_rate_hz={} stiffness_model={} fault={} extra_faults={} sensor={} sampling={} speed_profile={}",
            gs.name,
            gs.mass_matrix,
            gs.damping.alpha_per_s,
            gs.damping.beta_s,
            gs.mesh.contact.model.name(),
            gs.mesh.contact.sun_backlash_m * 1e6,
            gs.mesh.contact.ring_backlash_m * 1e6,
            settings.duration_s,
            settings.analyze_from_s,
            a.band.trim(),
            settings.dt_s,
            settings.sample_rate_hz,
            gs.mesh.stiffness_model.name(),
            settings.fault_template.as_deref().unwrap_or("none"),
            gearscope::mesh::faults::describe(&settings.extra_faults).replace(' ', ""),
            gs.sensor.model.name(),
            gs.sensor.sampling.name(),
            a.speed_profile.as_ref().map_or("none".into(), |p| p.text())
        ) + &if gs.sensor.model.has_transfer_path() {
            // Where the housing sensor sits changes its signal (and the planets' windows).
            format!(
                " sensor_angle_deg={} sensor_width_deg={} mesh_force={}",
                gs.sensor.angle_rad.to_degrees(),
                gs.sensor.half_width_rad.to_degrees(),
                gs.sensor.mesh_force.name()
            )
        } else {
            String::new()
        } + &realism_settings(&gs, &settings)
            + if a.indicators { " indicators=true" } else { "" }
            + if settings.check_convergence {
                " check_convergence=true"
            } else {
                ""
            },
        grid: format!(
            "breakages={} speeds_rpm={}",
            join(&grid.breakages),
            join(&grid.speeds_rpm)
        ),
        shard: format!("{}/{}", shard.k, shard.n),
        rows: outcome.rows,
        failures: outcome.failures,
    };
    print_table(&file);
    if let Some(out) = &a.out {
        write(out, &file)?;
        eprintln!("wrote {}", out.display());
    }
    report_failures(&file)
}

/// The settings-line keys of errors, friction and the measurement chain, each only where
/// set (a perfect gear set's line as before, so its shards still merge with older ones).
fn realism_settings(gs: &gearscope::gearset::GearSet, settings: &SweepSettings) -> String {
    let mut out = String::new();
    if !gs.errors.is_empty() {
        out += &format!(
            " errors={}",
            gearscope::gearset::errors::describe(&gs.errors).replace(' ', "")
        );
    }
    if !settings.error_templates.is_empty() {
        out += &format!(" error_templates={}", settings.error_templates.join(";"));
    }
    if gs.friction.is_on() {
        out += " friction=";
        out += &format!("{:?}", gs.friction).replace(' ', "");
    }
    if gs.daq.is_on() {
        out += " daq=";
        out += &format!("{:?}", gs.daq).replace(' ', "");
    }
    out
}

fn join(v: &[f64]) -> String {
    v.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}

/// The first 20 warnings on stderr, then how many more there were.
fn print_warnings(w: &[String]) {
    const SHOWN: usize = 20;
    for x in w.iter().take(SHOWN) {
        eprintln!("warning: {x}");
    }
    if w.len() > SHOWN {
        eprintln!("warning: … and {} more", w.len() - SHOWN);
    }
}

fn print_table(f: &SweepFile) {
    // Widths of COLUMNS; the verdict (text) is column 11.
    let widths = [5, 8, 9, 11, 10, 10, 7, 8, 9, 15, 15, 7, 16];
    let mut header: Vec<String> = COLUMNS
        .iter()
        .zip(widths)
        .map(|(c, w)| format!("{c:>w$}"))
        .collect();
    // Gear sets with errors or friction: K_γ of each point's mean mesh forces.
    let k_gamma = f.rows.iter().any(|r| r.k_gamma.is_some());
    if k_gamma {
        header.push(format!("{:>8}", "k_gamma"));
    }
    // A convergence check: the RMS's change with dt halved, and whether it converged.
    let checked = f.rows.iter().any(|r| r.convergence.is_some());
    if checked {
        header.push(format!("{:>10} {:>9}", "rms_change", "converged"));
    }
    out!("{}", header.join(" "));
    let numeric: Vec<usize> = widths
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != 11)
        .map(|(_, w)| *w)
        .collect();
    for r in &f.rows {
        let mut cells: Vec<String> = r
            .values()
            .iter()
            .zip(&numeric)
            .enumerate()
            .map(|(i, (x, &w))| {
                if i < 3 {
                    format!("{x:>w$}")
                } else {
                    format!("{x:>w$.4}")
                }
            })
            .collect();
        cells.insert(11, format!("{:>7}", r.verdict.name()));
        if k_gamma {
            cells.push(format!("{:>8.4}", r.k_gamma.unwrap_or(f64::NAN)));
        }
        if checked {
            cells.push(match &r.convergence {
                Some(c) => format!(
                    "{:>9.3}% {:>9}",
                    100.0 * c.rms_change,
                    if c.converged { "yes" } else { "no" }
                ),
                None => format!("{:>10} {:>9}", "-", "unchecked"),
            });
        }
        out!("{}", cells.join(" "));
    }
}

fn report_failures(f: &SweepFile) -> anyhow::Result<()> {
    if f.failures.is_empty() {
        return Ok(());
    }
    for x in &f.failures {
        eprintln!(
            "failed: point {} (breakage {}, {} rpm): {}",
            x.point.index, x.point.breakage, x.point.speed_rpm, x.error
        );
    }
    anyhow::bail!(
        "{} of {} points failed (the others were written)",
        f.failures.len(),
        f.failures.len() + f.rows.len()
    )
}

fn run_merge(m: MergeArgs) -> anyhow::Result<()> {
    out_format(&m.out)?;
    check_output_dir(&m.out)?;
    let mut parts = Vec::new();
    for f in &m.files {
        parts.push((f.display().to_string(), read_csv(f).map_err(usage)?));
    }
    let merged = merge(&parts).map_err(usage)?;
    write(&m.out, &merged)?;
    eprintln!(
        "merged {} files: {} rows, {} failures -> {}",
        m.files.len(),
        merged.rows.len(),
        merged.failures.len(),
        m.out.display()
    );
    report_failures(&merged)
}
