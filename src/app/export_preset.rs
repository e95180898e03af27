//! *Save preset* (issue 40): the explorer's settings as a preset TOML that `--preset`
//! loads. The preset's own file is the starting point (every key the explorer does not
//! change stays as written there, its comments aside); what the controls override is
//! written over it — damping, mass matrix, sensor, contact law and backlash, stiffness
//! model, friction, the measurement chain — and the faults (the breakage and the added
//! specs) and the manufacturing errors are appended as `[[faults]]` and `[[errors]]`.
//! The run's own settings (speed, step, rate, band, …) are no part of a gear set: the
//! file's first lines give the command that runs the same run with it, `--breakage 0`
//! because the breakage is in the file.

use super::settings::Settings;
use crate::gearset::{GearSet, spec_table};
use crate::mesh::Fault;

/// The preset text of `s`, and the name to save it under (`NAME-saved`).
pub fn preset_toml(s: &Settings) -> Result<(String, String), String> {
    // Checked first: a file is saved only for settings that make a gear set.
    let gs = s.gear_set().map_err(|e| e.to_string())?;
    let text = match crate::gearset::BUILTIN.iter().find(|(n, _)| *n == s.preset) {
        Some((_, t)) => (*t).to_string(),
        None => std::fs::read_to_string(&s.preset)
            .map_err(|e| format!("cannot read the preset {}: {e}", s.preset))?,
    };
    let mut t: toml::Table = toml::from_str(&text).map_err(|e| e.to_string())?;
    let name = format!("{}-saved", gs.name);
    t.insert("name".into(), name.clone().into());
    t.insert(
        "description".into(),
        format!("{} (saved from the explorer)", gs.description).into(),
    );
    overrides(&mut t, s, &gs)?;
    let breakage = (s.breakage_size > 0.0)
        .then(|| Fault::planet_break(s.faulty_planet - 1, s.faulty_tooth, s.breakage_size).spec());
    append(&mut t, "faults", breakage.iter().chain(&s.faults), true)?;
    append(&mut t, "errors", s.errors.iter(), false)?;
    let body = toml::to_string(&t).map_err(|e| e.to_string())?;
    let band = s
        .band_hz
        .map_or_else(|| "auto".to_string(), |[lo, hi]| format!("{lo}:{hi}"));
    let mut run = format!(
        "--breakage 0 --speed {} --dt {} --sample-rate {} --band {band} --window {} --history {} --stop-at {}",
        s.set_speed_rpm,
        s.dt_us * 1e-6,
        s.sample_rate_hz,
        s.analysis_window_s,
        s.history_s,
        s.duration_s
    );
    for (on, flag) in [
        (s.compare_healthy, " --compare-healthy"),
        (s.run_up, " --run-up"),
    ] {
        if on {
            run.push_str(flag);
        }
    }
    let header = format!(
        "# {name}: preset `{}` with the explorer's settings, saved by gearscope's explorer\n\
         # (Export > Save preset). Its faults and errors are in [[faults]] and [[errors]].\n\
         # The same run: gearscope app --preset THIS_FILE {run}\n\
         # (simulate takes the same --preset, --breakage 0, --speed, --dt and --sample-rate.)\n",
        s.preset
    );
    Ok((name, format!("{header}{body}")))
}

/// `table.key = value` in the sub-table `table` of `t` (made if missing).
fn set(t: &mut toml::Table, table: &str, key: &str, value: toml::Value) {
    let sub = t
        .entry(table)
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    if let toml::Value::Table(sub) = sub {
        sub.insert(key.into(), value);
    }
}

/// An enum as its preset name (the serde name the preset reads).
fn named<T: serde::Serialize>(v: T) -> Result<toml::Value, String> {
    toml::Value::try_from(v).map_err(|e| e.to_string())
}

/// The controls' overrides of `s`, as the preset's keys (the values `gs` resolved them to
/// where the control completes a stage from the preset's or the defaults).
fn overrides(t: &mut toml::Table, s: &Settings, gs: &GearSet) -> Result<(), String> {
    if let Some(a) = s.alpha_per_s {
        set(t, "damping", "rayleigh_alpha_per_s", a.into());
    }
    if let Some(b) = s.beta_s {
        set(t, "damping", "rayleigh_beta_s", b.into());
    }
    if let Some(m) = s.mass_matrix {
        set(t, "model", "mass_matrix", named(m)?);
    }
    if let Some(m) = s.sensor {
        set(t, "sensor", "model", named(m)?);
    }
    if let Some(m) = s.sampling {
        set(t, "sensor", "sampling", named(m)?);
    }
    if let Some(a) = s.sensor_angle_deg {
        set(t, "sensor", "angle_deg", a.into());
    }
    if let Some(m) = s.stiffness_model {
        set(t, "mesh", "stiffness_model", named(m)?);
    }
    if let Some(c) = s.contact {
        set(t, "mesh", "contact", named(c)?);
    }
    if let Some([sun, ring]) = s.backlash_um {
        set(t, "mesh", "sun_backlash_um", sun.into());
        set(t, "mesh", "ring_backlash_um", ring.into());
    }
    if let Some(mu) = s.friction_coeff {
        set(t, "mesh", "friction_coeff", mu.into());
    }
    if let Some(rms) = s.noise_m_per_s2_rms {
        set(t, "daq", "noise_m_per_s2_rms", rms.into());
        if let Some(toml::Value::Table(daq)) = t.get_mut("daq") {
            daq.remove("snr_db");
        }
    }
    if let Some(a) = gs
        .daq
        .accelerometer
        .filter(|_| s.accel_resonance_hz.is_some() || s.accel_damping_ratio.is_some())
    {
        set(t, "daq", "resonance_hz", a.resonance_hz.into());
        set(t, "daq", "damping_ratio", a.damping_ratio.into());
    }
    if let Some(adc) = gs
        .daq
        .adc
        .filter(|_| s.adc_bits.is_some() || s.adc_range_m_per_s2.is_some())
    {
        set(t, "daq", "bits", i64::from(adc.bits).into());
        set(t, "daq", "range_m_per_s2", adc.range_m_per_s2.into());
    }
    Ok(())
}

/// The specs appended to the array of tables `key` of `t` (`tooth`: fault specs).
fn append<'a>(
    t: &mut toml::Table,
    key: &str,
    specs: impl Iterator<Item = &'a String>,
    tooth: bool,
) -> Result<(), String> {
    let tables = specs
        .map(|s| spec_table(s, tooth).map(toml::Value::Table))
        .collect::<Result<Vec<_>, _>>()?;
    if tables.is_empty() {
        return Ok(());
    }
    match t
        .entry(key)
        .or_insert_with(|| toml::Value::Array(Vec::new()))
    {
        toml::Value::Array(a) => a.extend(tables),
        other => return Err(format!("the preset's `{key}` = {other} is not a list")),
    }
    Ok(())
}
