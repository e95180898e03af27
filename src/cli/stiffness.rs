//! `gearscope stiffness`: mesh stiffness at constant speed with rigid kinematics.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use gearscope::io::mesh_column_names;
use gearscope::mesh::{MeshKind, MeshModel};

use super::args::{FaultArgs, PresetArgs, check_output_dir, positive, speed, usage};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    preset: PresetArgs,
    /// Carrier speed, rpm (constant).
    #[arg(long, value_parser = speed, allow_negative_numbers = true)]
    speed: f64,
    #[command(flatten)]
    faults: FaultArgs,
    /// Time span, s.
    #[arg(long, default_value_t = 1.0, value_parser = positive, allow_negative_numbers = true)]
    duration: f64,
    /// Sample rate, Hz.
    #[arg(long, default_value_t = 40_000.0, value_parser = positive, allow_negative_numbers = true)]
    sample_rate: f64,
    /// Output CSV: time_s, k_sp1_n_per_m..k_spN_n_per_m, k_rp1_n_per_m..k_rpN_n_per_m;
    /// with --error (or the preset's [[errors]]) also e_sp1_um..e_rpN_um, each mesh's
    /// excitation (compression added by the errors), um.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let gs = args.faults.with_errors(args.preset.load()?)?;
    let model = MeshModel::new(&gs, &args.faults.faults(&gs)?).map_err(usage)?;
    for w in &model.warnings {
        eprintln!("warning: {w}");
    }
    let samples = (args.duration * args.sample_rate).round();
    if !(1.0..=1e9).contains(&samples) {
        return Err(usage(format!(
            "invalid value {} for --duration: allowed 1 to 1e9 samples at {} Hz",
            args.duration, args.sample_rate
        )));
    }
    check_output_dir(&args.out)?;
    let file = std::fs::File::create(&args.out)
        .with_context(|| format!("cannot write `{}`", args.out.display()))?;
    let mut w = std::io::BufWriter::new(file);
    let n = gs.planet_count();
    let excitation = model.excitation();
    let mut header = mesh_column_names(n);
    if excitation.is_some() {
        let names: Vec<String> = header
            .iter()
            .map(|c| {
                format!(
                    "e_{}_um",
                    c.trim_start_matches("k_").trim_end_matches("_n_per_m")
                )
            })
            .collect();
        header.extend(names);
    }
    writeln!(w, "time_s,{}", header.join(","))?;
    for i in 0..samples as u64 {
        let t = i as f64 / args.sample_rate;
        let spin = gs.rigid_planet_spin_rad(args.speed, t);
        write!(w, "{t:.7}")?;
        for kind in [MeshKind::Sun, MeshKind::Ring] {
            for p in 0..n {
                write!(w, ",{:.6e}", model.mesh(kind, p, spin).stiffness_n_per_m)?;
            }
        }
        if let Some(ex) = excitation {
            for kind in [MeshKind::Sun, MeshKind::Ring] {
                for p in 0..n {
                    write!(w, ",{:.6}", ex.at(kind, p, spin) * 1e6)?;
                }
            }
        }
        writeln!(w)?;
    }
    w.flush()
        .with_context(|| format!("cannot write `{}`", args.out.display()))?;
    eprintln!("wrote {} samples to {}", samples as u64, args.out.display());
    Ok(())
}
