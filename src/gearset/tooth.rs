//! Standard spur-tooth geometry, the `[tooth]` table of a preset (issue 10).
//!
//! Circles, form circles and the active path of contact of rack-generated standard gears
//! (no profile shift, standard centre distance), after `docs/guide/src/fault-models.md` §1.1,
//! §3.1, §4.2 and §4.3. The mesh module's energy-method stiffness builds on these; the
//! preset uses them to derive base radii, carrier radius and contact ratio.

use serde::{Deserialize, Serialize};

/// The `[tooth]` table as written in a preset (engineer's units).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ToothFile {
    module_mm: f64,
    face_width_mm: f64,
    #[serde(default = "one")]
    addendum_coeff: f64,
    #[serde(default = "dedendum")]
    dedendum_coeff: f64,
    #[serde(default = "cutter_tip")]
    cutter_tip_radius_coeff: f64,
    #[serde(default = "steel_e")]
    youngs_modulus_gpa: f64,
    #[serde(default = "steel_nu")]
    poisson_ratio: f64,
    bore_diameter_mm: BoreFile,
    rim_outer_diameter_mm: RimFile,
    #[serde(default)]
    ring_foundation_compliance_m_per_n: f64,
}

fn one() -> f64 {
    1.0
}
fn dedendum() -> f64 {
    1.25
}
fn cutter_tip() -> f64 {
    0.38
}
fn steel_e() -> f64 {
    206.0
}
fn steel_nu() -> f64 {
    0.3
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BoreFile {
    sun: f64,
    planet: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RimFile {
    ring: f64,
}

/// Tooth geometry and material of a standard spur stage, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ToothParams {
    /// Module m, m.
    pub module_m: f64,
    /// Face width L, m.
    pub face_width_m: f64,
    /// Addendum coefficient h_a* (1 for standard gears).
    pub addendum_coeff: f64,
    /// Dedendum coefficient h_a* + c* (1.25 for standard gears).
    pub dedendum_coeff: f64,
    /// Rack-cutter tip radius ρ/m (0.38 = c*/(1 − sin 20°) rounded, ISO 53).
    pub cutter_tip_radius_coeff: f64,
    /// Young's modulus E, Pa.
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν.
    pub poisson_ratio: f64,
    /// Hub bore radius of the sun, m (Sainsot's r_int, fault-models §2.4).
    pub sun_bore_radius_m: f64,
    /// Hub bore radius of each planet, m.
    pub planet_bore_radius_m: f64,
    /// Outer radius of the ring's rim, m (drawing and mass; the rim itself is rigid).
    pub ring_rim_outer_radius_m: f64,
    /// Constant foundation compliance of a ring tooth, m/N (fault-models §3.3: 0, a rigid
    /// rim, by default).
    pub ring_foundation_compliance_m_per_n: f64,
}

/// The circles of one gear (fault-models §1.1 external, §3.1 internal), m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearCircles {
    /// Number of teeth.
    pub teeth: u32,
    /// Internal gear (ring): tip inside, root outside.
    pub internal: bool,
    /// Pitch circle radius, m.
    pub pitch_radius_m: f64,
    /// Base circle radius, m.
    pub base_radius_m: f64,
    /// Tip circle radius, m.
    pub tip_radius_m: f64,
    /// Root circle radius, m.
    pub root_radius_m: f64,
    /// Roll length of the form circle (start of the involute) of an external gear, m.
    pub form_roll_m: f64,
    /// Roll length of the tip, √(r_a² − r_b²), m.
    pub tip_roll_m: f64,
}

/// The active path of contact along the line of action (fault-models §4.2–4.3), m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActivePath {
    /// s_A: start, measured from the first gear's base tangent point (the sun for the
    /// sun–planet mesh, the planet for the planet–ring mesh).
    pub start_m: f64,
    /// s_E: end.
    pub end_m: f64,
    /// a sin α0: distance between the two base tangent points.
    pub tangent_distance_m: f64,
    /// Base pitch p_b = π m cos α0.
    pub base_pitch_m: f64,
}

impl ActivePath {
    /// Contact ratio ε = (s_E − s_A)/p_b.
    pub fn contact_ratio(&self) -> f64 {
        (self.end_m - self.start_m) / self.base_pitch_m
    }
}

/// inv α = tan α − α.
pub fn involute(alpha: f64) -> f64 {
    alpha.tan() - alpha
}

impl ToothParams {
    /// Rack-cutter tip radius ρ, m.
    pub fn cutter_tip_radius_m(&self) -> f64 {
        self.cutter_tip_radius_coeff * self.module_m
    }

