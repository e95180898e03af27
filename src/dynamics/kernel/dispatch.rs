//! The step loop compiled twice, for the baseline x86-64 instruction set and for AVX2,
//! and the choice between them at run time (the plain loop once per contact law, see
//! `by_law!`).

use super::super::config::SimError;
use super::super::sensor::Sensors;
use super::{ANY_LAW, Core};
use crate::mesh::MeshModel;

impl<const D: usize, const M: usize> Core<D, M> {
    /// `plain` steps, then `forced` steps that leave their mesh forces (the loop both
    /// instruction sets compile; one function for both kinds of step: two, the plain
    /// steps took ≈ 10 instructions more, callgrind).
    #[inline(always)]
    pub(super) fn run<const LAW: u8, const EXCITED: bool>(
        &mut self,
        mesh: &MeshModel,
        plain: u64,
        forced: u64,
    ) -> Result<(), SimError> {
        for _ in 0..plain {
            self.step_once::<false, LAW, EXCITED>(mesh)?;
        }
        for _ in 0..forced {
            self.step_once::<true, LAW, EXCITED>(mesh)?;
        }
        Ok(())
    }

    /// `steps` steps, each state handed to `sensors` (the contact law read at run time:
    /// [`ANY_LAW`]).
    #[inline(always)]
    pub(super) fn run_sensed<const EXCITED: bool>(
        &mut self,
        mesh: &MeshModel,
        steps: u64,
        sensors: &mut Sensors,
    ) -> Result<(), SimError> {
        if sensors.needs_forces() {
            let mut f = [0.0; M];
            let elastic = sensors.elastic_forces();
            for _ in 0..steps {
                self.step_once::<true, ANY_LAW, EXCITED>(mesh)?;
                let f = self.sensor_forces(elastic, &mut f);
                sensors.push(&self.step_state(f));
            }
        } else {
            for _ in 0..steps {
                self.step_once::<false, ANY_LAW, EXCITED>(mesh)?;
                sensors.push(&self.step_state(&self.mesh_force));
            }
        }
        Ok(())
    }

    /// [`Self::run`] compiled for AVX2: 4-lane f64 arithmetic for the dense products
    /// (A0⁻¹b, Z g) where the baseline x86-64 target has 2 lanes. No fused multiply-add
    /// is used (Rust never contracts a·b + c), and each element's sum keeps its order, so
    /// the results are bit-identical to the baseline build's (tested below).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    pub(super) fn run_avx2<const LAW: u8, const EXCITED: bool>(
        &mut self,
        mesh: &MeshModel,
        plain: u64,
        forced: u64,
    ) -> Result<(), SimError> {
        self.run::<LAW, EXCITED>(mesh, plain, forced)
    }

    /// [`Self::run_sensed`] compiled for AVX2 (see [`Self::run_avx2`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    pub(super) fn run_sensed_avx2<const EXCITED: bool>(
        &mut self,
        mesh: &MeshModel,
        steps: u64,
        sensors: &mut Sensors,
    ) -> Result<(), SimError> {
        self.run_sensed::<EXCITED>(mesh, steps, sensors)
    }
}

/// Whether this CPU has AVX2 (`is_x86_feature_detected!` caches the answer).
pub(super) fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::super::Kernel;
    use super::super::fixture::{CONTACT_LAWS, Rig};
    use super::*;
    use crate::dynamics::model;
    use crate::gearset::ContactModel;

    /// The AVX2 build of the step loop and the baseline one give the same bits: 20 000
    /// steps (0.02 s: start-up, the load switching on, the broken tooth's impulses) of
    /// yang2017 with p = 1, under each contact law, without and with manufacturing
    /// errors, and with errors and friction. Skipped where the CPU has no AVX2 (the
    /// baseline is then the only path).
    #[test]
    fn the_avx2_step_loop_is_bit_identical_to_the_baseline() {
        if !has_avx2() {
            eprintln!("no AVX2 on this CPU: one path only");
            return;
        }
        // The plain loops, and the excited ones (manufacturing errors; errors and friction).
        let errors = [
            "pin@planet2,tangential_um=0.2",
            "runout@sun,amplitude_um=0.1",
        ];
        let cases = CONTACT_LAWS
            .iter()
            .flat_map(|&c| [(c, false, 0.0), (c, true, 0.0), (c, true, 0.05)]);
        for (contact, excited, mu) in cases {
            let rig = if excited {
                Rig::realistic(contact, &errors, mu)
            } else {
                Rig::new(contact)
            };
            assert_eq!(rig.mesh.excitation().is_some(), excited);
            assert_eq!(rig.mesh.friction().is_some(), mu > 0.0);
            let run = |avx2: bool| {
                let mut core = rig.core();
                core.avx2 = avx2;
                core.advance(&rig.mesh, 20_000, false).unwrap();
                (core.q.0, core.v.0, core.a.0, core.mesh_k)
            };
            let (wide, base) = (run(true), run(false));
            let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&wide.0), bits(&base.0), "{contact:?}: q");
            assert_eq!(bits(&wide.1), bits(&base.1), "{contact:?}: v");
            assert_eq!(bits(&wide.2), bits(&base.2), "{contact:?}: a");
            assert_eq!(bits(&wide.3), bits(&base.3), "{contact:?}: k");
            // Not a trivial pass: the run moved.
            assert!(
                base.1[model::CARRIER + 2] > 1.0,
                "{contact:?}: {:?}",
                base.1
            );
        }
    }

    /// The sensed loop's step, which reads the contact law at run time and runs the
    /// contact iteration out of line ([`ANY_LAW`]), gives the bits of the plain loop's,
    /// compiled for the law (`by_law!`): 150 000 steps (0.15 s: past the load switching
    /// on at ≈ 0.1 s, where the broken tooth's impulses open meshes under `separation`
    /// and `backlash`), under each law, step by step.
    #[test]
    fn the_law_read_at_run_time_steps_as_the_law_compiled_in() {
        for contact in CONTACT_LAWS {
            let rig = Rig::new(contact);
            let (mut compiled, mut read) = (rig.core(), rig.core());
            let mut open = 0;
            for step in 0..150_000 {
                by_law!(contact, LAW => compiled.step_once::<false, LAW, false>(&rig.mesh))
                    .unwrap();
                read.step_once::<false, ANY_LAW, false>(&rig.mesh).unwrap();
                assert_eq!(
                    (
                        compiled.a.map(f64::to_bits),
                        compiled.mesh_k.map(f64::to_bits)
                    ),
                    (read.a.map(f64::to_bits), read.mesh_k.map(f64::to_bits)),
                    "{contact:?}, step {step}"
                );
                open += (0..6)
                    .filter(|&j| read.mesh_k[j] == 0.0 && read.geometric_k[j] > 0.0)
                    .count();
            }
            assert_eq!(compiled.q.map(f64::to_bits), read.q.map(f64::to_bits));
            assert_eq!(compiled.v.map(f64::to_bits), read.v.map(f64::to_bits));
            // Not a trivial pass: the contact laws opened meshes, the linear one none.
            if contact == ContactModel::Linear {
                assert_eq!(open, 0);
            } else {
                assert!(open > 1000, "{contact:?}: {open} open mesh-steps");
            }
        }
    }
}
