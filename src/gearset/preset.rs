//! The TOML preset format: what a gear-set file looks like on disk.
//!
//! Units on disk are the engineer's (mm, degrees) and are named in every key;
//! [`super::GearSet`] holds SI values. The conversion happens once, in
//! [`PresetFile::into_gear_set`], which also validates every field.

use serde::Deserialize;

use super::daq::DaqFile;
use super::errors::ManufacturingError;
use super::sensor::SensorFile;
use super::tooth::{StiffnessModel, ToothFile, check_stage};
use super::{
    Bearings, Bodies, Contact, ContactModel, Damping, Erratum, Friction, GearSet, GearSetError,
    MassMatrixVariant, MeshParams, Teeth, Torsion,
};

/// Built-in presets: name, description and TOML text (shipped in `assets/presets/`).
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "yang2017",
        include_str!("../../assets/presets/yang2017.toml"),
    ),
    (
        "yang2017-printed",
        include_str!("../../assets/presets/yang2017-printed.toml"),
    ),
    ("rig2017", include_str!("../../assets/presets/rig2017.toml")),
    (
        "energy-demo",
        include_str!("../../assets/presets/energy-demo.toml"),
    ),
    (
        "rig-realistic",
        include_str!("../../assets/presets/rig-realistic.toml"),
    ),
];

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PresetFile {
    name: String,
    #[serde(default)]
    description: String,
    teeth: TeethFile,
    planets: PlanetsFile,
    mass_kg: BodiesFile,
    inertia_kg_m2: BodiesFile,
    geometry: GeometryFile,
    mesh: MeshFile,
    bearings_n_per_m: BodiesFile,
    torsion_n_m_per_rad: BodiesFile,
    damping: DampingFile,
    #[serde(default)]
    model: ModelFile,
    #[serde(default)]
    loads: LoadsFile,
    #[serde(default)]
    errata: Vec<ErratumFile>,
    #[serde(default)]
    tooth: Option<ToothFile>,
    #[serde(default)]
    faults: Vec<toml::Table>,
    #[serde(default)]
    errors: Vec<toml::Table>,
    #[serde(default)]
    sensor: SensorFile,
    #[serde(default)]
    daq: DaqFile,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TeethFile {
    sun: i64,
    planet: i64,
    ring: i64,
    /// Declares a profile shift (or non-standard centre distance), which allows
    /// `ring != sun + 2 planet`.
    #[serde(default)]
    profile_shift: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanetsFile {
    count: i64,
    #[serde(default)]
    angles_deg: Option<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BodiesFile {
    carrier: f64,
    ring: f64,
    sun: f64,
    planet: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GeometryFile {
    carrier_radius_mm: Option<f64>,
    ring_base_radius_mm: Option<f64>,
    sun_base_radius_mm: Option<f64>,
    planet_base_radius_mm: Option<f64>,
    pressure_angle_deg: f64,
    contact_ratio: Option<f64>,
    flank_sign: f64,
    sensor_radius_mm: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MeshFile {
    sun_mean_stiffness_n_per_m: f64,
    ring_mean_stiffness_n_per_m: f64,
    eq4_m_external: f64,
    eq4_m_internal: f64,
    #[serde(default)]
    sun_ring_phase_pitch: f64,
    #[serde(default)]
    ring_tooth_offset: Option<i64>,
    #[serde(default)]
    contact: ContactModel,
    #[serde(default)]
    sun_backlash_um: f64,
    #[serde(default)]
    ring_backlash_um: f64,
    #[serde(default)]
    stiffness_model: StiffnessModel,
    #[serde(default)]
    friction_coeff: f64,
    #[serde(default = "default_smoothing")]
    friction_smoothing_pitch: f64,
    #[serde(default)]
    friction_pitch_point_pitch: Option<f64>,
}

fn default_smoothing() -> f64 {
    super::DEFAULT_SMOOTHING_PITCH
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DampingFile {
    rayleigh_alpha_per_s: f64,
    rayleigh_beta_s: f64,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFile {
    #[serde(default)]
    mass_matrix: MassMatrixVariant,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LoadsFile {
    #[serde(default = "default_drive")]
    drive_torque_n_m_per_rpm: f64,
    #[serde(default)]
    load_ratio: Option<f64>,
}

impl Default for LoadsFile {
    fn default() -> Self {
        Self {
            drive_torque_n_m_per_rpm: default_drive(),
            load_ratio: None,
        }
    }
}

fn default_drive() -> f64 {
    0.1
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ErratumFile {
    field: String,
    printed: String,
    used: String,
    reason: String,
}

/// Checks one field and builds the error that names it.
struct Checker<'a> {
    source: &'a str,
}

impl Checker<'_> {
    fn fail(&self, field: &str, reason: String) -> GearSetError {
        GearSetError::Invalid {
            source_name: self.source.to_string(),
            field: field.to_string(),
            reason,
        }
    }

    fn positive(&self, field: &str, v: f64) -> Result<f64, GearSetError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.fail(field, format!("must be a finite number > 0, got {v}")))
        }
    }

    fn non_negative(&self, field: &str, v: f64) -> Result<f64, GearSetError> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.fail(field, format!("must be a finite number >= 0, got {v}")))
        }
    }

    fn in_range(
        &self,
        field: &str,
        v: f64,
        lo: f64,
        hi: f64,
        hi_open: bool,
    ) -> Result<f64, GearSetError> {
        let ok = v.is_finite() && v >= lo && if hi_open { v < hi } else { v <= hi };
        if ok {
            Ok(v)
        } else {
            let close = if hi_open { ")" } else { "]" };
            Err(self.fail(field, format!("must be in [{lo}, {hi}{close}, got {v}")))
        }
    }

    fn teeth(&self, field: &str, v: i64) -> Result<u32, GearSetError> {
        if (5..=10_000).contains(&v) {
            Ok(v as u32)
        } else {
            Err(self.fail(
                field,
                format!("must be a tooth count in 5..=10000, got {v}"),
            ))
        }
    }

    fn bodies(&self, table: &str, b: &BodiesFile, positive: bool) -> Result<Bodies, GearSetError> {
        let check = |name: &str, v: f64| {
            let field = format!("{table}.{name}");
            if positive {
                self.positive(&field, v)
            } else {
                self.non_negative(&field, v)
            }
        };
        Ok(Bodies {
            carrier: check("carrier", b.carrier)?,
            ring: check("ring", b.ring)?,
            sun: check("sun", b.sun)?,
            planet: check("planet", b.planet)?,
        })
    }
}

impl PresetFile {
    /// Parses TOML text; `source` names the file (or built-in preset) in errors.
    pub(crate) fn parse(text: &str, source: &str) -> Result<Self, GearSetError> {
        toml::from_str(text).map_err(|e| GearSetError::Parse {
            source_name: source.to_string(),
            message: e.to_string(),
        })
    }

    /// Validates every field and converts to SI.
    pub(crate) fn into_gear_set(self, source: &str) -> Result<GearSet, GearSetError> {
        let c = Checker { source };
        let teeth = Teeth {
            sun: c.teeth("teeth.sun", self.teeth.sun)?,
            planet: c.teeth("teeth.planet", self.teeth.planet)?,
            ring: c.teeth("teeth.ring", self.teeth.ring)?,
        };
        if !self.teeth.profile_shift && teeth.ring != teeth.sun + 2 * teeth.planet {
            return Err(c.fail(
                "teeth.ring",
                format!(
                    "ring = {} but sun + 2 planet = {}; set `profile_shift = true` in [teeth] \
                     if the gear set uses profile shift or a non-standard centre distance",
                    teeth.ring,
                    teeth.sun + 2 * teeth.planet
                ),
            ));
        }
        if teeth.ring <= teeth.sun + teeth.planet {
            return Err(c.fail(
                "teeth.ring",
                format!(
                    "ring ({}) must exceed sun + planet ({})",
                    teeth.ring,
                    teeth.sun + teeth.planet
                ),
            ));
        }
        if !(3..=12).contains(&self.planets.count) {
            return Err(c.fail(
                "planets.count",
                format!("must be in 3..=12, got {}", self.planets.count),
            ));
        }
        let n = self.planets.count as usize;
        let planet_angles_rad: Vec<f64> = match &self.planets.angles_deg {
            None => (0..n)
                .map(|i| 2.0 * std::f64::consts::PI * i as f64 / n as f64)
                .collect(),
            Some(a) => {
                if a.len() != n {
                    return Err(c.fail(
                        "planets.angles_deg",
                        format!("has {} angles but planets.count = {n}", a.len()),
                    ));
                }
                for (i, &x) in a.iter().enumerate() {
                    c.in_range(&format!("planets.angles_deg[{i}]"), x, 0.0, 360.0, true)?;
                }
                let mut sorted = a.clone();
                sorted.sort_by(f64::total_cmp);
                if sorted.windows(2).any(|w| w[1] - w[0] < 1e-6) {
                    return Err(c.fail("planets.angles_deg", "angles must be distinct".into()));
                }
                a.iter().map(|d| d.to_radians()).collect()
            }
        };
        let g = &self.geometry;
        let mm = 1e-3;
        let flank_sign = if g.flank_sign == 1.0 || g.flank_sign == -1.0 {
            g.flank_sign
        } else {
            return Err(c.fail(
                "geometry.flank_sign",
                format!("must be +1 or -1, got {}", g.flank_sign),
            ));
        };
        let alpha0 = c
            .in_range(
                "geometry.pressure_angle_deg",
                g.pressure_angle_deg,
                5.0,
                45.0,
                false,
            )?
            .to_radians();
        let tooth = match self.tooth {
            None => None,
            Some(t) => {
                let t = t.into_params().map_err(|(f, why)| c.fail(&f, why))?;
                if self.teeth.profile_shift {
                    return Err(c.fail(
                        "teeth.profile_shift",
                        "must be false with [tooth]: the tooth geometry is for standard gears (no profile shift, standard centre distance)".into(),
                    ));
                }
                let z = (teeth.sun + teeth.ring) as usize;
                if self.planets.angles_deg.is_none() && !z.is_multiple_of(n) {
                    return Err(c.fail(
                        "planets.count",
                        format!(
                            "{n} equally spaced planets cannot be assembled: (z_s + z_r)/N = {z}/{n} is not an integer"
                        ),
                    ));
                }
                check_stage(&t, (teeth.sun, teeth.planet, teeth.ring), alpha0)
                    .map_err(|(f, why)| c.fail(&f, why))?;
                Some(t)
            }
        };
        // With [tooth] these follow from the geometry; a value given as well must agree.
        let derived = tooth.map(|t| {
            let sun = t.circles(teeth.sun, false, alpha0);
            let planet = t.circles(teeth.planet, false, alpha0);
            let ring = t.circles(teeth.ring, true, alpha0);
            (
                (sun.pitch_radius_m + planet.pitch_radius_m) / mm,
                ring.base_radius_m / mm,
                sun.base_radius_m / mm,
                planet.base_radius_m / mm,
                t.external_path(&sun, &planet, alpha0).contact_ratio(),
            )
        });
        let pick = |field: &str, given: Option<f64>, derived: Option<f64>| match (given, derived) {
            (Some(v), Some(d)) if (v - d).abs() > 1e-3 * d.abs() => Err(c.fail(
                field,
                format!(
                    "= {v} disagrees with {d:.6} from the [tooth] geometry (by more than 0.1 %)"
                ),
            )),
            (_, Some(d)) => Ok(d),
            (Some(v), None) => Ok(v),
            (None, None) => Err(c.fail(
                field,
                "is required unless [tooth] gives the geometry".into(),
            )),
        };
        let carrier_radius_mm = pick(
            "geometry.carrier_radius_mm",
            g.carrier_radius_mm,
            derived.map(|d| d.0),
        )?;
        let ring_base_radius_mm = pick(
            "geometry.ring_base_radius_mm",
            g.ring_base_radius_mm,
            derived.map(|d| d.1),
        )?;
        let sun_base_radius_mm = pick(
            "geometry.sun_base_radius_mm",
            g.sun_base_radius_mm,
            derived.map(|d| d.2),
        )?;
        let planet_base_radius_mm = pick(
            "geometry.planet_base_radius_mm",
            g.planet_base_radius_mm,
            derived.map(|d| d.3),
        )?;
        let contact_ratio = pick(
            "geometry.contact_ratio",
            g.contact_ratio,
            derived.map(|d| d.4),
        )?;
        if self.mesh.stiffness_model == StiffnessModel::Energy && tooth.is_none() {
            return Err(c.fail(
                "mesh.stiffness_model",
                "= \"energy\" needs a [tooth] table (module, face width, material, bores)".into(),
            ));
        }
        let m = &self.mesh;
        let ring_tooth_offset = match m.ring_tooth_offset {
            None => teeth.planet / 2 + 1,
            Some(v) if (0..teeth.planet as i64).contains(&v) => v as u32,
            Some(v) => {
                return Err(c.fail(
                    "mesh.ring_tooth_offset",
                    format!("must be in 0..{}, got {v}", teeth.planet),
                ));
            }
        };
        let contact = Contact {
            model: m.contact,
            sun_backlash_m: m.sun_backlash_um * 1e-6,
            ring_backlash_m: m.ring_backlash_um * 1e-6,
        };
        contact
            .check()
            .map_err(|(field, why)| c.fail(&format!("mesh.{field}"), why))?;
        let friction = Friction {
            coeff: m.friction_coeff,
            smoothing_pitch: m.friction_smoothing_pitch,
            pitch_point_pitch: m.friction_pitch_point_pitch,
        };
        friction
            .check(contact_ratio)
            .map_err(|(field, why)| c.fail(&format!("mesh.{field}"), why))?;
        let default_ratio = 1.0 + teeth.ring as f64 / teeth.sun as f64;
        let mass_kg = c.bodies("mass_kg", &self.mass_kg, true)?;
        let sensor = self
            .sensor
            .build(planet_angles_rad.len(), mass_kg.ring)
            .map_err(|(field, why)| c.fail(&format!("sensor.{field}"), why))?;
        let gs = GearSet {
            name: self.name,
            description: self.description,
            teeth,
            planet_angles_rad,
            mass_kg,
            sensor,
            inertia_kg_m2: c.bodies("inertia_kg_m2", &self.inertia_kg_m2, true)?,
            carrier_radius_m: c.positive("geometry.carrier_radius_mm", carrier_radius_mm)? * mm,
            ring_base_radius_m: c.positive("geometry.ring_base_radius_mm", ring_base_radius_mm)?
                * mm,
            sun_base_radius_m: c.positive("geometry.sun_base_radius_mm", sun_base_radius_mm)? * mm,
            planet_base_radius_m: c
                .positive("geometry.planet_base_radius_mm", planet_base_radius_mm)?
                * mm,
            pressure_angle_rad: alpha0,
            contact_ratio: c.in_range("geometry.contact_ratio", contact_ratio, 1.0, 2.5, true)?,
            tooth,
            flank_sign,
            sensor_radius_m: c.non_negative("geometry.sensor_radius_mm", g.sensor_radius_mm)? * mm,
            mesh: MeshParams {
                sun_mean_n_per_m: c.positive(
                    "mesh.sun_mean_stiffness_n_per_m",
                    m.sun_mean_stiffness_n_per_m,
                )?,
                ring_mean_n_per_m: c.positive(
                    "mesh.ring_mean_stiffness_n_per_m",
                    m.ring_mean_stiffness_n_per_m,
                )?,
                m_external: c.in_range("mesh.eq4_m_external", m.eq4_m_external, 0.0, 1.0, false)?,
                m_internal: c.in_range("mesh.eq4_m_internal", m.eq4_m_internal, 0.0, 1.0, false)?,
                sun_ring_phase_pitch: c.in_range(
                    "mesh.sun_ring_phase_pitch",
                    m.sun_ring_phase_pitch,
                    0.0,
                    1.0,
                    true,
                )?,
                ring_tooth_offset,
                contact,
                stiffness_model: m.stiffness_model,
            },
            bearings_n_per_m: Bearings(c.bodies(
                "bearings_n_per_m",
                &self.bearings_n_per_m,
                false,
            )?),
            torsion_n_m_per_rad: Torsion(c.bodies(
                "torsion_n_m_per_rad",
                &self.torsion_n_m_per_rad,
                false,
            )?),
            damping: Damping {
                alpha_per_s: c.non_negative(
                    "damping.rayleigh_alpha_per_s",
                    self.damping.rayleigh_alpha_per_s,
                )?,
                beta_s: c.non_negative("damping.rayleigh_beta_s", self.damping.rayleigh_beta_s)?,
            },
            mass_matrix: self.model.mass_matrix,
            drive_torque_n_m_per_rpm: c.positive(
                "loads.drive_torque_n_m_per_rpm",
                self.loads.drive_torque_n_m_per_rpm,
            )?,
            load_ratio: c.positive(
                "loads.load_ratio",
                self.loads.load_ratio.unwrap_or(default_ratio),
            )?,
            errata: self
                .errata
                .into_iter()
                .map(|e| Erratum {
                    field: e.field,
                    printed: e.printed,
                    used: e.used,
                    reason: e.reason,
                })
                .collect(),
            fault_specs: self
                .faults
                .iter()
                .enumerate()
                .map(|(i, t)| fault_spec(t).map_err(|why| c.fail(&format!("faults[{i}]"), why)))
                .collect::<Result<_, _>>()?,
            errors: Vec::new(),
            daq: self
                .daq
                .build()
                .map_err(|(field, why)| c.fail(&format!("daq.{field}"), why))?,
            friction,
        };
        let mut gs = gs;
        for (i, t) in self.errors.iter().enumerate() {
            let field = format!("errors[{i}]");
            let spec = table_spec(t, &["kind", "gear"], &["kind", "gear"])
                .map_err(|why| c.fail(&field, why))?;
            let e =
                ManufacturingError::parse(&spec, &gs).map_err(|e| c.fail(&field, e.to_string()))?;
            gs.errors.push(e);
        }
        Ok(gs)
    }
}

/// A spec `KIND@GEAR[#TOOTH],key=value,...` as the `[[faults]]` (`tooth` = true) or
/// `[[errors]]` table that a preset reads back as the same spec: `kind`, `gear`,
/// `tooth` (an integer), every parameter a number where it reads as one (a list
/// `[a,b,...]` of numbers as an array), else a string. For saving a gear set with its
/// faults and errors as a preset (the explorer's *Save preset*); the spec is checked
/// when the preset is loaded.
pub fn spec_table(spec: &str, tooth: bool) -> Result<toml::Table, String> {
    let mut parts = spec.trim().split(',');
    let head = parts.next().unwrap_or_default();
    let (kind, at) = head
        .split_once('@')
        .ok_or_else(|| format!("`{spec}`: expected KIND@GEAR…"))?;
    let (gear, tooth_number) = if tooth {
        let (gear, k) = at
            .split_once('#')
            .ok_or_else(|| format!("`{spec}`: expected KIND@GEAR#TOOTH"))?;
        let k: i64 = k
            .trim()
            .parse()
            .map_err(|_| format!("`{spec}`: tooth `{k}` is not an integer"))?;
        (gear, Some(k))
    } else {
        (at, None)
    };
    let mut t = toml::Table::new();
    t.insert("kind".into(), kind.trim().into());
    t.insert("gear".into(), gear.trim().into());
    if let Some(k) = tooth_number {
        t.insert("tooth".into(), k.into());
    }
    params(parts, t, spec)
}

/// The `key=value` parameters of a spec into `t` (see [`spec_table`]).
fn params<'a>(
    parts: impl Iterator<Item = &'a str>,
    mut t: toml::Table,
    spec: &str,
) -> Result<toml::Table, String> {
    let value = |v: &str| -> toml::Value {
        v.parse::<f64>()
            .map_or_else(|_| v.into(), toml::Value::Float)
    };
    let mut parts = parts.peekable();
    while let Some(p) = parts.next() {
        let (k, v) = p
            .split_once('=')
            .ok_or_else(|| format!("`{spec}`: `{p}` is not key=value"))?;
        let v = v.trim();
        let v = if let Some(first) = v.strip_prefix('[') {
            // A list runs over the commas that follow, to its `]`.
            let mut items = vec![first.to_string()];
            while !items.last().is_some_and(|x| x.ends_with(']')) {
                items.push(
                    parts
                        .next()
                        .ok_or_else(|| format!("`{spec}`: the list of `{k}` has no `]`"))?
                        .to_string(),
                );
            }
            let last = items.pop().unwrap_or_default();
            items.push(last.trim_end_matches(']').to_string());
            toml::Value::Array(items.iter().map(|x| value(x.trim())).collect())
        } else {
            value(v)
        };
        t.insert(k.trim().into(), v);
    }
    Ok(t)
}

