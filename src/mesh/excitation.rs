//! The manufacturing errors of a gear set ([`crate::gearset::errors`]) as each mesh's
//! displacement excitation e_j(γ_j), m, positive where it presses the teeth together:
//! the term of the mesh deflection δ = b'q − e (realism; ARCHITECTURE.md, "Excitations
//! and split steps"). Every error is a function of the mesh's contact position γ (in
//! pitches), so e_j is tabulated once per run over one revolution of each gear and the
//! step only looks it up ([`Excitation::lanes`]).
//!
//! Mesh j (planet n, sun or ring mesh) sees:
//! - a **run-out** E of its central gear: the eccentricity, turning at the gear's rotation
//!   relative to the carrier (sun 2π(γ − o)/z_s, ring −2π(γ − o)/z_r, o the mesh's phase
//!   offset), projected on the line of action, e = E sin(β_j − ϑ) with β_j the line's
//!   angle (ψ_n ∓ σα, as the dynamic model's mesh vectors) and ϑ the eccentricity's;
//!   of its planet, turning at the planet's spin φ = −2π(γ − o)/z_p in the planet's frame,
//!   projected on the planet's entries of the mesh vector;
//! - a **pin error** (r, t) of its planet, and the carrier's run-out as the same vector on
//!   every pin: e = ±σ sin α r + cos α t (sun mesh +, ring mesh −), a constant;
//! - **pitch errors** of either gear: the mean of its pairs' teeth's errors, weighted by
//!   each pair's stiffness (the healthy or faulted pair curve of the mesh model);
//! - a **profile error** of either gear: A Σ_h c_h sin(2π h γ).
//!
//! The mesh vectors' entries are restated here from the gear set (the mesh module comes
//! before the dynamic model); `tests/errors.rs` checks them against
//! `dynamics::Model::mesh_vectors`.

// The lanes walk several fixed-size arrays in lockstep; index loops say that more plainly
// than nested zips and compile to the same code.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::TAU;

use super::MeshKind;
use super::model::{MeshModel, contact_gamma};
use super::periodic::{self, LineMemos, PeriodicTable, Positions};
use crate::gearset::GearSet;
use crate::gearset::errors::{ErrorGear, ManufacturingError};

/// What the step's excitation lookup keeps between steps for a kernel of M meshes (one
/// quantity: the sum of each mesh's central and planet tables, see [`LineMemos`]).
pub type ExcitationMemos<const M: usize> = LineMemos<M, 1>;

/// The excitation of one mesh: its central gear's part (period z_c, with the constants
/// and the profile errors) and its planet's (period z_p).
#[derive(Debug, Clone, PartialEq)]
struct MeshExcitation {
    central: PeriodicTable<1>,
    planet: PeriodicTable<1>,
}

/// Every mesh's excitation, in the 2N order (sun–planet 1..N, then ring–planet 1..N).
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    planet_teeth: f64,
    meshes: Vec<MeshExcitation>,
    /// The meshes' phase offsets, pitches (contiguous, for the lanes).
    offsets_pitch: Vec<f64>,
}

/// Each planet's pin displacement (radial, tangential), m: its pin errors and the
/// carrier's run-out projected on its radial and tangential directions.
pub fn pin_displacements_m(gs: &GearSet) -> Vec<(f64, f64)> {
    let mut out = vec![(0.0, 0.0); gs.planet_count()];
    for e in &gs.errors {
        match e {
            ManufacturingError::Pin(p) => {
                out[p.planet].0 += p.radial_m;
                out[p.planet].1 += p.tangential_m;
            }
            ManufacturingError::RunOut(r) if r.gear == ErrorGear::Carrier => {
                for (d, &psi) in out.iter_mut().zip(&gs.planet_angles_rad) {
                    d.0 += r.amplitude_m * (r.phase_rad - psi).cos();
                    d.1 += r.amplitude_m * (r.phase_rad - psi).sin();
                }
            }
            _ => {}
        }
    }
    out
}

/// The phase shift of each planet's (sun, ring) mesh, pitches, from its pin's
/// tangential displacement t: Δψ = t/r_c, −z_s Δψ/2π and +z_r Δψ/2π (the phasing's
/// signs, `phasing.rs`).
pub fn pin_phase_shifts_pitch(gs: &GearSet) -> Vec<(f64, f64)> {
    pin_displacements_m(gs)
        .iter()
        .map(|&(_, t)| {
            let turns = t / gs.carrier_radius_m / TAU;
            (
                -f64::from(gs.teeth.sun) * turns,
                f64::from(gs.teeth.ring) * turns,
            )
        })
        .collect()
}

