//! [`MeshModel`]: planet spins in, the 2N mesh stiffnesses out, with the faults'
//! per-tooth curves precomputed so that the step only looks them up.

use super::energy::{EnergyStage, PairMods};
use super::excitation::{self, Excitation};
use super::fault_curves::{FaultCurve, Inside, MeshFaults};
use super::faults::{self, Effect, Fault, FaultError, Gear, MeshContext, Rule};
use super::friction::FrictionTables;
use super::lanes::MeshLanes;
use super::pair::{PairCurve, PairStiffness, in_contact_range};
use super::periodic::Positions;
use super::phasing::MeshPhasing;
use super::realism;
use super::{MeshKind, MeshState, PairContact};
use crate::gearset::{GearSet, StiffnessModel};

mod lane_memos;
mod numbering;

pub use lane_memos::MeshMemos;
pub use numbering::ToothMemo;
pub(super) use numbering::floor;

/// Index of a mesh in the 2N order: sun–planet 1..N, then ring–planet 1..N.
#[inline]
fn mesh_index(kind: MeshKind, planet: usize, planets: usize) -> usize {
    match kind {
        MeshKind::Sun => planet,
        MeshKind::Ring => planets + planet,
    }
}

/// γ = −φ z_p/2π + `offset_pitch`, a mesh's contact position in pitches (z_p =
/// `planet_teeth`), before its split into ⌊γ⌋ and X.
#[inline(always)]
pub(super) fn contact_gamma(planet_teeth: f64, offset_pitch: f64, planet_spin_rad: f64) -> f64 {
    -planet_spin_rad * planet_teeth / std::f64::consts::TAU + offset_pitch
}

/// ⌊γ⌋ and X = γ − ⌊γ⌋ for γ = −φ z_p/2π + `offset_pitch` (a mesh's contact position).
#[inline(always)]
fn contact_position(planet_teeth: u32, offset_pitch: f64, planet_spin_rad: f64) -> (f64, f64) {
    let gamma = contact_gamma(f64::from(planet_teeth), offset_pitch, planet_spin_rad);
    let base = floor(gamma);
    (base, gamma - base)
}

/// The mesh-stiffness function of one gear set: everything needed to turn planet spins
/// into the 2N mesh stiffnesses. Order of meshes: sun–planet 1..N, then ring–planet 1..N.
#[derive(Debug, Clone)]
pub struct MeshModel {
    /// Healthy pair curve of the sun–planet meshes ([`Self::curve`]; private, as the
    /// lanes hold its constants).
    sun_pair: PairCurve,
    /// Healthy pair curve of the ring–planet meshes.
    ring_pair: PairCurve,
    planet_teeth: u32,
    /// Teeth of the sun.
    pub sun_teeth: u32,
    /// Teeth of the ring.
    pub ring_teeth: u32,
    /// The meshes' phase offsets and tooth numbering ([`Self::phasing`]; private, as
    /// the lanes hold the offsets: [`Self::shift_phase_offsets`] moves them).
    phasing: MeshPhasing,
    /// The pair stiffness's model (`paper` or `energy`).
    pub stiffness_model: StiffnessModel,
    /// The faults that change something (size > 0), checked against the gear set.
    pub faults: Vec<Fault>,
    /// Warnings of the stiffness model (Sainsot's fit extrapolated).
    pub warnings: Vec<String>,
    /// The energy model, when the gear set uses it.
    pub energy: Option<Box<EnergyStage>>,
    mean_n_per_m: [f64; 2],
    faulted: Vec<MeshFaults>,
    /// The meshes with a fault, bit j for mesh j in the 2N order (their stiffness from
    /// the fault curves): what the lanes' path checks (it has lanes for ≤ 24 meshes).
    pub(super) faulted_mask: u32,
    /// Every mesh's healthy stiffness in lanes (the paper model's parabolas or the
    /// energy model's tables).
    lanes: Option<MeshLanes>,
    /// The gear set's manufacturing errors as each mesh's excitation (None: no error).
    excitation: Option<Box<Excitation>>,
    /// Tooth friction's direction and arms by mesh (None: μ = 0).
    friction: Option<Box<FrictionTables>>,
    /// Whether the excitation and friction are both there and share one lookup
    /// (`super::realism`).
    realism_shared: bool,
}

