//! Gear sets as data: presets (TOML), validation and kinematics.
//!
//! A [`GearSet`] holds every parameter of the paper's Table 1 in SI units, plus the
//! readings that the paper leaves open (see `docs/guide/src/readings.md`): each one is a
//! field here and a commented line in the preset, never a constant in the code.

mod contact;
mod daq;
pub mod errors;
mod friction;
pub mod geometry;
mod kinematics;
mod preset;
mod sensor;
pub(crate) mod spec_keys;
mod tooth;

use std::path::Path;

use serde::{Deserialize, Serialize};

pub use contact::{Contact, ContactModel, MAX_BACKLASH_UM};
pub use daq::{Accelerometer, Adc, Daq};
pub use friction::{DEFAULT_SMOOTHING_PITCH, Friction, MAX_FRICTION_COEFF};
pub use kinematics::{FaultyCentral, Kinematics};
pub use preset::{BUILTIN, spec_table};
pub use sensor::{MeshForce, Sampling, Sensor, SensorModel};
#[cfg(test)]
pub(crate) use tooth::notes_tooth;
pub use tooth::{ActivePath, GearCircles, StiffnessModel, ToothParams, involute};

/// Errors from loading or validating a gear set.
#[derive(Debug, thiserror::Error)]
pub enum GearSetError {
    /// The name is neither a built-in preset nor an existing file.
    #[error("unknown preset `{name}`: not a built-in preset ({available}) and no such file")]
    Unknown {
        /// The name given.
        name: String,
        /// The built-in presets' names.
        available: String,
    },
    /// The file could not be read.
    #[error("cannot read preset file `{path}`: {message}")]
    Io {
        /// The file.
        path: String,
        /// Why it could not be read.
        message: String,
    },
    /// The TOML is malformed, has a missing or unknown field, or a field of the wrong type.
    #[error("preset `{source_name}`: {message}")]
    Parse {
        /// The preset's name or file.
        source_name: String,
        /// The TOML parser's message.
        message: String,
    },
    /// A field has a value outside its allowed range.
    #[error("preset `{source_name}`: field `{field}` {reason}")]
    Invalid {
        /// The preset's name or file.
        source_name: String,
        /// The field, as `table.key`.
        field: String,
        /// What is wrong with its value, and the allowed range.
        reason: String,
    },
}

/// Tooth counts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Teeth {
    /// Teeth of the sun, z_s.
    pub sun: u32,
    /// Teeth of each planet, z_p.
    pub planet: u32,
    /// Teeth of the ring, z_r.
    pub ring: u32,
}

/// One value per body type (carrier, ring, sun, each planet).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bodies {
    /// The carrier's value.
    pub carrier: f64,
    /// The ring's value.
    pub ring: f64,
    /// The sun's value.
    pub sun: f64,
    /// Each planet's value.
    pub planet: f64,
}

/// Bearing stiffnesses in N/m: central members to ground (x and y), and the planet
/// bearing on its carrier pin (radial and tangential).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bearings(pub Bodies);

/// Torsional stiffnesses to ground in N m/rad (the paper's k_rτ, k_sw, k_cw, k_pw).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Torsion(pub Bodies);

/// Mesh-stiffness parameters (Eqs. 3–9).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeshParams {
    /// Mean sun–planet mesh stiffness, N/m.
    pub sun_mean_n_per_m: f64,
    /// Mean ring–planet mesh stiffness, N/m.
    pub ring_mean_n_per_m: f64,
    /// Eq. 4's coefficient m for the external (sun) mesh.
    pub m_external: f64,
    /// Eq. 4's coefficient m for the internal (ring) mesh.
    pub m_internal: f64,
    /// Contact-position offset of the ring mesh against the sun mesh of the same planet,
    /// in angular pitches (ambiguity A8; the paper uses 0).
    pub sun_ring_phase_pitch: f64,
    /// Δκ_p of Eq. 9: planet tooth number in the ring mesh minus the one in the sun mesh
    /// at the start (default ⌊z_p/2⌋ + 1).
    pub ring_tooth_offset: u32,
    /// The contact law when teeth separate (default `linear`, the paper's).
    pub contact: Contact,
    /// How the pair stiffness is computed (default `paper`, Eqs. 2–4).
    pub stiffness_model: StiffnessModel,
}

