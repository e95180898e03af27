//! The step loop compiled twice, for the baseline x86-64 instruction set and for AVX2,
//! and the choice between them at run time.

use super::super::config::SimError;
use super::super::sensor::Sensors;
use super::Core;
use crate::mesh::MeshModel;

impl<const D: usize, const M: usize> Core<D, M> {
    /// `plain` steps, then `forced` steps that leave their mesh forces (the loop both
    /// instruction sets compile; one function for both kinds of step: two, the plain
    /// steps took ≈ 10 instructions more, callgrind).
    #[inline(always)]
    pub(super) fn run(
        &mut self,
        mesh: &MeshModel,
        plain: u64,
        forced: u64,
    ) -> Result<(), SimError> {
        for _ in 0..plain {
            self.step_once::<false>(mesh)?;
        }
        for _ in 0..forced {
            self.step_once::<true>(mesh)?;
        }
        Ok(())
    }

    /// `steps` steps, each state handed to `sensors`.
    #[inline(always)]
    pub(super) fn run_sensed(
        &mut self,
        mesh: &MeshModel,
        steps: u64,
        sensors: &mut Sensors,
    ) -> Result<(), SimError> {
        if sensors.needs_forces() {
            let mut f = [0.0; M];
            let elastic = sensors.elastic_forces();
            for _ in 0..steps {
                self.step_once::<true>(mesh)?;
                let f = self.sensor_forces(elastic, &mut f);
                sensors.push(&self.step_state(f));
            }
        } else {
            for _ in 0..steps {
                self.step_once::<false>(mesh)?;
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
    pub(super) fn run_avx2(
        &mut self,
        mesh: &MeshModel,
        plain: u64,
        forced: u64,
    ) -> Result<(), SimError> {
        self.run(mesh, plain, forced)
    }

    /// [`Self::run_sensed`] compiled for AVX2 (see [`Self::run_avx2`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    pub(super) fn run_sensed_avx2(
        &mut self,
        mesh: &MeshModel,
        steps: u64,
        sensors: &mut Sensors,
    ) -> Result<(), SimError> {
        self.run_sensed(mesh, steps, sensors)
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

    /// The AVX2 build of the step loop and the baseline one give the same bits: 20 000
    /// steps (0.02 s: start-up, the load switching on, the broken tooth's impulses) of
    /// yang2017 with p = 1, under each contact law. Skipped where the CPU has no AVX2 (the
    /// baseline is then the only path).
    #[test]
    fn the_avx2_step_loop_is_bit_identical_to_the_baseline() {
        if !has_avx2() {
            eprintln!("no AVX2 on this CPU: one path only");
            return;
        }
        for contact in CONTACT_LAWS {
            let rig = Rig::new(contact);
            let run = |avx2: bool| {
                let mut core = rig.core();
                core.avx2 = avx2;
                core.advance(&rig.mesh, 20_000, false).unwrap();
                (core.q, core.v, core.a, core.mesh_k)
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
}