impl MeshModel {
    /// The stiffness model's warnings for `gs` (Sainsot's fit extrapolated) without
    /// building the tables: what a command prints before its run.
    pub fn warnings_of(gs: &GearSet) -> Vec<String> {
        match gs.mesh.stiffness_model {
            StiffnessModel::Energy => EnergyStage::new(gs)
                .map(|s| s.warnings())
                .unwrap_or_default(),
            StiffnessModel::Paper => Vec::new(),
        }
    }

    /// The healthy model of `gs` (its preset's stiffness model).
    pub fn healthy(gs: &GearSet) -> Self {
        Self::new(gs, &[]).expect("a healthy mesh model has no fault to refuse")
    }

    /// The model of `gs` with `faults` (checked: gear, tooth, one per tooth, supported by
    /// the stiffness model).
    pub fn new(gs: &GearSet, faults: &[Fault]) -> Result<Self, FaultError> {
        faults::check_all(faults, gs)?;
        let faults: Vec<Fault> = faults.iter().copied().filter(|f| !f.is_noop()).collect();
        let energy = match gs.mesh.stiffness_model {
            StiffnessModel::Energy => EnergyStage::new(gs).map(Box::new),
            StiffnessModel::Paper => None,
        };
        let e = gs.contact_ratio;
        let (sun_pair, ring_pair, mean) = match &energy {
            None => (
                PairCurve::Parabola(PairStiffness::from_mean(
                    gs.mesh.sun_mean_n_per_m,
                    e,
                    gs.mesh.m_external,
                )),
                PairCurve::Parabola(PairStiffness::from_mean(
                    gs.mesh.ring_mean_n_per_m,
                    e,
                    gs.mesh.m_internal,
                )),
                [gs.mesh.sun_mean_n_per_m, gs.mesh.ring_mean_n_per_m],
            ),
            Some(st) => {
                let (s, r) = (
                    st.table(MeshKind::Sun, &PairMods::default()),
                    st.table(MeshKind::Ring, &PairMods::default()),
                );
                let mean = [s.integral(), r.integral()];
                (PairCurve::Table(s), PairCurve::Table(r), mean)
            }
        };
        let n = gs.planet_count();
        let mut model = Self {
            sun_pair,
            ring_pair,
            planet_teeth: gs.teeth.planet,
            sun_teeth: gs.teeth.sun,
            ring_teeth: gs.teeth.ring,
            phasing: MeshPhasing::new(gs),
            stiffness_model: gs.mesh.stiffness_model,
            warnings: energy
                .as_deref()
                .map(EnergyStage::warnings)
                .unwrap_or_default(),
            faults: faults.clone(),
            energy,
            mean_n_per_m: mean,
            faulted: vec![MeshFaults::default(); 2 * n],
            faulted_mask: 0,
            lanes: None,
            excitation: None,
            friction: None,
            realism_shared: false,
        };
        // A pin's tangential error turns its planet's meshes' phase (before the lanes take
        // the offsets).
        for (p, (sun, ring)) in excitation::pin_phase_shifts_pitch(gs)
            .into_iter()
            .enumerate()
        {
            model.phasing.sun_offset_pitch[p] += sun;
            model.phasing.ring_offset_pitch[p] += ring;
        }
        for f in &faults {
            for kind in [MeshKind::Sun, MeshKind::Ring] {
                let planet_side = matches!(f.at.gear, Gear::Planet(_));
                let ctx = MeshContext {
                    kind,
                    contact_ratio: model.curve(kind).contact_ratio(),
                    // The planet's root starts the sun mesh and ends the ring mesh (A6).
                    root_at_start: planet_side == (kind == MeshKind::Sun),
                };
                let Some(effect) = f.effect(&ctx) else {
                    continue;
                };
                let curve = model.fault_curve(kind, f, &effect);
                let planets: Vec<usize> = match f.at.gear {
                    Gear::Planet(p) => vec![p],
                    _ => (0..n).collect(),
                };
                for p in planets {
                    let i = mesh_index(kind, p, n);
                    let list = if planet_side {
                        &mut model.faulted[i].planet
                    } else {
                        &mut model.faulted[i].central
                    };
                    list.push((f.at.tooth, curve.clone()));
                }
            }
        }
        model.faulted_mask = (0..2 * n)
            .filter(|&j| !model.faulted[j].is_empty())
            .fold(0, |mask, j| mask | 1u32.checked_shl(j as u32).unwrap_or(0));
        let meshes: Vec<&PairCurve> = [&model.sun_pair, &model.ring_pair]
            .iter()
            .flat_map(|&c| std::iter::repeat_n(c, n))
            .collect();
        let ph = &model.phasing;
        let offsets = (&ph.sun_offset_pitch[..], &ph.ring_offset_pitch[..]);
        model.lanes = MeshLanes::new(model.planet_teeth, &meshes, offsets);
        model.excitation = Excitation::new(gs, &model).map(Box::new);
        model.friction = FrictionTables::new(gs, &model).map(Box::new);
        model.share_realism();
        Ok(model)
    }

