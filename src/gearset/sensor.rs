//! Where the accelerometer sits and how it is sampled (preset `[sensor]`, issue 12).
//!
//! Two sensor models:
//! - `paper`: Eq. 18 of Yang, Jiang & Han (2017), s = ü_rY + r_r θ̈_rZ, the ring's
//!   acceleration at the sensor radius (the default, and the reproduction's).
//! - `transfer-path`: an accelerometer fixed on the housing at `angle_deg`. Each planet's
//!   ring-mesh force reaches it through a path whose gain is a Hann window of the planet's
//!   angular distance d from the sensor, h(d) = cos²(π d / (2 w)) for |d| < w
//!   (w = `width_deg`), 0 beyond; the sun-mesh forces reach it through a constant gain
//!   (`sun_path_gain`: the sun shaft and bearings). The forces are the dynamic parts of
//!   the mesh forces (minus the quasi-static share T_s/(N r_bs) of the current load),
//!   summed and divided by `effective_mass_kg` to give an acceleration; `mesh_force`
//!   ([`MeshForce`]) says which force: the total one of the equation of motion (the
//!   default) or its elastic part.
//!   This is the amplitude-modulation model of McFadden & Smith (J. Sound Vib. 1985),
//!   Inalpolat & Kahraman (J. Sound Vib. 2009) and Feng & Zuo (MSSP 2012), with the
//!   window shape and width, the sun path and the scaling mass as documented parameters.
//!
//! Sampling: `point` takes the sensor value at every (1/fs)/dt-th integration step, with
//! no anti-alias filter (the paper's scheme, readings §15); `antialiased` low-pass
//! filters the per-step signal (a Kaiser-windowed FIR, see [`crate::signal::decimator`])
//! and then decimates it, as a data-acquisition system does.

use serde::{Deserialize, Serialize};

/// Which sensor signals a run computes (preset `[sensor] model`, CLI `--sensor`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum SensorModel {
    /// Eq. 18: the ring's acceleration at the sensor radius.
    #[default]
    Paper,
    /// A housing accelerometer fed by the mesh forces through angle-dependent paths.
    TransferPath,
    /// Both, side by side (the paper's is the one analysed).
    Both,
}

impl SensorModel {
    /// The name used in presets, on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::TransferPath => "transfer-path",
            Self::Both => "both",
        }
    }

    /// Whether the paper's ring sensor is output.
    pub fn has_paper(self) -> bool {
        self != Self::TransferPath
    }

    /// Whether the transfer-path sensor is computed.
    pub fn has_transfer_path(self) -> bool {
        self != Self::Paper
    }
}

/// How the sensor signal is turned into samples (`[sensor] sampling`, `--sampling`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Sampling {
    /// Every (1/fs)/dt-th step's value, no anti-alias filter (the paper).
    #[default]
    Point,
    /// Low-pass FIR (pass band to 0.4 fs, ≥ 80 dB from 0.5 fs) on every step, then
    /// decimation.
    Antialiased,
}

impl Sampling {
    /// The name used in presets, on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::Point => "point",
            Self::Antialiased => "antialiased",
        }
    }
}

/// Which mesh force the transfer path hears (`[sensor] mesh_force`, `--mesh-force`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum MeshForce {
    /// What the teeth push with in the equation of motion: the spring's force and the
    /// mesh damping's, k_j (δ_j + β δ̇_j) (Rayleigh's stiffness-proportional damping
    /// acts on each mesh as a damper β k_j beside its spring), the force that accelerates
    /// the ring.
    #[default]
    Total,
    /// The spring's force alone, k_j δ_j (the mesh damping's force left out: it grows
    /// with frequency, ω β of the spring's, 0.44 at 10 kHz for β = 7e-6 s).
    Elastic,
}

impl MeshForce {
    /// The name used in presets, on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::Total => "total",
            Self::Elastic => "elastic",
        }
    }
}