    /// Circles of a gear with `z` teeth at pressure angle `alpha0_rad`.
    pub fn circles(&self, z: u32, internal: bool, alpha0_rad: f64) -> GearCircles {
        let m = self.module_m;
        let rp = m * f64::from(z) / 2.0;
        let rb = rp * alpha0_rad.cos();
        let (ra, rf) = if internal {
            (rp - self.addendum_coeff * m, rp + self.dedendum_coeff * m)
        } else {
            (rp + self.addendum_coeff * m, rp - self.dedendum_coeff * m)
        };
        GearCircles {
            teeth: z,
            internal,
            pitch_radius_m: rp,
            base_radius_m: rb,
            tip_radius_m: ra,
            root_radius_m: rf,
            form_roll_m: rb * alpha0_rad.tan() - self.addendum_coeff * m / alpha0_rad.sin(),
            tip_roll_m: (ra * ra - rb * rb).max(0.0).sqrt(),
        }
    }

    /// Active path of the external sun–planet mesh, s measured from the sun's base tangent
    /// point: s_A = max(a sin α0 − s_tip,p, s_form,s), s_E = min(s_tip,s, a sin α0 − s_form,p).
    pub fn external_path(
        &self,
        sun: &GearCircles,
        planet: &GearCircles,
        alpha0: f64,
    ) -> ActivePath {
        let a = sun.pitch_radius_m + planet.pitch_radius_m;
        let l = a * alpha0.sin();
        ActivePath {
            start_m: (l - planet.tip_roll_m).max(sun.form_roll_m),
            end_m: sun.tip_roll_m.min(l - planet.form_roll_m),
            tangent_distance_m: l,
            base_pitch_m: std::f64::consts::PI * self.module_m * alpha0.cos(),
        }
    }

    /// Active path of the internal planet–ring mesh, s measured from the planet's base
    /// tangent point: s_E = s_tip,p, s_A = max(s_tip,r − a sin α0, s_form,p) (clipped at
    /// the planet's form circle, fault-models §4.3).
    pub fn internal_path(
        &self,
        planet: &GearCircles,
        ring: &GearCircles,
        alpha0: f64,
    ) -> ActivePath {
        let a = ring.pitch_radius_m - planet.pitch_radius_m;
        let l = a * alpha0.sin();
        ActivePath {
            start_m: (ring.tip_roll_m - l).max(planet.form_roll_m),
            end_m: planet.tip_roll_m,
            tangent_distance_m: l,
            base_pitch_m: std::f64::consts::PI * self.module_m * alpha0.cos(),
        }
    }
}

impl ToothFile {
    /// Validates and converts to SI; errors are (field under `tooth.`, reason).
    pub(crate) fn into_params(self) -> Result<ToothParams, (String, String)> {
        let bad = |f: &str, why: String| (format!("tooth.{f}"), why);
        let pos = |f: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(bad(f, format!("must be a finite number > 0, got {v}")))
            }
        };
        let range = |f: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && v > lo && v < hi {
                Ok(v)
            } else {
                Err(bad(f, format!("must be in ({lo}, {hi}), got {v}")))
            }
        };
        let mm = 1e-3;
        let addendum = range("addendum_coeff", self.addendum_coeff, 0.0, 2.0)?;
        let dedendum = range("dedendum_coeff", self.dedendum_coeff, addendum, 3.0)?;
        let rho = self.cutter_tip_radius_coeff;
        if !(rho.is_finite() && rho >= 0.0) {
            return Err(bad(
                "cutter_tip_radius_coeff",
                format!("must be a finite number >= 0, got {rho}"),
            ));
        }
        Ok(ToothParams {
            module_m: pos("module_mm", self.module_mm)? * mm,
            face_width_m: pos("face_width_mm", self.face_width_mm)? * mm,
            addendum_coeff: addendum,
            dedendum_coeff: dedendum,
            cutter_tip_radius_coeff: rho,
            youngs_modulus_pa: pos("youngs_modulus_gpa", self.youngs_modulus_gpa)? * 1e9,
            poisson_ratio: range("poisson_ratio", self.poisson_ratio, 0.0, 0.5)?,
            sun_bore_radius_m: pos("bore_diameter_mm.sun", self.bore_diameter_mm.sun)? * mm / 2.0,
            planet_bore_radius_m: pos("bore_diameter_mm.planet", self.bore_diameter_mm.planet)?
                * mm
                / 2.0,
            ring_rim_outer_radius_m: pos(
                "rim_outer_diameter_mm.ring",
                self.rim_outer_diameter_mm.ring,
            )? * mm
                / 2.0,
            ring_foundation_compliance_m_per_n: if self
                .ring_foundation_compliance_m_per_n
                .is_finite()
                && self.ring_foundation_compliance_m_per_n >= 0.0
            {
                self.ring_foundation_compliance_m_per_n
            } else {
                return Err(bad(
                    "ring_foundation_compliance_m_per_n",
                    format!(
                        "must be a finite number >= 0, got {}",
                        self.ring_foundation_compliance_m_per_n
                    ),
                ));
            },
        })
    }
}