    fn share_realism(&mut self) {
        self.realism_shared = match (&self.excitation, &self.friction) {
            (Some(ex), Some(fr)) => realism::can_share(ex, fr),
            _ => false,
        };
    }

    /// e_j and friction's S, C, P of every mesh in one lookup, where the gear set has
    /// both and they share it (else false, nothing written: look them up apart).
    #[inline(always)]
    pub fn realism_lanes<const M: usize>(
        &self,
        at: Positions<'_, M>,
        memos: &mut realism::RealismMemos<M>,
        excitation_m: &mut [f64; M],
        friction: &mut [[f64; M]; 3],
    ) -> bool {
        match (&self.excitation, &self.friction) {
            (Some(ex), Some(fr)) if self.realism_shared => {
                realism::lanes(ex, fr, at, memos, excitation_m, friction);
                true
            }
            _ => false,
        }
    }

    /// The model without the manufacturing errors' excitation (their phase shifts of the
    /// meshes kept): what a homogeneous, linear analysis such as the Floquet one steps,
    /// where a forcing term would make the period map affine.
    pub fn without_excitation(mut self) -> Self {
        self.excitation = None;
        self.share_realism();
        self
    }

    /// The manufacturing errors' excitation of the meshes, where the gear set has errors.
    pub fn excitation(&self) -> Option<&Excitation> {
        self.excitation.as_deref()
    }

    /// Tooth friction's numbers by mesh, where the gear set has friction (μ > 0).
    pub fn friction(&self) -> Option<&FrictionTables> {
        self.friction.as_deref()
    }

    /// Whether the step needs more of the mesh than its stiffness: an excitation or
    /// friction (the step loop of a gear set with neither is compiled without them).
    pub fn has_realism(&self) -> bool {
        self.excitation.is_some() || self.friction.is_some()
    }

    /// The meshes' phasing: offsets and tooth numbering.
    pub fn phasing(&self) -> &MeshPhasing {
        &self.phasing
    }

    /// Sets every mesh's phase offset to `from`'s plus `shift_pitch` pitches (the Floquet
    /// analysis advances the mesh phase this way instead of the rigid rotation).
    pub fn shift_phase_offsets(&mut self, from: &MeshPhasing, shift_pitch: f64) {
        let ph = &mut self.phasing;
        for (o, b) in ph.sun_offset_pitch.iter_mut().zip(&from.sun_offset_pitch) {
            *o = b + shift_pitch;
        }
        for (o, b) in ph.ring_offset_pitch.iter_mut().zip(&from.ring_offset_pitch) {
            *o = b + shift_pitch;
        }
        if let Some(lanes) = &mut self.lanes {
            lanes.set_offsets((&ph.sun_offset_pitch, &ph.ring_offset_pitch));
        }
        if let Some(friction) = &mut self.friction {
            friction.set_offsets((&ph.sun_offset_pitch, &ph.ring_offset_pitch));
        }
        self.share_realism();
    }