/// The sensor of a gear set, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sensor {
    /// Which sensor signals a run computes.
    pub model: SensorModel,
    /// Point sampling or anti-alias filtered.
    pub sampling: Sampling,
    /// Angle of the housing accelerometer, rad, in [0, 2π) (counter-clockwise from +x,
    /// the frame of the planet angles).
    pub angle_rad: f64,
    /// Half-width w of the Hann window of the ring-mesh paths, rad, in (0, π/N] (the
    /// window's full width at most the planet spacing 2π/N).
    pub half_width_rad: f64,
    /// Gain of the sun-mesh path relative to a planet at the sensor (≥ 0).
    pub sun_path_gain: f64,
    /// Mass that turns the summed path force into the sensor's acceleration, kg.
    pub effective_mass_kg: f64,
    /// The mesh force the transfer path hears.
    pub mesh_force: MeshForce,
}

/// `[sensor]` as written in a preset (every key optional).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SensorFile {
    #[serde(default)]
    model: SensorModel,
    #[serde(default)]
    sampling: Sampling,
    #[serde(default)]
    angle_deg: f64,
    width_deg: Option<f64>,
    #[serde(default = "default_sun_gain")]
    sun_path_gain: f64,
    effective_mass_kg: Option<f64>,
    #[serde(default)]
    mesh_force: MeshForce,
}

fn default_sun_gain() -> f64 {
    0.1
}

impl SensorFile {
    /// The checked sensor for `planets` planets; `ring_mass_kg` is the default effective
    /// mass, 180°/N the default half-width. The error is (field, reason).
    pub(crate) fn build(
        &self,
        planets: usize,
        ring_mass_kg: f64,
    ) -> Result<Sensor, (&'static str, String)> {
        let half_width_deg = self.width_deg.unwrap_or(180.0 / planets as f64);
        let mut s = Sensor {
            model: self.model,
            sampling: self.sampling,
            angle_rad: self.angle_deg.to_radians(),
            half_width_rad: half_width_deg.to_radians(),
            sun_path_gain: self.sun_path_gain,
            effective_mass_kg: self.effective_mass_kg.unwrap_or(ring_mass_kg),
            mesh_force: self.mesh_force,
        };
        s.set_angle_deg(self.angle_deg)?;
        s.set_width_deg(half_width_deg, planets)?;
        if !(s.sun_path_gain.is_finite() && s.sun_path_gain >= 0.0) {
            return Err((
                "sun_path_gain",
                format!("must be a finite number >= 0, got {}", s.sun_path_gain),
            ));
        }
        if !(s.effective_mass_kg.is_finite() && s.effective_mass_kg > 0.0) {
            return Err((
                "effective_mass_kg",
                format!("must be a finite number > 0, got {}", s.effective_mass_kg),
            ));
        }
        Ok(s)
    }
}

impl Sensor {
    /// Sets the sensor angle, degrees in [0, 360); the error is (field, reason).
    pub fn set_angle_deg(&mut self, deg: f64) -> Result<(), (&'static str, String)> {
        if !(deg.is_finite() && (0.0..360.0).contains(&deg)) {
            return Err((
                "angle_deg",
                format!("must be in [0, 360) degrees, got {deg}"),
            ));
        }
        self.angle_rad = deg.to_radians();
        Ok(())
    }

    /// Sets the window half-width, degrees in (0, 180/N] (a window wider than the planet
    /// spacing would hear two planets through one path); the error is (field, reason).
    pub fn set_width_deg(
        &mut self,
        deg: f64,
        planets: usize,
    ) -> Result<(), (&'static str, String)> {
        let max = 180.0 / planets as f64;
        if !(deg.is_finite() && deg > 0.0 && deg <= max + 1e-9) {
            return Err((
                "width_deg",
                format!(
                    "must be in (0, {max}] degrees (half the planet spacing 360/{planets}), got {deg}"
                ),
            ));
        }
        self.half_width_rad = deg.to_radians();
        Ok(())
    }

