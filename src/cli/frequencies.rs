//! `gearscope frequencies`: Tables 3 and 4.

use gearscope::gearset::{Kinematics, errors};

use super::args::{PresetArgs, speed, with_errors};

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
    /// A manufacturing error whose lines to list (repeatable, as simulate's --error; added
    /// to the preset's [[errors]]): f_m ± f_rel for a run-out (f_rel the gear's rotation
    /// relative to the carrier), their ± f_c shifts, f_m ± f_c, ± 2 f_c for pins. JSON:
    /// "error_lines": [{error, label, hz}], at the model's mesh rate.
    #[arg(long = "error", value_name = "SPEC")]
    errors: Vec<String>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let gs = with_errors(args.preset.load()?, &args.errors)?;
    let k = Kinematics::new(&gs, args.speed);
    // The lines where the model puts them: its own mesh rate (readings §7).
    let model = k.at_model_mesh_rate(&gs);
    let lines: Vec<errors::ErrorLine> = gs
        .errors
        .iter()
        .filter(|e| !e.is_noop())
        .flat_map(|e| errors::lines(e, &gs, &model))
        .collect();
    if args.json {
        let mut v = serde_json::to_value(k)?;
        if !lines.is_empty() {
            v["error_lines"] = serde_json::to_value(&lines)?;
        }
        out!("{}", serde_json::to_string_pretty(&v)?);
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
        let mut last = String::new();
        for l in &lines {
            if l.error != last {
                out!("  lines of {} (model mesh rate):", l.error);
                last.clone_from(&l.error);
            }
            out!("    {:<24} {:>10.4} Hz", l.label, l.hz);
        }
    }
    Ok(())
}
