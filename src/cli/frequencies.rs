//! `gearscope frequencies`: Tables 3 and 4.

use gearscope::gearset::Kinematics;

use super::args::{PresetArgs, speed};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    preset: PresetArgs,
    /// Carrier speed, rpm.
    #[arg(long, value_parser = speed, allow_negative_numbers = true)]
    speed: f64,
    /// Print JSON (keys carrier_hz, sun_hz, planet_hz, mesh_hz, sun_fault_hz, ring_fault_hz, ratio,
    /// model_mesh_hz).
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let gs = args.preset.load()?;
    let k = Kinematics::new(&gs, args.speed);
    if args.json {
        out!("{}", serde_json::to_string_pretty(&k)?);
    } else {
        out!(
            "{} at carrier speed {} rpm (ring fixed, carrier input):",
            gs.name,
            args.speed
        );
        out!("  f_c  carrier rotation          {:>10.4} Hz", k.carrier_hz);
        out!("  f_s  sun rotation              {:>10.4} Hz", k.sun_hz);
        out!(
            "  f_p  planet spin rel. carrier  {:>10.4} Hz  (fault characteristic frequency)",
            k.planet_hz
        );
        out!("  f_m  mesh (z_r f_c)            {:>10.4} Hz", k.mesh_hz);
        out!(
            "  f_sf sun fault N(f_s - f_c)    {:>10.4} Hz  (a sun tooth meets the N planets)",
            k.sun_fault_hz
        );
        out!(
            "  f_rf ring fault N f_c          {:>10.4} Hz  (a ring tooth meets the N planets)",
            k.ring_fault_hz
        );
        out!("  ratio 1 + z_r/z_s              {:>10.4}", k.ratio);
        out!(
            "  model mesh rate z_p r_br/r_bp f_c {:>7.4} Hz",
            k.model_mesh_hz
        );
    }
    Ok(())
}
