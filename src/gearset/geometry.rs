//! Involute tooth outlines for drawing (recorder, and later the explorer).
//!
//! Each gear is drawn from its tooth count, base radius and pressure angle: pitch radius
//! r = r_b / cos α, module m = 2r/z, tip radius r ± m and root radius r ∓ 1.25 m (external
//! ±, internal ∓). Flanks are involutes of the base circle (radial lines below it), with a
//! tooth thickness of half the pitch at the pitch circle, and meet the root circle in a
//! circular root fillet of radius 0.38 m (ISO 53 basic rack, ρ_f = 0.38 m), smaller where
//! the tooth space is too narrow for it. Outlines are in the gear's own frame, metres,
//! closed polylines whose polar angle increases monotonically (star-shaped about the
//! centre, which the explorer's tessellation relies on).

use std::f64::consts::{PI, TAU};

use super::GearSet;

/// The three gears of a gear set as drawn, and where their teeth are: what the recorder
/// and the explorer share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearShapes {
    /// The sun as drawn.
    pub sun: GearShape,
    /// The ring as drawn.
    pub ring: GearShape,
    /// A planet as drawn.
    pub planet: GearShape,
}

impl GearShapes {
    /// The sun, ring and planet of `gs`.
    pub fn of(gs: &GearSet) -> Self {
        let shape = |teeth, base_radius_m, internal| GearShape {
            teeth,
            base_radius_m,
            pressure_angle_rad: gs.pressure_angle_rad,
            internal,
        };
        Self {
            sun: shape(gs.teeth.sun, gs.sun_base_radius_m, false),
            ring: shape(gs.teeth.ring, gs.ring_base_radius_m, true),
            planet: shape(gs.teeth.planet, gs.planet_base_radius_m, false),
        }
    }

    /// Outer radius of the ring's housing, m (1.12 × its pitch radius).
    pub fn housing_radius_m(&self) -> f64 {
        self.ring.pitch_radius_m() * 1.12
    }
}

/// Centre angle of tooth `tooth` (1-based) of planet `planet` (0-based) in the planet's
/// own frame, rad: tooth 1 faces the sun at t = 0 (it starts in the sun mesh), the others
/// follow a pitch apart.
pub fn planet_tooth_angle_rad(gs: &GearSet, planet: usize, tooth: u32) -> f64 {
    gs.planet_angles_rad[planet] + PI + (f64::from(tooth) - 1.0) * TAU / f64::from(gs.teeth.planet)
}

/// Centre angle of tooth `tooth` (1-based) of a central gear with `teeth` teeth in its own
/// frame, rad: tooth 1 at angle 0 (facing planet 1 at t = 0), numbered counter-clockwise
/// (the numbering of the mesh model's central teeth).
pub fn central_tooth_angle_rad(teeth: u32, tooth: u32) -> f64 {
    (f64::from(tooth) - 1.0) * TAU / f64::from(teeth)
}

/// The involute function inv(φ) = tan φ − φ.
fn inv(phi: f64) -> f64 {
    phi.tan() - phi
}

/// Polar angle of the involute (from the base circle) at radius `r`.
fn involute_angle(base: f64, r: f64) -> f64 {
    if r <= base {
        0.0
    } else {
        inv((base / r).acos())
    }
}

/// How a gear is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearShape {
    /// Number of teeth.
    pub teeth: u32,
    /// Base circle radius, m.
    pub base_radius_m: f64,
    /// Pressure angle, rad.
    pub pressure_angle_rad: f64,
    /// Ring gear (teeth pointing inwards).
    pub internal: bool,
}

impl GearShape {
    /// Pitch radius, m.
    pub fn pitch_radius_m(&self) -> f64 {
        self.base_radius_m / self.pressure_angle_rad.cos()
    }

    fn module_m(&self) -> f64 {
        2.0 * self.pitch_radius_m() / f64::from(self.teeth)
    }

    /// (root, tip) radii, m.
    pub fn root_tip_radii_m(&self) -> (f64, f64) {
        let (r, m) = (self.pitch_radius_m(), self.module_m());
        if self.internal {
            (r + 1.25 * m, r - m)
        } else {
            (r - 1.25 * m, r + m)
        }
    }

    /// Half the angular width of a tooth at radius `rad`, from its centre line.
    fn half_width(&self, rad: f64) -> f64 {
        let r = self.pitch_radius_m();
        let half_pitch = PI / f64::from(self.teeth) / 2.0;
        let at_pitch = involute_angle(self.base_radius_m, r);
        let here = involute_angle(self.base_radius_m, rad);
        // External teeth narrow outwards; internal teeth (the ring's spaces are involute
        // "teeth" of the cutter) widen outwards.
        if self.internal {
            half_pitch + (here - at_pitch)
        } else {
            half_pitch + at_pitch - here
        }
    }