/// The mesh vector's entries of mesh (`kind`, planet at `psi`): the central gear's
/// translation (x, y, carrier frame) and the planet's (ζ, η) — `dynamics::model`'s.
fn directions(gs: &GearSet, kind: MeshKind, psi: f64) -> ([f64; 2], [f64; 2]) {
    let (sigma, alpha) = (gs.flank_sign, gs.pressure_angle_rad);
    let (sa, ca) = alpha.sin_cos();
    match kind {
        MeshKind::Sun => {
            let b = psi - sigma * alpha;
            ([-b.sin(), b.cos()], [-sigma * sa, -ca])
        }
        MeshKind::Ring => {
            let b = psi + sigma * alpha;
            ([-b.sin(), b.cos()], [sigma * sa, -ca])
        }
    }
}

/// The compression added by moving a body by `d` along its entries `w` of a mesh vector:
/// −w·d (the compression is −w·q).
fn pressed(w: [f64; 2], d: [f64; 2]) -> f64 {
    -(w[0] * d[0] + w[1] * d[1])
}

/// Which tooth a pitch error of `gear` reads in mesh (`kind`, `planet`): the pair's
/// central tooth, its planet tooth, or none.
fn pitch_side(gear: ErrorGear, kind: MeshKind, planet: usize) -> Option<bool> {
    match gear {
        ErrorGear::Sun if kind == MeshKind::Sun => Some(true),
        ErrorGear::Ring if kind == MeshKind::Ring => Some(true),
        ErrorGear::Planet(p) if p == planet => Some(false),
        _ => None,
    }
}

impl Excitation {
    /// The excitation of `gs`'s errors on `model` (its phasing and pair curves), or None
    /// where every error is zero.
    pub fn new(gs: &GearSet, model: &MeshModel) -> Option<Self> {
        if gs.errors.iter().all(ManufacturingError::is_noop) {
            return None;
        }
        let n = gs.planet_count();
        let pins = pin_displacements_m(gs);
        let zp = gs.teeth.planet;
        let mut meshes = Vec::with_capacity(2 * n);
        let mut offsets_pitch = Vec::with_capacity(2 * n);
        for kind in [MeshKind::Sun, MeshKind::Ring] {
            let (zc, rel_sign) = match kind {
                MeshKind::Sun => (gs.teeth.sun, 1.0),
                MeshKind::Ring => (gs.teeth.ring, -1.0),
            };
            for (p, &psi) in gs.planet_angles_rad.iter().enumerate() {
                let offset = match kind {
                    MeshKind::Sun => model.phasing().sun_offset_pitch[p],
                    MeshKind::Ring => model.phasing().ring_offset_pitch[p],
                };
                let (wc, wp) = directions(gs, kind, psi);
                let spin = |gamma: f64| -TAU * (gamma - offset) / f64::from(zp);
                let constant = pressed(wp, [pins[p].0, pins[p].1]);
                let central_gear = match kind {
                    MeshKind::Sun => ErrorGear::Sun,
                    MeshKind::Ring => ErrorGear::Ring,
                };
                let part = |on_central: bool, gamma: f64| -> f64 {
                    let mut e = 0.0;
                    let mut contacts = None;
                    for err in &gs.errors {
                        match err {
                            ManufacturingError::RunOut(r)
                                if on_central && r.gear == central_gear =>
                            {
                                let rel = rel_sign * TAU * (gamma - offset) / f64::from(zc);
                                let th = rel + r.phase_rad;
                                e += r.amplitude_m * pressed(wc, [th.cos(), th.sin()]);
                            }
                            ManufacturingError::RunOut(r)
                                if !on_central && r.gear == ErrorGear::Planet(p) =>
                            {
                                let th = spin(gamma) + r.phase_rad;
                                e += r.amplitude_m * pressed(wp, [th.cos(), th.sin()]);
                            }
                            ManufacturingError::Pitch(pe) => {
                                if pitch_side(pe.gear, kind, p) != Some(on_central) {
                                    continue;
                                }
                                let pairs = contacts
                                    .get_or_insert_with(|| model.contacts(kind, p, spin(gamma)));
                                let (mut ke, mut k) = (0.0, 0.0);
                                for c in pairs.iter() {
                                    let tooth = if on_central {
                                        c.central_tooth
                                    } else {
                                        c.planet_tooth
                                    };
                                    let err_m = pe.errors_m[(tooth.max(1) - 1) as usize];
                                    ke += c.stiffness_n_per_m * err_m;
                                    k += c.stiffness_n_per_m;
                                }
                                if k > 0.0 {
                                    e += ke / k;
                                }
                            }
                            ManufacturingError::Profile(pr) => {
                                let here = match pr.gear {
                                    ErrorGear::Planet(q) => !on_central && q == p,
                                    g => on_central && g == central_gear,
                                };
                                if here {
                                    e += pr.amplitude_m
                                        * pr.harmonics
                                            .iter()
                                            .enumerate()
                                            .map(|(h, c)| c * (TAU * (h + 1) as f64 * gamma).sin())
                                            .sum::<f64>();
                                }
                            }
                            _ => {}
                        }
                    }
                    e
                };
                offsets_pitch.push(offset);
                meshes.push(MeshExcitation {
                    central: PeriodicTable::new(zc, |g| [constant + part(true, g)]),
                    planet: PeriodicTable::new(zp, |g| [part(false, g)]),
                });
            }
        }
        Some(Self {
            planet_teeth: f64::from(zp),
            offsets_pitch,
            meshes,
        })
    }

