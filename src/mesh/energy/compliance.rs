//! Single-tooth compliances by the potential-energy method (fault-models §2–3): bending,
//! shear and axial compression of the tooth as a cantilever of rectangular sections, and
//! the effective sections of a root crack (§6.1). The body term is in `foundation.rs`.
//!
//! Sources: Yang & Lin (1987) and Tian (2004) for the beam energies; Sainsot, Velex &
//! Duverger, J. Mech. Des. 126 (2004) for the foundation; Wu, Zuo & Parey (2008) and Chen &
//! Shao (2011) for the crack. The integrals are written in the profile parameter with
//! Gauss–Legendre quadrature (48 nodes per panel, panels broken at the crack's kinks).

use std::sync::OnceLock;

use gauss_quad::legendre::GaussLegendre;

use super::profile::{ExternalProfile, InternalProfile, ProfilePoint};
use crate::gearset::ToothParams;

/// Gauss–Legendre nodes per panel (fault-models §2.3: 24 already agree to 1e-6).
const NODES: usize = 48;

fn rule() -> &'static GaussLegendre {
    static RULE: OnceLock<GaussLegendre> = OnceLock::new();
    RULE.get_or_init(|| GaussLegendre::new(NODES.try_into().expect("48 > 0")))
}

/// The elastic constants a tooth's compliance needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub youngs_modulus_pa: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus_pa: f64,
    /// Face width L, m.
    pub face_width_m: f64,
}

impl Material {
    /// E, G = E/(2(1 + ν)) and L of `t`.
    pub fn of(t: &ToothParams) -> Self {
        Self {
            youngs_modulus_pa: t.youngs_modulus_pa,
            shear_modulus_pa: t.youngs_modulus_pa / (2.0 * (1.0 + t.poisson_ratio)),
            face_width_m: t.face_width_m,
        }
    }

    /// Linearised Hertz compliance of a pair of one material, 4(1 − ν²)/(π E L) (§2.1).
    pub fn hertz_compliance_m_per_n(t: &ToothParams) -> f64 {
        4.0 * (1.0 - t.poisson_ratio.powi(2))
            / (std::f64::consts::PI * t.youngs_modulus_pa * t.face_width_m)
    }
}

/// A root crack as the beam sees it (§6.1): above the mouth height the cracked side's
/// half thickness is at most `remaining_half_thickness_m` (h_q = x_m − q sin ν_c).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackSection {
    /// Height of the crack's mouth on the tooth's centreline axis, m.
    pub mouth_y_m: f64,
    /// The cracked side's half thickness left above the mouth, h_q, m.
    pub remaining_half_thickness_m: f64,
}

/// Section integrals over a stretch of profile, per unit face width and modulus:
/// i_k = ∫ y^k / I dy and j = ∫ 1 / A dy, so that for a contact with force angle α
/// 1/k = [r_b² i0 − 2 r_b cos α i1 + cos² α i2] / E + (1.2 cos² α / G + sin² α / E) j.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Moments {
    i0: f64,
    i1: f64,
    i2: f64,
    j: f64,
}

impl Moments {
    fn add(self, o: Self) -> Self {
        Self {
            i0: self.i0 + o.i0,
            i1: self.i1 + o.i1,
            i2: self.i2 + o.i2,
            j: self.j + o.j,
        }
    }

    /// ∫ over t in [t0, t1] of the profile `f`, split at `breaks`, with the sections of
    /// `crack` (healthy: A = 2xL, I = (2x)³L/12; cracked: A = L(x + x_cr), I = L(x + x_cr)³/12).
    fn over(
        f: impl Fn(f64) -> ProfilePoint,
        t0: f64,
        t1: f64,
        breaks: &[f64],
        crack: Option<CrackSection>,
        width_m: f64,
    ) -> Self {
        let (lo, hi) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
        let mut cuts: Vec<f64> = vec![lo];
        cuts.extend(breaks.iter().copied().filter(|&b| b > lo && b < hi));
        cuts.push(hi);
        cuts.sort_by(f64::total_cmp);
        let mut m = Self::default();
        for w in cuts.windows(2) {
            let part = |k: usize| {
                rule().integrate(w[0], w[1], |t| {
                    let p = f(t);
                    let x_cr = match crack {
                        Some(c) if p.y_m >= c.mouth_y_m => p.x_m.min(c.remaining_half_thickness_m),
                        _ => p.x_m,
                    };
                    let h = (p.x_m + x_cr).max(1e-12);
                    let area = width_m * h;
                    let inertia = width_m * h * h * h / 12.0;
                    let v = match k {
                        0 => 1.0 / inertia,
                        1 => p.y_m / inertia,
                        2 => p.y_m * p.y_m / inertia,
                        _ => 1.0 / area,
                    };
                    v * p.dy_m
                })
            };
            m = m.add(Self {
                i0: part(0),
                i1: part(1),
                i2: part(2),
                j: part(3),
            });
        }
        m
    }