    /// Root-fillet radius, m: 0.38 m, or what fits in the tooth space at the root.
    fn fillet_radius_m(&self) -> f64 {
        let (root, _) = self.root_tip_radii_m();
        let space = (PI / f64::from(self.teeth) - self.half_width(root).max(0.0)).max(0.0) * root;
        (0.38 * self.module_m()).min(0.95 * space)
    }

    /// Half-width at radius `rad` including the root fillet: a circle of radius ρ tangent
    /// to the (radial) flank and to the root circle adds ρ − √(ρ² − (ρ − h)²) of width at
    /// height h above the root.
    fn filleted_half_width(&self, rad: f64, root: f64, rho: f64) -> f64 {
        let h = (rad - root).abs();
        let extra = if h < rho {
            rho - (rho * rho - (rho - h) * (rho - h)).max(0.0).sqrt()
        } else {
            0.0
        };
        (self.half_width(rad).max(0.0) + extra / rad).min(PI / f64::from(self.teeth))
    }

    /// One tooth, centred on angle `centre`, from root to tip and back; `cut` ∈ [0, 1]
    /// removes that fraction of its height from the tip (a broken tooth).
    pub fn tooth(&self, centre: f64, cut: f64) -> Vec<[f64; 2]> {
        let (root, tip) = self.root_tip_radii_m();
        let top = tip + (root - tip) * cut.clamp(0.0, 1.0);
        let rho = self.fillet_radius_m();
        let dir = (tip - root).signum();
        // Denser sampling through the fillet, then evenly to the (cut) tip.
        let fillet_top = root + dir * rho.min((top - root).abs());
        let mut radii: Vec<f64> = (0..6)
            .map(|i| root + (fillet_top - root) * (1.0 - (f64::from(i) / 6.0 * PI / 2.0).cos()))
            .collect();
        let steps = 8;
        radii.extend(
            (0..=steps).map(|i| fillet_top + (top - fillet_top) * f64::from(i) / f64::from(steps)),
        );
        radii.dedup_by(|a, b| (*a - *b).abs() < 1e-15);
        let mut pts = Vec::with_capacity(2 * radii.len());
        for &rad in &radii {
            let a = centre - self.filleted_half_width(rad, root, rho);
            pts.push([rad * a.cos(), rad * a.sin()]);
        }
        for &rad in radii.iter().rev() {
            let a = centre + self.filleted_half_width(rad, root, rho);
            pts.push([rad * a.cos(), rad * a.sin()]);
        }
        pts
    }

    /// The point of the `+` flank (counter-clockwise side) of the tooth centred on
    /// `centre` at radius `rad`, moved `inset_m` into the tooth.
    fn flank_point(&self, centre: f64, rad: f64, inset_m: f64) -> [f64; 2] {
        let a = centre + self.half_width(rad).max(0.0) - inset_m / rad;
        [rad * a.cos(), rad * a.sin()]
    }

    /// Radius at fraction `f` of the tooth's height from its root (0) to its tip (1).
    pub fn radius_at(&self, f: f64) -> f64 {
        let (root, tip) = self.root_tip_radii_m();
        root + (tip - root) * f.clamp(0.0, 1.0)
    }

    /// A root crack drawn as a line: from its mouth on the `+` flank at the base circle
    /// (or just above the root) into the tooth, at `angle_rad` to the centreline and
    /// toward the root, `depth` of the way to the centreline (fault-models §6.1's q/q_ref).
    pub fn crack_line(&self, centre: f64, depth: f64, angle_rad: f64) -> Vec<[f64; 2]> {
        let (root, tip) = self.root_tip_radii_m();
        let r_m = if self.internal {
            root - 0.05 * (root - tip)
        } else {
            self.base_radius_m.max(root + 0.05 * (tip - root))
        };
        let x_m = r_m * self.half_width(r_m).max(0.0);
        let q = depth * x_m / angle_rad.sin();
        let a = self.flank_point(centre, r_m, 0.0);
        // Local axes: u radial outward, t towards the `+` flank.
        let (u, t) = ([centre.cos(), centre.sin()], [-centre.sin(), centre.cos()]);
        let down = if self.internal { 1.0 } else { -1.0 };
        let (dt, du) = (-angle_rad.sin() * q, down * angle_rad.cos() * q);
        vec![
            a,
            [a[0] + dt * t[0] + du * u[0], a[1] + dt * t[1] + du * u[1]],
        ]
    }

    /// A spall drawn as a notch of `depth_m` in the `+` flank between fractions `f0` and
    /// `f1` of the tooth's height.
    pub fn spall_notch(&self, centre: f64, f0: f64, f1: f64, depth_m: f64) -> Vec<[f64; 2]> {
        let (r0, r1) = (self.radius_at(f0), self.radius_at(f1));
        vec![
            self.flank_point(centre, r0, 0.0),
            self.flank_point(centre, r0, depth_m),
            self.flank_point(centre, r1, depth_m),
            self.flank_point(centre, r1, 0.0),
        ]
    }