    /// e_j of every mesh, m, at the planet spins `mesh_spin_rad` (mesh j's planet's spin
    /// in lane j, as the stiffness lanes take them), with each mesh's line between samples
    /// kept in `memos` ([`Self::at`]'s values, the same bits).
    #[inline(always)]
    pub fn lanes<const M: usize>(
        &self,
        at: Positions<'_, M>,
        memos: &mut ExcitationMemos<M>,
        out: &mut [f64; M],
    ) {
        let mut lanes = [[0.0; M]; 1];
        periodic::lanes(
            self.lookup(),
            at,
            memos,
            |j, b| [self.line(j, b)],
            &mut lanes,
        );
        *out = lanes[0];
    }

    /// The lookup's planet teeth and mesh offsets (pitches).
    pub(super) fn lookup(&self) -> (f64, &[f64]) {
        (self.planet_teeth, &self.offsets_pitch)
    }

    /// The line of mesh j at sample number `b`: (base, slope), its tables' values there
    /// and the change to the next sample.
    #[inline]
    pub(super) fn line(&self, j: usize, b: f64) -> (f64, f64) {
        let m = &self.meshes[j];
        let ([c0], [c1]) = m.central.pair(m.central.index(b));
        let ([p0], [p1]) = m.planet.pair(m.planet.index(b));
        (c0 + p0, (c1 - c0) + (p1 - p0))
    }

    /// e of mesh (`kind`, `planet`) at planet spin `planet_spin_rad`, m.
    pub fn at(&self, kind: MeshKind, planet: usize, planet_spin_rad: f64) -> f64 {
        let j = usize::from(kind == MeshKind::Ring) * (self.meshes.len() / 2) + planet;
        let gamma = contact_gamma(self.planet_teeth, self.offsets_pitch[j], planet_spin_rad);
        periodic::at(gamma, |b| [self.line(j, b)])[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lanes_with_their_memos_give_the_tables_values() {
        let gs = {
            let mut gs = GearSet::load("yang2017").unwrap();
            let specs = ["runout@planet2,amplitude_um=3", "pitch@sun,rms_um=2,seed=9"];
            crate::gearset::errors::add_specs(&mut gs, &specs.map(String::from)).unwrap();
            gs
        };
        let model = MeshModel::healthy(&gs);
        let ex = model.excitation().unwrap();
        let mut memos = ExcitationMemos::<6>::EMPTY;
        let mut out = [0.0; 6];
        for step in 0..20_000 {
            // Backwards and forwards over many samples and several revolutions.
            let spin = -(step as f64 * 1e-3).sin() * 40.0 - step as f64 * 1e-4;
            ex.lanes(Positions::Spins(&[spin; 6]), &mut memos, &mut out);
            for j in 0..6 {
                let (kind, p) = if j < 3 {
                    (MeshKind::Sun, j)
                } else {
                    (MeshKind::Ring, j - 3)
                };
                assert_eq!(
                    out[j].to_bits(),
                    ex.at(kind, p, spin).to_bits(),
                    "{step} {j}"
                );
            }
        }
    }
}
