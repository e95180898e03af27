//! Involute tooth outlines for drawing (recorder, and later the explorer).
//!
//! Each gear is drawn from its tooth count, base radius and pressure angle: pitch radius
//! r = r_b / cos α, module m = 2r/z, tip radius r ± m and root radius r ∓ 1.25 m (external
//! ±, internal ∓). Flanks are involutes of the base circle (radial lines below it), with a
//! tooth thickness of half the pitch at the pitch circle. Outlines are in the gear's own
//! frame, metres, closed polylines.

use std::f64::consts::{PI, TAU};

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
    pub teeth: u32,
    pub base_radius_m: f64,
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
            half_pitch - (here - at_pitch)
        } else {
            half_pitch + at_pitch - here
        }
    }

    /// One tooth, centred on angle `centre`, from root to tip and back; `cut` ∈ [0, 1]
    /// removes that fraction of its height from the tip (a broken tooth).
    pub fn tooth(&self, centre: f64, cut: f64) -> Vec<[f64; 2]> {
        let (root, tip) = self.root_tip_radii_m();
        let top = tip + (root - tip) * cut.clamp(0.0, 1.0);
        let steps = 8;
        let radii: Vec<f64> = (0..=steps)
            .map(|i| root + (top - root) * i as f64 / steps as f64)
            .collect();
        let mut pts = Vec::with_capacity(2 * radii.len());
        for &rad in &radii {
            let a = centre - self.half_width(rad).max(0.0);
            pts.push([rad * a.cos(), rad * a.sin()]);
        }
        for &rad in radii.iter().rev() {
            let a = centre + self.half_width(rad).max(0.0);
            pts.push([rad * a.cos(), rad * a.sin()]);
        }
        pts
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
}