    /// The lanes of the healthy meshes, where the model has them.
    #[cfg(test)]
    pub(super) fn lanes(&self) -> Option<&MeshLanes> {
        self.lanes.as_ref()
    }

    fn fault_curve(&self, kind: MeshKind, f: &Fault, effect: &Effect) -> FaultCurve {
        let inside = match (effect.rule, &self.energy) {
            (Rule::Lost, _) => Inside::Zero,
            (Rule::FaceWidth(w), None) => Inside::Factor(w),
            (Rule::FaceWidth(w), Some(st)) => Inside::Table(st.table(
                kind,
                &PairMods {
                    width_factor: w,
                    ..PairMods::default()
                },
            )),
            (Rule::Crack(depth), Some(st)) => {
                let sun = f.at.gear == Gear::Sun;
                let (beam, _) = st.cracked(sun, depth);
                let mods = if sun {
                    PairMods {
                        sun: Some(&beam),
                        ..PairMods::default()
                    }
                } else {
                    PairMods {
                        planet: Some(&beam),
                        ..PairMods::default()
                    }
                };
                Inside::Table(st.table(kind, &mods))
            }
            // `check_all` refuses cracks under the paper model.
            (Rule::Crack(_), None) => unreachable!("crack with the paper model passed check_all"),
        };
        FaultCurve {
            from: effect.from,
            to: effect.to,
            inside,
        }
    }

    /// The healthy pair curve of a mesh kind.
    pub fn curve(&self, kind: MeshKind) -> &PairCurve {
        self.kind_curve(kind).0
    }

    /// A mesh kind's healthy pair curve and its meshes' phase offsets (pitches, by planet).
    #[inline(always)]
    fn kind_curve(&self, kind: MeshKind) -> (&PairCurve, &[f64]) {
        match kind {
            MeshKind::Sun => (&self.sun_pair, &self.phasing.sun_offset_pitch),
            MeshKind::Ring => (&self.ring_pair, &self.phasing.ring_offset_pitch),
        }
    }

    /// Mean stiffness of a healthy mesh, N/m: the preset's k_mean for the paper model,
    /// ∫_0^ε k_pair dX for the energy model. The modal analysis uses it.
    pub fn mean_stiffness_n_per_m(&self, kind: MeshKind) -> f64 {
        self.mean_n_per_m[usize::from(kind == MeshKind::Ring)]
    }

    /// Number of planets N.
    pub fn planet_count(&self) -> usize {
        self.phasing.sun_offset_pitch.len()
    }

    /// Whether a fault acts on a mesh of planet `planet` (0-based).
    pub fn is_faulted(&self, kind: MeshKind, planet: usize) -> bool {
        let n = self.planet_count();
        !self.faulted[mesh_index(kind, planet, n)].is_empty()
    }

    /// State of one mesh of planet `planet` whose spin relative to the carrier is
    /// `planet_spin_rad` (φ_n).
    #[inline]
    pub fn mesh(&self, kind: MeshKind, planet: usize, planet_spin_rad: f64) -> MeshState {
        self.evaluate(kind, planet, planet_spin_rad, true)
    }

    /// k_m of one mesh, N/m: [`Self::mesh`] without the tooth numbering where no tooth of
    /// this mesh is faulted (the step loop's fast path).
    #[inline]
    pub fn stiffness(&self, kind: MeshKind, planet: usize, planet_spin_rad: f64) -> f64 {
        let (pair, faults, _, x) = self.position(kind, planet, planet_spin_rad);
        if faults.is_empty() {
            pair.contact_sum(x)
        } else {
            self.evaluate(kind, planet, planet_spin_rad, false)
                .stiffness_n_per_m
        }
    }

