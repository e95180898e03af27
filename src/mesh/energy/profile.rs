//! Tooth profiles in the tooth frame (y along the centreline from the gear centre, x the
//! half thickness): the involute and trochoidal fillet of a rack-generated external tooth
//! (fault-models §1.2–1.3) and the involute of an internal (ring) tooth (§3.1).

use crate::gearset::{ToothParams, involute};

/// A profile point: half thickness x, height y, and |dy/dt| for the profile parameter t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    pub x_m: f64,
    pub y_m: f64,
    pub dy_m: f64,
}

/// An external tooth: involute above the form circle, trochoid below it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExternalProfile {
    /// Base circle radius r_b, m.
    pub base_radius_m: f64,
    /// Pitch circle radius, m.
    pub pitch_radius_m: f64,
    /// Root circle radius, m.
    pub root_radius_m: f64,
    /// α2 = π/(2z) + inv α0: half tooth angle on the base circle.
    pub alpha2: f64,
    /// τ at the form circle (start of the involute).
    pub tau_form: f64,
    /// τ at the tip.
    pub tau_tip: f64,
    /// Pressure angle α0, rad.
    pub alpha0: f64,
    /// Trochoid constants: depth a_1 of the cutter tip-circle centre below the rack pitch
    /// line, its distance b_1 from the tooth centreline, and the tip radius ρ.
    a1: f64,
    b1: f64,
    rho: f64,
}

impl ExternalProfile {
    /// The profile of a `z`-tooth external gear of `t` at pressure angle `alpha0`.
    pub fn new(t: &ToothParams, z: u32, alpha0: f64) -> Self {
        let c = t.circles(z, false, alpha0);
        let m = t.module_m;
        let rho = t.cutter_tip_radius_m();
        let alpha2 = std::f64::consts::PI / (2.0 * f64::from(z)) + involute(alpha0);
        let rb = c.base_radius_m;
        Self {
            base_radius_m: rb,
            pitch_radius_m: c.pitch_radius_m,
            root_radius_m: c.root_radius_m,
            alpha2,
            tau_form: c.form_roll_m / rb - alpha2,
            tau_tip: c.tip_roll_m / rb - alpha2,
            alpha0,
            a1: t.dedendum_coeff * m - rho,
            b1: std::f64::consts::PI * m / 4.0
                + t.addendum_coeff * m * alpha0.tan()
                + rho * alpha0.cos(),
            rho,
        }
    }

    /// Force angle α1 = s/r_b − α2 of a contact at roll length `roll_m` (§1.1).
    pub fn force_angle(&self, roll_m: f64) -> f64 {
        roll_m / self.base_radius_m - self.alpha2
    }

    /// Involute point at parameter τ (the force angle of a contact there), §1.2.
    pub fn involute(&self, tau: f64) -> ProfilePoint {
        let rb = self.base_radius_m;
        let u = tau + self.alpha2;
        let (s, c) = tau.sin_cos();
        ProfilePoint {
            x_m: rb * (u * c - s),
            y_m: rb * (u * s + c),
            dy_m: (rb * u * c).abs(),
        }
    }

    /// Trochoid point at the normal's angle γ ∈ [α0, π/2], §1.3.
    pub fn fillet(&self, gamma: f64) -> ProfilePoint {
        let rp = self.pitch_radius_m;
        let (sg, cg) = gamma.sin_cos();
        let phi = (self.a1 * cg / sg + self.b1) / rp;
        let d = self.a1 / sg + self.rho;
        let dphi = -self.a1 / (rp * sg * sg);
        let dd = -self.a1 * cg / (sg * sg);
        let (sgp, cgp) = (gamma - phi).sin_cos();
        ProfilePoint {
            x_m: rp * phi.sin() - d * cgp,
            y_m: rp * phi.cos() - d * sgp,
            dy_m: (-rp * phi.sin() * dphi - dd * sgp - d * cgp * (1.0 - dphi)).abs(),
        }
    }
}

/// An internal (ring) tooth: an involute from the tip to the root circle; the ring's
/// small shaper-cut fillet is neglected (§3.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InternalProfile {
    /// Base circle radius r_b, m.
    pub base_radius_m: f64,
    /// α2r = π/(2 z_r) − inv α0.
    pub alpha2r: f64,
    /// β′ at the root circle.
    pub beta_root: f64,
}

impl InternalProfile {
    /// The profile of a `z`-tooth ring of `t`.
    pub fn new(t: &ToothParams, z: u32, alpha0: f64) -> Self {
        let c = t.circles(z, true, alpha0);
        let rb = c.base_radius_m;
        let alpha2r = std::f64::consts::PI / (2.0 * f64::from(z)) - involute(alpha0);
        let root_roll = (c.root_radius_m.powi(2) - rb * rb).sqrt();
        Self {
            base_radius_m: rb,
            alpha2r,
            beta_root: root_roll / rb + alpha2r,
        }
    }

    /// Force angle β = s_r/r_b + α2r of a contact at the ring's roll length `roll_m`.
    pub fn force_angle(&self, roll_m: f64) -> f64 {
        roll_m / self.base_radius_m + self.alpha2r
    }

    /// Involute point at parameter β′, §3.1.
    pub fn involute(&self, beta: f64) -> ProfilePoint {
        let rb = self.base_radius_m;
        let u = beta - self.alpha2r;
        let (s, c) = beta.sin_cos();
        ProfilePoint {
            x_m: rb * (s - u * c),
            y_m: rb * (c + u * s),
            dy_m: (rb * u * c).abs(),
        }
    }
}
