//! The fillet-foundation (gear body) compliance of an external tooth: Sainsot, Velex &
//! Duverger, J. Mech. Des. 126 (2004), fault-models §2.4.

use crate::gearset::ToothParams;

/// Sainsot's coefficient X* = A/θ² + B h² + C h/θ + D/θ + E h + F (fault-models §2.4).
fn sainsot(c: [f64; 6], h: f64, theta: f64) -> f64 {
    c[0] / (theta * theta) + c[1] * h * h + c[2] * h / theta + c[3] / theta + c[4] * h + c[5]
}

const L_STAR: [f64; 6] = [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045];
const M_STAR: [f64; 6] = [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086];
const P_STAR: [f64; 6] = [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236];
const Q_STAR: [f64; 6] = [
    -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
];

/// The bands inside which ROSS accepts Sainsot's coefficients (fault-models §2.4); outside
/// them the fit is extrapolated (a warning, not an error).
const BANDS: [(&str, f64, f64); 4] = [
    ("L*", 6.82, 6.94),
    ("M*", 1.08, 3.29),
    ("P*", 2.56, 13.47),
    ("Q*", 0.141, 0.62),
];

/// The fillet-foundation (gear body) compliance of an external tooth, Sainsot et al.
/// 2004 with u_f measured to where the line of action crosses the centreline and θ_f at
/// the fillet's true root point (convention P of fault-models §0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foundation {
    /// L*, M*, P*, Q*.
    pub coefficients: [f64; 4],
    base_radius_m: f64,
    root_radius_m: f64,
    root_thickness_m: f64,
    e_l: f64,
}

impl Foundation {
    /// The foundation of a `z`-tooth gear of `t` with bore radius `bore_radius_m`.
    pub fn new(t: &ToothParams, z: u32, alpha0: f64, bore_radius_m: f64) -> Self {
        let c = t.circles(z, false, alpha0);
        let h = c.root_radius_m / bore_radius_m;
        let rho = t.cutter_tip_radius_coeff;
        let theta = (std::f64::consts::FRAC_PI_2
            + 2.0 * alpha0.tan() * (t.dedendum_coeff - rho)
            + 2.0 * rho / alpha0.cos())
            / f64::from(z);
        Self {
            coefficients: [L_STAR, M_STAR, P_STAR, Q_STAR].map(|k| sainsot(k, h, theta)),
            base_radius_m: c.base_radius_m,
            root_radius_m: c.root_radius_m,
            root_thickness_m: 2.0 * c.root_radius_m * theta,
            e_l: t.youngs_modulus_pa * t.face_width_m,
        }
    }

    /// 1/k_f for a contact with force angle `alpha1`, m/N.
    pub fn compliance(&self, alpha1: f64) -> f64 {
        let [l, m, p, q] = self.coefficients;
        let c = alpha1.cos();
        let u = (self.base_radius_m / c - self.root_radius_m) / self.root_thickness_m;
        c * c / self.e_l * (l * u * u + m * u + p * (1.0 + q * alpha1.tan().powi(2)))
    }

    /// The coefficients outside ROSS's bands, as "M* = 1.05 outside [1.08, 3.29]".
    pub fn out_of_band(&self) -> Vec<String> {
        BANDS
            .iter()
            .zip(self.coefficients)
            .filter(|((_, lo, hi), v)| !(lo..=hi).contains(&v))
            .map(|((n, lo, hi), v)| format!("{n} = {v:.4} outside [{lo}, {hi}]"))
            .collect()
    }
}