/// Geometric checks of a stage with tooth counts `(sun, planet, ring)`: no undercut, the
/// bores inside the roots, the rim outside the ring's root, the ring's tip outside its
/// base circle and a cutter tip that fits the clearance. Errors are (field, reason).
pub(crate) fn check_stage(
    t: &ToothParams,
    teeth: (u32, u32, u32),
    alpha0: f64,
) -> Result<(), (String, String)> {
    let (zs, zp, zr) = teeth;
    let max_rho = (t.dedendum_coeff - t.addendum_coeff) / (1.0 - alpha0.sin());
    if t.cutter_tip_radius_coeff > max_rho * (1.0 + 1e-3) {
        return Err((
            "tooth.cutter_tip_radius_coeff".into(),
            format!(
                "{} does not fit the clearance: at most (dedendum − addendum)/(1 − sin α0) = {max_rho:.4}",
                t.cutter_tip_radius_coeff
            ),
        ));
    }
    for (name, z, bore) in [
        ("sun", zs, t.sun_bore_radius_m),
        ("planet", zp, t.planet_bore_radius_m),
    ] {
        let c = t.circles(z, false, alpha0);
        if c.form_roll_m <= 0.0 {
            return Err((
                format!("teeth.{name}"),
                format!(
                    "{z} teeth are undercut at this pressure angle and addendum (form-circle roll length {:.3} mm <= 0); the energy model needs an involute above the fillet",
                    c.form_roll_m * 1e3
                ),
            ));
        }
        if bore >= c.root_radius_m {
            return Err((
                format!("tooth.bore_diameter_mm.{name}"),
                format!(
                    "{} mm must be smaller than the root diameter {:.3} mm",
                    bore * 2e3,
                    c.root_radius_m * 2e3
                ),
            ));
        }
    }
    let ring = t.circles(zr, true, alpha0);
    if ring.tip_radius_m <= ring.base_radius_m {
        return Err((
            "teeth.ring".into(),
            format!(
                "the ring's tip circle ({:.3} mm) lies inside its base circle ({:.3} mm)",
                ring.tip_radius_m * 1e3,
                ring.base_radius_m * 1e3
            ),
        ));
    }
    if t.ring_rim_outer_radius_m <= ring.root_radius_m {
        return Err((
            "tooth.rim_outer_diameter_mm.ring".into(),
            format!(
                "{} mm must exceed the ring's root diameter {:.3} mm",
                t.ring_rim_outer_radius_m * 2e3,
                ring.root_radius_m * 2e3
            ),
        ));
    }
    Ok(())
}

/// fault-models §7's tooth: m = 2 mm, L = 20 mm, ρ = c*m/(1 − sin 20°), 35 mm bores.
#[cfg(test)]
pub(crate) fn notes_tooth() -> ToothParams {
    ToothParams {
        module_m: 2e-3,
        face_width_m: 20e-3,
        addendum_coeff: 1.0,
        dedendum_coeff: 1.25,
        cutter_tip_radius_coeff: 0.25 / (1.0 - 20f64.to_radians().sin()),
        youngs_modulus_pa: 206e9,
        poisson_ratio: 0.3,
        sun_bore_radius_m: 17.5e-3,
        planet_bore_radius_m: 17.5e-3,
        ring_rim_outer_radius_m: 0.115,
        ring_foundation_compliance_m_per_n: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circles_and_paths_match_the_notes() {
        let t = notes_tooth();
        let a0 = 20f64.to_radians();
        let p = t.circles(35, false, a0);
        // fault-models §7.1 (5 significant digits).
        assert!((p.base_radius_m - 32.8892e-3).abs() < 1e-7);
        assert!((p.form_roll_m - 6.1231e-3).abs() < 1e-7);
        assert!((p.tip_roll_m - 16.9499e-3).abs() < 1e-7);
        let s = t.circles(27, false, a0);
        let ext = t.external_path(&s, &p, a0);
        // §7.3: s_A 4.2554, s_E 14.0455 mm for sun 27 / planet 35.
        assert!((ext.start_m - 4.2554e-3).abs() < 1e-7, "{}", ext.start_m);
        assert!((ext.end_m - 14.0455e-3).abs() < 1e-7, "{}", ext.end_m);
        let r = t.circles(97, true, a0);
        // §4.3: 35/97 clipped at the planet's form circle, ε = 1.8337.
        let int = t.internal_path(&p, &r, a0);
        assert!(
            (int.contact_ratio() - 1.8337).abs() < 1e-4,
            "{}",
            int.contact_ratio()
        );
        assert!((int.start_m - p.form_roll_m).abs() < 1e-12);
    }
}

/// Which mesh-stiffness model a gear set uses (`[mesh] stiffness_model`,
/// `--stiffness-model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum StiffnessModel {
    /// Eqs. 2–4: a parabola per tooth pair, scaled to the preset's mean stiffness.
    #[default]
    Paper,
    /// Potential-energy method from the `[tooth]` geometry (fault-models §1–4).
    Energy,
}

impl StiffnessModel {
    /// The name used in presets, on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Energy => "energy",
        }
    }
}