    fn compliance(&self, mat: &Material, base_radius_m: f64, alpha: f64) -> f64 {
        let (s, c) = alpha.sin_cos();
        let rb = base_radius_m;
        (rb * rb * self.i0 - 2.0 * rb * c * self.i1 + c * c * self.i2) / mat.youngs_modulus_pa
            + (1.2 * c * c / mat.shear_modulus_pa + s * s / mat.youngs_modulus_pa) * self.j
    }
}

/// The root of a monotonic `f` on [a, b] by bisection (None without a sign change).
fn bisect(f: impl Fn(f64) -> f64, a: f64, b: f64) -> Option<f64> {
    let (mut lo, mut hi) = (a, b);
    let (flo, fhi) = (f(lo), f(hi));
    if flo == 0.0 {
        return Some(lo);
    }
    if flo.signum() == fhi.signum() {
        return None;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if f(mid).signum() == flo.signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// Bending + shear + axial compliance of an external tooth, healthy or cracked.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalBeam {
    /// The tooth's profile.
    pub profile: ExternalProfile,
    mat: Material,
    crack: Option<CrackSection>,
    /// The fillet's integrals (below every contact, so independent of it).
    fillet: Moments,
    /// Involute parameters where a crack puts a kink in the sections.
    involute_breaks: Vec<f64>,
}

impl ExternalBeam {
    /// The beam of `profile` with sections from `crack`.
    pub fn new(profile: ExternalProfile, mat: Material, crack: Option<CrackSection>) -> Self {
        let (g0, g1) = (profile.alpha0, std::f64::consts::FRAC_PI_2);
        let (mut fb, mut ib) = (Vec::new(), Vec::new());
        if let Some(c) = crack {
            let ym = |p: ProfilePoint| p.y_m - c.mouth_y_m;
            let xg = |p: ProfilePoint| p.x_m - c.remaining_half_thickness_m;
            fb.extend(bisect(|g| ym(profile.fillet(g)), g0, g1));
            fb.extend(bisect(|g| xg(profile.fillet(g)), g0, g1));
            ib.extend(bisect(
                |t| ym(profile.involute(t)),
                profile.tau_form,
                profile.tau_tip,
            ));
            ib.extend(bisect(
                |t| xg(profile.involute(t)),
                profile.tau_form,
                profile.tau_tip,
            ));
        }
        // The fillet in three panels of 48 nodes (fault-models §2.3), plus the crack's kinks.
        fb.extend([g0 + (g1 - g0) / 3.0, g0 + 2.0 * (g1 - g0) / 3.0]);
        let fillet = Moments::over(|g| profile.fillet(g), g0, g1, &fb, crack, mat.face_width_m);
        Self {
            profile,
            mat,
            crack,
            fillet,
            involute_breaks: ib,
        }
    }

    /// The crack mouth of §6.1: the profile point at the base circle when r_b > r_f (on
    /// the fillet), else just above the root circle. Returns (y_m, x_m).
    pub fn crack_mouth(profile: &ExternalProfile) -> (f64, f64) {
        let target = profile
            .base_radius_m
            .max(profile.root_radius_m * (1.0 + 1e-6));
        let radius = |g: f64| {
            let p = profile.fillet(g);
            p.x_m.hypot(p.y_m) - target
        };
        let g = bisect(radius, profile.alpha0, std::f64::consts::FRAC_PI_2)
            .unwrap_or(std::f64::consts::FRAC_PI_2);
        let p = profile.fillet(g);
        (p.y_m, p.x_m)
    }

    /// 1/k_b + 1/k_s + 1/k_a for a contact with force angle `alpha1`, m/N.
    pub fn compliance(&self, alpha1: f64) -> f64 {
        let p = &self.profile;
        let inv = Moments::over(
            |t| p.involute(t),
            p.tau_form,
            alpha1,
            &self.involute_breaks,
            self.crack,
            self.mat.face_width_m,
        );
        self.fillet
            .add(inv)
            .compliance(&self.mat, p.base_radius_m, alpha1)
    }
}

/// Bending + shear + axial compliance of a ring tooth (§3.2), from the contact outward
/// to the root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InternalBeam {
    /// The ring tooth's profile.
    pub profile: InternalProfile,
    mat: Material,
}

impl InternalBeam {
    /// The beam of `profile` in material `mat`.
    pub fn new(profile: InternalProfile, mat: Material) -> Self {
        Self { profile, mat }
    }

