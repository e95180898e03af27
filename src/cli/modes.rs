//! `gearscope modes`: Table 2.

use gearscope::dynamics::natural_frequencies;

use super::args::PresetArgs;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    preset: PresetArgs,
    /// Print JSON (keys rotational_hz, translational_hz, planet_hz, rigid_inertia_kg_m2).
    #[arg(long)]
    json: bool,
}

#[derive(serde::Serialize)]
struct Json<'a> {
    rotational_hz: &'a [f64],
    translational_hz: &'a [f64],
    planet_hz: &'a [f64],
    rigid_inertia_kg_m2: f64,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let gs = args.preset.load()?;
    let r = natural_frequencies(&gs, gs.mass_matrix, 0.0)?;
    if args.json {
        let j = Json {
            rotational_hz: &r.rotational_hz,
            translational_hz: &r.translational_hz,
            planet_hz: &r.planet_hz,
            rigid_inertia_kg_m2: r.rigid_inertia_kg_m2,
        };
        out!("{}", serde_json::to_string_pretty(&j)?);
        return Ok(());
    }
    out!(
        "{}: natural frequencies at mean mesh stiffness ({:?} mass matrix)",
        gs.name,
        gs.mass_matrix
    );
    let rows = r
        .rotational_hz
        .len()
        .max(r.translational_hz.len())
        .max(r.planet_hz.len());
    out!("  #   rotational (Hz)  translational (Hz)  planet (Hz)");
    let cell = |v: &[f64], i: usize| v.get(i).map_or(String::new(), |f| format!("{f:.2}"));
    for i in 0..rows {
        out!(
            "  {:<3} {:>15}  {:>18}  {:>11}",
            i + 1,
            cell(&r.rotational_hz, i),
            cell(&r.translational_hz, i),
            cell(&r.planet_hz, i)
        );
    }
    out!("  translational modes are degenerate pairs, listed once");
    let j = r.rigid_inertia_kg_m2;
    out!(
        "rigid-mode inertia J_lss = {j:.5} kg m^2 (Eq. 17: t0 = pi J/3 = {:.4} s)",
        std::f64::consts::PI * j / 3.0
    );
    Ok(())
}