/// Rayleigh damping C = αM + βK(q).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Damping {
    /// α, 1/s.
    pub alpha_per_s: f64,
    /// β, s.
    pub beta_s: f64,
}

/// Which mass matrix the dynamic model uses (readings §3, A15).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum MassMatrixVariant {
    /// The paper's simplified, diagonal mass matrix (reproduces Table 2).
    #[default]
    Diagonal,
    /// Frame-transport cross terms kept (Lin–Parker kinetic energy).
    Consistent,
}

/// A documented departure from the paper's printed value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Erratum {
    /// The preset field it concerns.
    pub field: String,
    /// The value as the paper prints it.
    pub printed: String,
    /// The value the preset uses.
    pub used: String,
    /// Why (the evidence, with the guide's readings section).
    pub reason: String,
}

/// A planetary gear stage, SI units throughout.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GearSet {
    /// The preset's name (`yang2017`, or the file's `name`).
    pub name: String,
    /// One line on what it is.
    pub description: String,
    /// Tooth counts.
    pub teeth: Teeth,
    /// Planet position angles ψ_n, rad (counter-clockwise from +x).
    pub planet_angles_rad: Vec<f64>,
    /// Masses, kg.
    pub mass_kg: Bodies,
    /// Moments of inertia about the body's own axis, kg m².
    pub inertia_kg_m2: Bodies,
    /// Carrier radius r_c (centre distance used for the orbital inertia), m.
    pub carrier_radius_m: f64,
    /// Ring base radius r_br, m.
    pub ring_base_radius_m: f64,
    /// Sun base radius r_bs, m.
    pub sun_base_radius_m: f64,
    /// Planet base radius r_bp, m.
    pub planet_base_radius_m: f64,
    /// Pressure angle α, rad.
    pub pressure_angle_rad: f64,
    /// Contact ratio e of Eq. 3 (the paper model uses one for both meshes; with `[tooth]`
    /// it is the sun–planet mesh's, from the geometry).
    pub contact_ratio: f64,
    /// Tooth geometry and material (`[tooth]`), required by the energy model.
    pub tooth: Option<ToothParams>,
    /// Flank sign σ of the line of action (A9): −1 is the flank loaded when the carrier
    /// drives counter-clockwise with the sun as output.
    pub flank_sign: f64,
    /// r_r of Eq. 18, m.
    pub sensor_radius_m: f64,
    /// The sensor model, its housing position and its sampling (`[sensor]`).
    pub sensor: Sensor,
    /// Mesh-stiffness parameters.
    pub mesh: MeshParams,
    /// Bearing stiffnesses, N/m.
    pub bearings_n_per_m: Bearings,
    /// Torsional stiffnesses to ground, N m/rad.
    pub torsion_n_m_per_rad: Torsion,
    /// Rayleigh damping.
    pub damping: Damping,
    /// Which mass matrix the dynamic model uses.
    pub mass_matrix: MassMatrixVariant,
    /// Eq. 15: drive torque per set speed, N m per rpm (the paper: 1 N m / 10 rpm).
    pub drive_torque_n_m_per_rpm: f64,
    /// "ratio" of Eq. 16.
    pub load_ratio: f64,
    /// The documented departures from the paper's printed values.
    pub errata: Vec<Erratum>,
    /// The preset's `[[faults]]` as fault specs (`KIND@GEAR#TOOTH,key=value…`), parsed
    /// and checked by the mesh module when a run is configured.
    pub fault_specs: Vec<String>,
    /// Manufacturing and assembly errors (`[[errors]]`, then any `--error`), parsed and
    /// checked against this gear set.
    pub errors: Vec<errors::ManufacturingError>,
    /// The measurement chain after the sensor (`[daq]`; off by default).
    pub daq: Daq,
    /// Tooth friction (`[mesh] friction_coeff`, `--friction`; off by default).
    pub friction: Friction,
}

