//! Time-varying mesh stiffness (Eqs. 2–14, model-notes §6–7): a parabola per tooth pair,
//! tooth numbering, sun/ring phasing and a broken planet tooth.
//!
//! The contact position X of a mesh is measured in angular pitches: a tooth pair is in
//! contact for 0 ≤ X ≤ e (e the contact ratio). For planet n both meshes are driven by
//! the planet's spin relative to the carrier, γ = −φ_n / (2π/z_p) plus a phase offset.

mod phasing;

use crate::gearset::GearSet;

pub use phasing::MeshPhasing;

/// Which central gear a mesh is with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshKind {
    /// External mesh, sun–planet: the planet is the active gear (contact starts at its root).
    Sun,
    /// Internal mesh, ring–planet: the planet is passive in the carrier frame (contact
    /// starts at its tip).
    Ring,
}

/// The stiffness of one tooth pair over its contact, Eq. 3 with k_max, k_min from Eq. 4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairStiffness {
    /// k_max, N/m (at X = e/2).
    pub k_max_n_per_m: f64,
    /// k_min, N/m (at X = 0 and X = e).
    pub k_min_n_per_m: f64,
    /// Contact ratio e.
    pub contact_ratio: f64,
    a: f64,
    b: f64,
}

impl PairStiffness {
    /// Eq. 4: k_C = k_mean/(e(2/3 + m/3)) is k_max, k_min = m k_C. With this choice the
    /// time average of the mesh stiffness equals `k_mean`.
    pub fn from_mean(k_mean_n_per_m: f64, contact_ratio: f64, m: f64) -> Self {
        let e = contact_ratio;
        let k_max = k_mean_n_per_m / (e * (2.0 / 3.0 + m / 3.0));
        let k_min = m * k_max;
        let d = k_max - k_min;
        Self {
            k_max_n_per_m: k_max,
            k_min_n_per_m: k_min,
            contact_ratio: e,
            a: -4.0 * d / (e * e),
            b: 4.0 * d / e,
        }
    }

    /// Stiffness of a healthy pair at contact position `x` (pitches), N/m; 0 outside [0, e].
    #[inline]
    pub fn at(&self, x: f64) -> f64 {
        if (0.0..=self.contact_ratio).contains(&x) {
            (self.a * x + self.b) * x + self.k_min_n_per_m
        } else {
            0.0
        }
    }
}

/// A broken planet tooth (Eq. 13 and its ring-mesh mirror, A6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Breakage {
    /// Planet index, 0-based.
    pub planet: usize,
    /// Tooth number κ_p on that planet, 1-based (1..=z_p).
    pub tooth: u32,
    /// Breakage size p in [0, 1]: the lost fraction of the tooth's contact arc.
    pub size: f64,
}

/// The stiffness of a whole mesh (all pairs in contact) at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshState {
    /// k_m, N/m.
    pub stiffness_n_per_m: f64,
    /// n_mesh: tooth pairs geometrically in contact (a broken pair still counts).
    pub pairs_in_contact: u8,
    /// Contact position X of the newest pair, pitches in [0, 1).
    pub contact_position: f64,
    /// Planet tooth number (1-based) of the newest pair.
    pub newest_tooth: u32,
}

/// One tooth pair in contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairContact {
    /// Planet tooth number, 1-based (0 where teeth are not numbered).
    pub planet_tooth: u32,
    /// Contact position along the path of contact, pitches in [0, ε].
    pub position: f64,
    /// This pair's stiffness, N/m (0 for the lost part of a broken tooth).
    pub stiffness_n_per_m: f64,
}

/// The mesh-stiffness function of one gear set: everything needed to turn planet spins
/// into the 2N mesh stiffnesses. Order of meshes: sun–planet 1..N, then ring–planet 1..N.
#[derive(Debug, Clone)]
pub struct MeshModel {
    pub sun_pair: PairStiffness,
    pub ring_pair: PairStiffness,
    pub planet_teeth: u32,
    pub phasing: MeshPhasing,
    pub breakage: Option<Breakage>,
}

impl MeshModel {
    /// Builds the mesh model of `gs`, with an optional broken tooth.
    pub fn new(gs: &GearSet, breakage: Option<Breakage>) -> Self {
        let e = gs.contact_ratio;
        Self {
            sun_pair: PairStiffness::from_mean(gs.mesh.sun_mean_n_per_m, e, gs.mesh.m_external),
            ring_pair: PairStiffness::from_mean(gs.mesh.ring_mean_n_per_m, e, gs.mesh.m_internal),
            planet_teeth: gs.teeth.planet,
            phasing: MeshPhasing::new(gs),
            breakage: breakage.filter(|b| b.size > 0.0),
        }
    }

    /// Number of planets N.
    pub fn planet_count(&self) -> usize {
        self.phasing.sun_offset_pitch.len()
    }

    /// State of one mesh of planet `planet` whose spin relative to the carrier is
    /// `planet_spin_rad` (φ_n).
    #[inline]
    pub fn mesh(&self, kind: MeshKind, planet: usize, planet_spin_rad: f64) -> MeshState {
        self.evaluate(kind, planet, planet_spin_rad, true)
    }

    /// k_m of one mesh, N/m: [`Self::mesh`] without the tooth numbering where no tooth of
    /// this planet is broken (the step loop's fast path).
    #[inline]
    pub fn stiffness(&self, kind: MeshKind, planet: usize, planet_spin_rad: f64) -> f64 {
        self.evaluate(kind, planet, planet_spin_rad, false)
            .stiffness_n_per_m
    }