/// A `[[faults]]` table as a fault spec: `kind`, `gear` and `tooth`, every other key a
/// parameter (`kind = "crack"`, `gear = "planet1"`, `tooth = 1`, `depth = 0.5` is
/// `crack@planet1#1,depth=0.5`). The mesh module checks the spec.
fn fault_spec(t: &toml::Table) -> Result<String, String> {
    table_spec(t, &["kind", "gear", "tooth"], &["kind", "gear", "tooth"])
}

/// A table as a spec `KIND@GEAR[#TOOTH],key=value,...`: the `head` keys (all required)
/// joined by `@` and `#`, every key not in `skip` a parameter (a list of numbers as
/// `[a,b,...]`, the `[[errors]]` tables' `errors_um` and `harmonics`).
fn table_spec(t: &toml::Table, head: &[&str], skip: &[&str]) -> Result<String, String> {
    let text = |k: &str| match t.get(k) {
        Some(toml::Value::String(s)) => Ok(s.clone()),
        Some(toml::Value::Integer(i)) => Ok(i.to_string()),
        Some(v) => Err(format!("`{k}` = {v} must be a string or an integer")),
        None => Err(format!(
            "`{k}` is required ({} and the kind's parameters)",
            head.join(", ")
        )),
    };
    let number = |k: &str, v: &toml::Value| match v {
        toml::Value::String(s) => Ok(s.clone()),
        toml::Value::Integer(i) => Ok(i.to_string()),
        toml::Value::Float(f) => Ok(f.to_string()),
        other => Err(format!("`{k}` = {other} must be a number or a string")),
    };
    let mut spec = text(head[0])?;
    for (sep, k) in ["@", "#"].iter().zip(&head[1..]) {
        spec.push_str(sep);
        spec.push_str(&text(k)?);
    }
    for (k, v) in t.iter().filter(|(k, _)| !skip.contains(&k.as_str())) {
        let v = match v {
            toml::Value::Array(items) => {
                let items: Result<Vec<String>, String> =
                    items.iter().map(|x| number(k, x)).collect();
                format!("[{}]", items?.join(","))
            }
            v => number(k, v)?,
        };
        spec.push_str(&format!(",{k}={v}"));
    }
    Ok(spec)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spec_becomes_the_table_that_reads_back_as_it() {
        // Parameters come back in key order (the table's): the specs below are written so.
        for (spec, tooth) in [
            ("crack@planet1#3,depth=0.5", true),
            ("spall@sun#2,length=0.2,start=0.3,width=0.5", true),
            ("pin@planet1,radial_um=-3,tangential_um=8", false),
            ("pitch@ring,errors_um=[1,-2.5,3]", false),
            ("profile@sun,amplitude_um=2,harmonics=[1,2]", false),
        ] {
            let t = spec_table(spec, tooth).unwrap();
            let head: &[&str] = if tooth {
                &["kind", "gear", "tooth"]
            } else {
                &["kind", "gear"]
            };
            assert_eq!(table_spec(&t, head, head).unwrap(), spec, "{t:?}");
        }
        assert!(
            spec_table("crack@planet1", true)
                .unwrap_err()
                .contains("#TOOTH")
        );
        assert!(
            spec_table("pitch@sun,errors_um=[1,2", false)
                .unwrap_err()
                .contains("`]`")
        );
    }
}