impl GearSet {
    /// Loads a built-in preset by name, or a TOML file by path.
    pub fn load(name_or_path: &str) -> Result<Self, GearSetError> {
        if let Some((_, text)) = BUILTIN.iter().find(|(n, _)| *n == name_or_path) {
            return Self::from_toml(text, name_or_path);
        }
        let path = Path::new(name_or_path);
        if !path.exists() {
            return Err(GearSetError::Unknown {
                name: name_or_path.to_string(),
                available: BUILTIN
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        let text = std::fs::read_to_string(path).map_err(|e| GearSetError::Io {
            path: name_or_path.to_string(),
            message: e.to_string(),
        })?;
        Self::from_toml(&text, name_or_path)
    }

    /// Parses and validates TOML text; `source` names it in error messages.
    pub fn from_toml(text: &str, source: &str) -> Result<Self, GearSetError> {
        preset::PresetFile::parse(text, source)?.into_gear_set(source)
    }

    /// Whether the gear set has manufacturing errors or tooth friction: its planets need
    /// not share the load equally, so the commands report their load shares (a perfect
    /// one's are 1 and its outputs stay as they were).
    pub fn has_realism(&self) -> bool {
        !self.errors.is_empty() || self.friction.is_on()
    }

    /// Sets tooth friction's coefficient to `mu` (None keeps the preset's) and checks
    /// the friction settings: the error is (key, reason). The commands' `--friction` and
    /// the explorer's control.
    pub fn set_friction_coeff(&mut self, mu: Option<f64>) -> Result<(), (&'static str, String)> {
        if let Some(mu) = mu {
            self.friction.coeff = mu;
        }
        self.friction.check(self.contact_ratio)
    }

    /// Number of planets N.
    pub fn planet_count(&self) -> usize {
        self.planet_angles_rad.len()
    }

    /// Number of degrees of freedom of the planar model, 3(N + 3).
    pub fn dof_count(&self) -> usize {
        3 * (self.planet_count() + 3)
    }

    /// Kinematic ratio of the rigid train with the ring fixed, from base radii:
    /// θ_s/θ_c = 1 + r_br/r_bs (the model's own; the tooth-count ratio is [`Self::load_ratio`]).
    pub fn model_ratio(&self) -> f64 {
        1.0 + self.ring_base_radius_m / self.sun_base_radius_m
    }

    /// Planet spin relative to the carrier per unit carrier rotation in the rigid train,
    /// from base radii: φ_n/θ_c = −r_br/r_bp.
    pub fn model_planet_ratio(&self) -> f64 {
        -self.ring_base_radius_m / self.planet_base_radius_m
    }

    /// Planet spin relative to the carrier (rad) at time `t_s` of a rigid train turning at a
    /// constant `carrier_rpm` from θ_c = 0: φ_n = −(r_br/r_bp) Ω t.
    pub fn rigid_planet_spin_rad(&self, carrier_rpm: f64, t_s: f64) -> f64 {
        self.model_planet_ratio() * carrier_rpm * std::f64::consts::TAU / 60.0 * t_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_presets_load() {
        for (name, _) in BUILTIN {
            let gs = GearSet::load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(gs.name, *name);
            assert!(gs.planet_count() >= 3);
        }
    }

    #[test]
    fn unknown_preset_lists_builtins() {
        let e = GearSet::load("no-such-preset").unwrap_err().to_string();
        assert!(
            e.contains("yang2017") && e.contains("no-such-preset"),
            "{e}"
        );
    }

    #[test]
    fn bad_field_is_named() {
        let text = BUILTIN[0].1.replace("planet = 0.66", "planet = -0.66");
        let e = GearSet::from_toml(&text, "x.toml").unwrap_err().to_string();
        assert!(
            e.contains("x.toml") && e.contains("mass_kg.planet") && e.contains("-0.66"),
            "{e}"
        );
    }
}