    /// The whole outline, tooth k (1-based) centred on `first_tooth_angle + (k−1)·2π/z`;
    /// `broken` = (tooth, cut) draws that tooth truncated.
    pub fn outline(&self, first_tooth_angle: f64, broken: Option<(u32, f64)>) -> Vec<[f64; 2]> {
        let z = self.teeth;
        let mut pts = Vec::new();
        for k in 1..=z {
            let centre = first_tooth_angle + f64::from(k - 1) * TAU / f64::from(z);
            let cut = broken.filter(|b| b.0 == k).map_or(0.0, |b| b.1);
            pts.extend(self.tooth(centre, cut));
        }
        if let Some(&first) = pts.first() {
            pts.push(first);
        }
        pts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outline_spans_root_to_tip() {
        let g = GearShape {
            teeth: 35,
            base_radius_m: 0.05015,
            pressure_angle_rad: 24.6_f64.to_radians(),
            internal: false,
        };
        let (root, tip) = g.root_tip_radii_m();
        let pts = g.outline(0.0, None);
        let radii: Vec<f64> = pts
            .iter()
            .map(|p| (p[0] * p[0] + p[1] * p[1]).sqrt())
            .collect();
        let (lo, hi) = radii
            .iter()
            .fold((f64::MAX, 0.0_f64), |(a, b), &r| (a.min(r), b.max(r)));
        assert!((lo - root).abs() < 1e-12 && (hi - tip).abs() < 1e-12);
        // A fully broken tooth stops at the root.
        let t = g.tooth(0.0, 1.0);
        assert!(
            t.iter()
                .all(|p| ((p[0] * p[0] + p[1] * p[1]).sqrt() - root).abs() < 1e-12)
        );
        // Teeth are thinner at the tip than at the root (external gear).
        assert!(g.half_width(tip) < g.half_width(root));
    }

    #[test]
    fn ring_teeth_widen_towards_their_root_and_fillets_round_the_root() {
        let ring = GearShape {
            teeth: 96,
            base_radius_m: 0.1366,
            pressure_angle_rad: 24.6_f64.to_radians(),
            internal: true,
        };
        let (root, tip) = ring.root_tip_radii_m();
        assert!(root > tip);
        assert!(ring.half_width(tip) < ring.half_width(root));
        // The ring's spaces are narrow at its root: the fillet shrinks to fit, but is
        // there, and still leaves a gap between neighbouring teeth.
        let rho = ring.fillet_radius_m();
        assert!(rho > 0.0 && rho < 0.38 * ring.module_m(), "ρ = {rho}");
        assert!(ring.filleted_half_width(root, root, rho) < PI / 96.0);
        // A standard 20° external gear has room for the full ISO 53 fillet, 0.38 m (its
        // half-space at the root is 0.49 m); at 24.6° the root is fuller and ρ shrinks.
        let standard = |alpha_deg: f64| GearShape {
            teeth: 35,
            base_radius_m: 0.0175 * alpha_deg.to_radians().cos(),
            pressure_angle_rad: alpha_deg.to_radians(),
            internal: false,
        };
        let g20 = standard(20.0);
        assert!((g20.fillet_radius_m() - 0.38 * g20.module_m()).abs() < 1e-15);
        let g246 = standard(24.6);
        assert!(g246.fillet_radius_m() < 0.38 * g246.module_m());
        // The fillet widens the tooth at the root by ρ/r and not at all above h = ρ.
        let at_root = ring.filleted_half_width(root, root, rho) - ring.half_width(root);
        assert!((at_root - rho / root).abs() < 1e-12);
        let above = root - 1.01 * rho;
        assert_eq!(
            ring.filleted_half_width(above, root, rho),
            ring.half_width(above)
        );
    }

    #[test]
    fn outlines_are_star_shaped() {
        // Polar angle strictly increasing (mod 2π) along every outline: the explorer
        // triangulates each gear as a strip between the outline and a circle.
        for (teeth, base, internal) in [
            (27, 0.0379, false),
            (35, 0.05015, false),
            (96, 0.1366, true),
        ] {
            let g = GearShape {
                teeth,
                base_radius_m: base,
                pressure_angle_rad: 24.6_f64.to_radians(),
                internal,
            };
            let pts = g.outline(0.3, Some((2, 0.5)));
            let mut total = 0.0;
            for w in pts.windows(2) {
                let d = (w[1][1].atan2(w[1][0]) - w[0][1].atan2(w[0][0])).rem_euclid(TAU);
                assert!(d < 0.5, "z = {teeth}: step of {d} rad");
                total += d;
            }
            // Once round, to rounding.
            assert!((total - TAU).abs() < 1e-9, "z = {teeth}: {total}");
        }
    }
}