    /// A faulted mesh's Σ k over its pairs at ⌊γ⌋ = `base`, X = `x`: [`Self::stiffness`]
    /// with the tooth numbering and each pair's fault curve remembered in `memo` between
    /// calls (the step loop's path: the same sum in the same order, so bit-identical,
    /// without the modulo operations and the fault searches). Inlined into the step loop
    /// (a call per mesh cost ≈ 15 instructions of saved registers, callgrind).
    #[inline(always)]
    fn faulted_sum(
        &self,
        (pair, faults): (&PairCurve, &MeshFaults),
        (base, x): (f64, f64),
        (kind, planet, memo): (MeshKind, usize, &mut ToothMemo),
    ) -> f64 {
        let e = pair.contact_ratio();
        if !in_contact_range(x) {
            return 0.0;
        }
        if memo.base != base {
            self.renumber(kind, planet, faults, base, memo);
        }
        let mut k = 0.0;
        let mut xi = x;
        for j in 0..3 {
            if xi > e {
                break;
            }
            // SAFETY: 0 ≤ X ≤ X + j ≤ e (checked above).
            let healthy = unsafe { pair.inside(xi) };
            k += faults.eval(memo.slot[j], xi, healthy, memo.planet[j], memo.central[j]);
            xi += 1.0;
        }
        k
    }