    /// The highest frequency the sampled sensor signal carries at `fs_hz`, Hz: the
    /// anti-alias filter's pass-band edge 0.4 fs, or unlimited under point sampling.
    pub fn pass_band_hz(&self, fs_hz: f64) -> f64 {
        match self.sampling {
            Sampling::Antialiased => crate::signal::decimator::PASS_EDGE * fs_hz,
            Sampling::Point => f64::INFINITY,
        }
    }

    /// The Hann path gain of a planet at angle `planet_rad` (any turn), in [0, 1].
    pub fn path_gain(&self, planet_rad: f64) -> f64 {
        let turns = (planet_rad - self.angle_rad) / std::f64::consts::TAU;
        let d = (turns - turns.round()) * std::f64::consts::TAU;
        if d.abs() >= self.half_width_rad {
            0.0
        } else {
            let c = (std::f64::consts::FRAC_PI_2 * d / self.half_width_rad).cos();
            c * c
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(toml_text: &str) -> SensorFile {
        toml::from_str(toml_text).unwrap()
    }

    #[test]
    fn defaults_are_the_paper_sensor_with_half_spacing_windows() {
        let s = SensorFile::default().build(3, 2.35).unwrap();
        assert_eq!((s.model, s.sampling), (SensorModel::Paper, Sampling::Point));
        assert!((s.half_width_rad - 60f64.to_radians()).abs() < 1e-15);
        assert_eq!(s.effective_mass_kg, 2.35);
        assert_eq!(s.mesh_force, MeshForce::Total);
        assert_eq!(
            file("mesh_force = \"elastic\"")
                .build(3, 1.0)
                .unwrap()
                .mesh_force,
            MeshForce::Elastic
        );
    }

    #[test]
    fn each_window_hears_one_planet_at_a_time() {
        // Half-width 180°/N: a window as wide as the planet spacing, so at most one planet
        // is inside it at any carrier angle; the gain is 1 at the sensor, 1/2 at half the
        // half-width (cos² 45°) and 0 at its edge.
        let s = SensorFile::default().build(3, 1.0).unwrap();
        for i in 0..200 {
            let th = i as f64 * 0.0371;
            let heard = (0..3)
                .map(|p| s.path_gain(th + p as f64 * std::f64::consts::TAU / 3.0))
                .filter(|&g| g > 0.0)
                .count();
            assert!(heard <= 1, "θ = {th}: {heard} planets heard");
        }
        assert_eq!(s.path_gain(0.0), 1.0);
        assert!((s.path_gain(30f64.to_radians()) - 0.5).abs() < 1e-12);
        assert_eq!(s.path_gain(60f64.to_radians()), 0.0);
        assert_eq!(s.path_gain(-60f64.to_radians()), 0.0);
    }

    #[test]
    fn bad_values_name_the_field_and_range() {
        let e = file("angle_deg = 360.0").build(3, 1.0).unwrap_err();
        assert_eq!(e.0, "angle_deg");
        assert!(e.1.contains("[0, 360)") && e.1.contains("360"), "{e:?}");
        let e = file("width_deg = 70.0").build(3, 1.0).unwrap_err();
        assert_eq!(e.0, "width_deg");
        assert!(e.1.contains("(0, 60]") && e.1.contains("70"), "{e:?}");
        assert_eq!(
            file("angle_deg = -1.0").build(3, 1.0).unwrap_err().0,
            "angle_deg"
        );
        assert_eq!(
            file("effective_mass_kg = 0.0").build(3, 1.0).unwrap_err().0,
            "effective_mass_kg"
        );
        assert!(toml::from_str::<SensorFile>("sampling = \"smooth\"").is_err());
        assert!(toml::from_str::<SensorFile>("mesh_force = \"viscous\"").is_err());
    }
}