    /// Compliance for a contact with force angle `beta`, m/N.
    pub fn compliance(&self, beta: f64) -> f64 {
        let p = &self.profile;
        Moments::over(
            |b| p.involute(b),
            beta,
            p.beta_root,
            &[],
            None,
            self.mat.face_width_m,
        )
        .compliance(&self.mat, p.base_radius_m, beta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gearset::notes_tooth;

    fn close(got: f64, want: f64, rel: f64, what: &str) {
        assert!(
            (got - want).abs() <= rel * want.abs(),
            "{what}: {got:e} vs {want:e} (rel {rel})"
        );
    }

    #[test]
    fn external_tooth_matches_the_notes_table() {
        // fault-models §7.2, z = 35, at the form, pitch and tip circles. The table has 5-6
        // significant digits; 2e-4 allows for their rounding.
        let t = notes_tooth();
        let a0 = 20f64.to_radians();
        let p = ExternalProfile::new(&t, 35, a0);
        assert!((p.alpha2 - 0.0597843).abs() < 1e-7);
        let mat = Material::of(&t);
        let beam = ExternalBeam::new(p, mat, None);
        let f = super::super::foundation::Foundation::new(&t, 35, a0, t.planet_bore_radius_m);
        for (k, want) in f.coefficients.iter().zip([6.8909, 1.0929, 2.6516, 0.5221]) {
            close(*k, want, 1e-4, "Sainsot coefficient");
        }
        let rb = p.base_radius_m;
        let rp = p.pitch_radius_m;
        let pitch_roll = (rp * rp - rb * rb).sqrt();
        let a_pitch = p.force_angle(pitch_roll);
        close(a_pitch, 0.304186, 1e-5, "α1 at the pitch circle");
        close(p.tau_form, 0.126389, 1e-5, "α1 at the form circle");
        close(p.tau_tip, 0.455578, 1e-5, "α1 at the tip");
        // Bending + shear + axial, summed from the table's columns.
        close(
            beam.compliance(a_pitch),
            1.08872e-10 + 4.70798e-10 + 1.48711e-11,
            2e-4,
            "beam, pitch",
        );
        close(
            beam.compliance(p.tau_tip),
            1.08971e-9 + 9.60424e-10 + 7.38953e-11,
            2e-4,
            "beam, tip",
        );
        close(
            f.compliance(a_pitch),
            8.90175e-10,
            2e-4,
            "foundation, pitch",
        );
        close(
            f.compliance(p.tau_form),
            6.91664e-10,
            2e-4,
            "foundation, form",
        );
        close(
            Material::hertz_compliance_m_per_n(&t),
            2.81225e-10,
            1e-5,
            "Hertz",
        );
    }

    #[test]
    fn ring_tooth_matches_the_notes_table() {
        let t = notes_tooth();
        let p = InternalProfile::new(&t, 97, 20f64.to_radians());
        close(p.alpha2r, 0.00128939, 1e-4, "α2r");
        close(p.beta_root, 0.439013, 1e-5, "β_f");
        let beam = InternalBeam::new(p, Material::of(&t));
        close(
            beam.compliance(0.365260),
            5.66995e-11 + 4.01996e-10 + 1.88429e-11,
            2e-4,
            "ring, pitch",
        );
        close(
            beam.compliance(0.294983),
            9.97262e-10 + 1.00556e-9 + 2.97552e-11,
            2e-4,
            "ring, tip",
        );
    }

    #[test]
    fn crack_mouth_and_zero_crack() {
        let t = notes_tooth();
        let p = ExternalProfile::new(&t, 35, 20f64.to_radians());
        let (ym, xm) = ExternalBeam::crack_mouth(&p);
        // §7.4: y_m = 32.8214 mm, x_m = 2.1115 mm.
        assert!(
            (ym - 32.8214e-3).abs() < 1e-7 && (xm - 2.1115e-3).abs() < 1e-7,
            "{ym} {xm}"
        );
        let mat = Material::of(&t);
        let healthy = ExternalBeam::new(p, mat, None);
        let zero = ExternalBeam::new(
            p,
            mat,
            Some(CrackSection {
                mouth_y_m: ym,
                remaining_half_thickness_m: xm,
            }),
        );
        let deep = ExternalBeam::new(
            p,
            mat,
            Some(CrackSection {
                mouth_y_m: ym,
                remaining_half_thickness_m: 0.5 * xm,
            }),
        );
        for a in [p.tau_form, 0.3, p.tau_tip] {
            // A crack of depth 0 changes no section; the panel break moves the nodes, so
            // equality is to quadrature round-off (1e-9), not bit for bit.
            close(
                zero.compliance(a),
                healthy.compliance(a),
                1e-9,
                "zero crack",
            );
            assert!(deep.compliance(a) > healthy.compliance(a) * 1.01);
        }
    }
}