    /// A mesh's healthy pair curve and faults, and where its contact is: ⌊γ⌋ and the
    /// newest pair's position X = γ − ⌊γ⌋, γ = −φ_n z_p/2π + the mesh's phase offset.
    #[inline]
    fn position(
        &self,
        kind: MeshKind,
        planet: usize,
        planet_spin_rad: f64,
    ) -> (&PairCurve, &MeshFaults, f64, f64) {
        let (pair, offsets) = self.kind_curve(kind);
        let offset = offsets[planet];
        let faults = &self.faulted[mesh_index(kind, planet, self.planet_count())];
        let (base, x) = contact_position(self.planet_teeth, offset, planet_spin_rad);
        (pair, faults, base, x)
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

    /// Calls `f` for every pair in contact; returns (X of the newest pair, its planet tooth).
    #[inline]
    fn for_each_pair(
        &self,
        kind: MeshKind,
        planet: usize,
        planet_spin_rad: f64,
        number_teeth: bool,
        mut f: impl FnMut(PairContact),
    ) -> (f64, u32) {
        let (pair, faults, base, x) = self.position(kind, planet, planet_spin_rad);
        let faulted = !faults.is_empty();
        let number = number_teeth || faulted;
        let (newest, mut central) = if number {
            self.numbering(kind, planet, base)
        } else {
            (0, 0)
        };
        let e = pair.contact_ratio();
        let mut xi = x;
        let mut tooth = newest;
        while xi <= e {
            let healthy = pair.at(xi);
            let k = if faulted {
                faults.pair(xi, tooth, central, healthy)
            } else {
                healthy
            };
            f(PairContact {
                planet_tooth: tooth,
                central_tooth: central,
                position: xi,
                stiffness_n_per_m: k,
            });
            xi += 1.0;
            if number {
                (tooth, central) = self.older(kind, tooth, central);
            }
        }
        (x, newest)
    }

    /// Fills `out` (length 2N) with the stiffness of every mesh, N/m, for planet spins
    /// `planet_spin_rad` (length N), with each mesh's numbering remembered in `memo`
    /// (length 2N, [`ToothMemo::EMPTY`] to start).
    #[inline]
    pub fn all_stiffness(&self, planet_spin_rad: &[f64], out: &mut [f64], memo: &mut [ToothMemo]) {
        let n = planet_spin_rad.len();
        let (out_sun, out_ring) = out.split_at_mut(n);
        let (memo_sun, memo_ring) = memo.split_at_mut(n);
        let (faults_sun, faults_ring) = self.faulted.split_at(n);
        let spins = planet_spin_rad;
        self.kind_stiffness(MeshKind::Sun, spins, faults_sun, out_sun, memo_sun);
        self.kind_stiffness(MeshKind::Ring, spins, faults_ring, out_ring, memo_ring);
    }

    /// [`Self::all_stiffness`] for the meshes of one kind: each mesh's sum is
    /// [`Self::stiffness`]'s, the same bits (unit test below). The curve and offsets are
    /// looked up once and every slice is cut to one length, so the loop indexes without
    /// bounds checks (an iterator over the two kinds' tuples kept them on the stack:
    /// ≈ 120 instructions a step, callgrind).
    #[inline(always)]
    fn kind_stiffness(
        &self,
        kind: MeshKind,
        spins: &[f64],
        faulted: &[MeshFaults],
        out: &mut [f64],
        memo: &mut [ToothMemo],
    ) {
        let (pair, offsets) = self.kind_curve(kind);
        let n = spins.len();
        let (offsets, faulted, out, memo) =
            (&offsets[..n], &faulted[..n], &mut out[..n], &mut memo[..n]);
        for p in 0..n {
            let position = contact_position(self.planet_teeth, offsets[p], spins[p]);
            out[p] = if faulted[p].is_empty() {
                pair.contact_sum(position.1)
            } else {
                self.faulted_sum((pair, &faulted[p]), position, (kind, p, &mut memo[p]))
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn contacts_sum_to_the_mesh_stiffness_and_lose_the_broken_arc() {
        let gs = GearSet::load("yang2017").unwrap();
        let healthy = MeshModel::healthy(&gs);
        let faulty = MeshModel::new(&gs, &[Fault::planet_break(0, 1, 1.0)]).unwrap();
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
        // The memo path gives the same stiffness as the plain one, step after step, on
        // every mesh (the faulted ones of planet 1 and the healthy ones of planets 2, 3,
        // each planet at its own spin).
        let mut memo = [ToothMemo::EMPTY; 6];
        let mut out = [0.0; 6];
        for i in 0..2000 {
            let phi = -0.003 * f64::from(i);
            let spins = [phi, 0.7 * phi, 1.3 * phi - 0.1];
            faulty.all_stiffness(&spins, &mut out, &mut memo);
            for (p, &spin) in spins.iter().enumerate() {
                for (j, kind) in [(p, MeshKind::Sun), (3 + p, MeshKind::Ring)] {
                    let want = faulty.stiffness(kind, p, spin);
                    assert_eq!(out[j].to_bits(), want.to_bits(), "mesh {j}: {}", out[j]);
                }
            }
        }
        // With p = 1 tooth 1 carries nothing in either mesh for ε pitches of 35 each:
        // 2 meshes × 500 × 1.24 / 35 ≈ 35 samples, ±2 for where the grid falls.
        assert!(
            (33..=38).contains(&lost),
            "{lost} samples with tooth 1 unloaded"
        );
    }

    #[test]
    fn the_memo_path_is_the_plain_path_bit_for_bit() {
        // Faults on both sides of one pair (planet 1 tooth 1 meets sun tooth 1 at γ = 0),
        // on the ring, and across planets; spins forwards over several sun turns.
        let gs = GearSet::load("energy-demo").unwrap();
        let faults = [
            "crack@planet1#1,depth=0.5",
            "break@sun#1,size=0.7",
            "spall@sun#2,start=0.1,length=0.5,width=0.4",
            "spall@ring#5,start=0.2,length=0.6,width=0.3",
            "break@planet3#9,size=1",
        ]
        .map(|f| Fault::parse(f).unwrap());
        let m = MeshModel::new(&gs, &faults).unwrap();
        let mut memo = [ToothMemo::EMPTY; 6];
        let mut out = [0.0; 6];
        for i in 0..200_000 {
            let phi = -0.000_37 * f64::from(i);
            let spins = [phi, phi - 0.1, phi - 0.2];
            m.all_stiffness(&spins, &mut out, &mut memo);
            for p in 0..3 {
                assert_eq!(
                    out[p].to_bits(),
                    m.stiffness(MeshKind::Sun, p, spins[p]).to_bits()
                );
                assert_eq!(
                    out[3 + p].to_bits(),
                    m.stiffness(MeshKind::Ring, p, spins[p]).to_bits()
                );
            }
        }
    }
}