    /// The tooth pairs of one mesh in contact (newest first), with each pair's stiffness:
    /// what the explorer lights. Their stiffnesses sum to [`Self::mesh`]'s k_m.
    pub fn contacts(
        &self,
        kind: MeshKind,
        planet: usize,
        planet_spin_rad: f64,
    ) -> Vec<PairContact> {
        let mut out = Vec::with_capacity(3);
        self.for_each_pair(kind, planet, planet_spin_rad, true, |c| out.push(c));
        out
    }

    #[inline]
    fn evaluate(
        &self,
        kind: MeshKind,
        planet: usize,
        planet_spin_rad: f64,
        number_teeth: bool,
    ) -> MeshState {
        let mut k = 0.0;
        let mut pairs = 0u8;
        let (x, newest) = self.for_each_pair(kind, planet, planet_spin_rad, number_teeth, |c| {
            k += c.stiffness_n_per_m;
            pairs += 1;
        });
        MeshState {
            stiffness_n_per_m: k,
            pairs_in_contact: pairs,
            contact_position: x,
            newest_tooth: newest,
        }
    }

    /// Calls `f` for every pair in contact; returns (X of the newest pair, its tooth).
    #[inline]
    fn for_each_pair(
        &self,
        kind: MeshKind,
        planet: usize,
        planet_spin_rad: f64,
        number_teeth: bool,
        mut f: impl FnMut(PairContact),
    ) -> (f64, u32) {
        let z = self.planet_teeth;
        let (pair, offset, kappa0) = match kind {
            MeshKind::Sun => (&self.sun_pair, self.phasing.sun_offset_pitch[planet], 1),
            MeshKind::Ring => (
                &self.ring_pair,
                self.phasing.ring_offset_pitch[planet],
                1 + self.phasing.ring_tooth_offset,
            ),
        };
        let gamma = -planet_spin_rad * f64::from(z) / std::f64::consts::TAU + offset;
        let base = gamma.floor();
        let x = gamma - base;
        let broken = self
            .breakage
            .filter(|b| b.planet == planet)
            .map(|b| (b.tooth, b.size));
        // Tooth of the newest pair: mod(floor(γ) + κ0 − 1, z) + 1 (Eq. 7, as intended), in
        // f64 so that a diverged (huge or NaN) spin cannot overflow an integer.
        let newest = if number_teeth || broken.is_some() {
            (base + f64::from(kappa0) - 1.0).rem_euclid(f64::from(z)) as u32 + 1
        } else {
            0
        };
        let e = pair.contact_ratio;
        let mut xi = x;
        let mut tooth = newest;
        while xi <= e {
            let healthy = pair.at(xi);
            let k = match broken {
                Some((bt, p)) if bt == tooth => match kind {
                    MeshKind::Sun if xi > (1.0 - p) * e => 0.0,
                    MeshKind::Ring if xi < p * e => 0.0,
                    _ => healthy,
                },
                _ => healthy,
            };
            f(PairContact {
                planet_tooth: tooth,
                position: xi,
                stiffness_n_per_m: k,
            });
            xi += 1.0;
            tooth = if tooth <= 1 { z } else { tooth - 1 };
        }
        (x, newest)
    }

    /// Fills `out` (length 2N) with the stiffness of every mesh, N/m, for planet spins
    /// `planet_spin_rad` (length N).
    #[inline]
    pub fn all_stiffness(&self, planet_spin_rad: &[f64], out: &mut [f64]) {
        let n = planet_spin_rad.len();
        for (p, &phi) in planet_spin_rad.iter().enumerate() {
            out[p] = self.stiffness(MeshKind::Sun, p, phi);
            out[n + p] = self.stiffness(MeshKind::Ring, p, phi);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn parabola_hits_its_ends_and_peak() {
        let p = PairStiffness::from_mean(5e8, 1.24, 0.67);
        assert_relative_eq!(p.at(0.0), p.k_min_n_per_m, max_relative = 1e-12);
        assert_relative_eq!(p.at(1.24), p.k_min_n_per_m, max_relative = 1e-12);
        assert_relative_eq!(p.at(0.62), p.k_max_n_per_m, max_relative = 1e-12);
        assert_eq!(p.at(1.25), 0.0);
    }

    #[test]
    fn contacts_sum_to_the_mesh_stiffness_and_lose_the_broken_arc() {
        let gs = GearSet::load("yang2017").unwrap();
        let broken = Breakage {
            planet: 0,
            tooth: 1,
            size: 1.0,
        };
        let healthy = MeshModel::new(&gs, None);
        let faulty = MeshModel::new(&gs, Some(broken));
        let mut lost = 0;
        // One planet revolution in 500 steps, both meshes of planet 1.
        for i in 0..500 {
            let phi = -std::f64::consts::TAU * f64::from(i) / 500.0;
            for kind in [MeshKind::Sun, MeshKind::Ring] {
                for m in [&healthy, &faulty] {
                    let c = m.contacts(kind, 0, phi);
                    let sum: f64 = c.iter().map(|p| p.stiffness_n_per_m).sum();
                    // Same loop as the stepper's: equal to rounding.
                    assert_relative_eq!(
                        sum,
                        m.mesh(kind, 0, phi).stiffness_n_per_m,
                        max_relative = 1e-12
                    );
                    assert_eq!(c.len(), usize::from(m.mesh(kind, 0, phi).pairs_in_contact));
                }
                let c = faulty.contacts(kind, 0, phi);
                lost += c
                    .iter()
                    .filter(|p| p.planet_tooth == 1 && p.stiffness_n_per_m == 0.0)
                    .count();
            }
        }
        // With p = 1 tooth 1 carries nothing in either mesh for ε pitches of 35 each:
        // 2 meshes × 500 × 1.24 / 35 ≈ 35 samples, ±2 for where the grid falls.
        assert!(
            (33..=38).contains(&lost),
            "{lost} samples with tooth 1 unloaded"
        );
    }
}
