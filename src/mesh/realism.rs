//! The manufacturing errors' excitation and tooth friction's numbers looked up together:
//! both are tabulated per mesh over the contact position γ at the same samples a pitch
//! ([`super::periodic`]), so where the meshes' offsets agree one lane lookup serves both
//! (one γ, one interval test, one renumbering), the same bits as the two lookups.

use super::excitation::Excitation;
use super::friction::FrictionTables;
use super::periodic::{self, LineMemos, Positions};

/// What the joint lookup keeps between steps: the excitation's line and friction's
/// three (S, C, P) per mesh.
pub type RealismMemos<const M: usize> = LineMemos<M, 4>;

/// Whether `ex` and `fr` can share one lookup: the same planet teeth and mesh offsets.
pub(super) fn can_share(ex: &Excitation, fr: &FrictionTables) -> bool {
    ex.lookup() == fr.lookup()
}

/// e_j into `excitation_m` and S, C, P into `friction` for every mesh at the planet
/// spins `mesh_spin_rad` ([`Excitation::lanes`] and [`FrictionTables::lanes`] in one;
/// `can_share` must hold).
#[inline(always)]
pub(super) fn lanes<const M: usize>(
    ex: &Excitation,
    fr: &FrictionTables,
    at: Positions<'_, M>,
    memos: &mut RealismMemos<M>,
    excitation_m: &mut [f64; M],
    friction: &mut [[f64; M]; 3],
) {
    let mut out = [[0.0; M]; 4];
    periodic::lanes(
        ex.lookup(),
        at,
        memos,
        |j, b| {
            let [s, c, p] = fr.line(j, b);
            [ex.line(j, b), s, c, p]
        },
        &mut out,
    );
    let [e, s, c, p] = out;
    *excitation_m = e;
    *friction = [s, c, p];
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gearset::GearSet;
    use crate::mesh::{ExcitationMemos, FrictionMemos, MeshModel};

    /// The joint lookup gives the two lookups' values to the bit, from the spins or from
    /// γ, forwards and backwards over many samples and revolutions.
    #[test]
    fn the_joint_lookup_gives_the_separate_lookups_bits() {
        let mut gs = GearSet::load("yang2017").unwrap();
        let specs = ["runout@planet2,amplitude_um=3", "pitch@sun,rms_um=2,seed=9"];
        crate::gearset::errors::add_specs(&mut gs, &specs.map(String::from)).unwrap();
        gs.set_friction_coeff(Some(0.06)).unwrap();
        let model = MeshModel::healthy(&gs);
        let (ex, fr) = (model.excitation().unwrap(), model.friction().unwrap());
        assert!(can_share(ex, fr));
        let (mut joint, mut e_memo, mut f_memo) = (
            RealismMemos::<6>::EMPTY,
            ExcitationMemos::<6>::EMPTY,
            FrictionMemos::<6>::EMPTY,
        );
        let (offsets, zp) = (ex.lookup().1.to_vec(), ex.lookup().0);
        for step in 0..20_000 {
            let spin = -(step as f64 * 1e-3).sin() * 40.0 - step as f64 * 1e-4;
            let spins = [spin; 6];
            let gamma: [f64; 6] = std::array::from_fn(|j| {
                crate::mesh::model::contact_gamma(zp, offsets[j], spins[j])
            });
            let (mut e, mut f) = ([0.0; 6], [[0.0; 6]; 3]);
            let at = if step % 2 == 0 {
                Positions::Spins(&spins)
            } else {
                Positions::Gamma(&gamma)
            };
            assert!(model.realism_lanes(at, &mut joint, &mut e, &mut f));
            let (mut e2, mut f2) = ([0.0; 6], [[0.0; 6]; 3]);
            ex.lanes(Positions::Spins(&spins), &mut e_memo, &mut e2);
            fr.lanes(Positions::Spins(&spins), &mut f_memo, &mut f2);
            assert_eq!(e.map(f64::to_bits), e2.map(f64::to_bits), "{step}");
            assert_eq!(
                f.map(|r| r.map(f64::to_bits)),
                f2.map(|r| r.map(f64::to_bits))
            );
        }
    }
}
