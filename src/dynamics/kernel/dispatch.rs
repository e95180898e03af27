//! The step loop compiled twice, for the baseline x86-64 instruction set and for AVX2,
//! and the choice between them at run time.

use super::super::config::SimError;
use super::super::sensor::Sensors;
use super::Core;
use crate::mesh::MeshModel;

impl<const D: usize, const M: usize> Core<D, M> {
    /// `steps` steps (the loop both instruction sets compile).
    #[inline(always)]
    pub(super) fn run(&mut self, mesh: &MeshModel, steps: u64) -> Result<(), SimError> {
        for _ in 0..steps {
            self.step_once(mesh)?;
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
        let mut c = [0.0; M];
        let compress = sensors.needs_compression();
        for _ in 0..steps {
            self.step_once(mesh)?;
            if compress {
                self.compressions_at(self.rotation, &mut c);
            }
            sensors.push(&self.step_state(&c));
        }
        Ok(())
    }

    /// [`Self::run`] compiled for AVX2: 4-lane f64 arithmetic for the dense products
    /// (A0⁻¹b, Z(s∘t)) where the baseline x86-64 target has 2 lanes. No fused multiply-add
    /// is used (Rust never contracts a·b + c), and each element's sum keeps its order, so
    /// the results are bit-identical to the baseline build's (tested below).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    pub(super) fn run_avx2(&mut self, mesh: &MeshModel, steps: u64) -> Result<(), SimError> {
        self.run(mesh, steps)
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
    use super::super::{Core, Kernel, StepParams};
    use super::*;
    use crate::dynamics::RunConfig;
    use crate::dynamics::model::{self, Model};
    use crate::gearset::{ContactModel, GearSet};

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
        for contact in [
            ContactModel::Linear,
            ContactModel::Separation,
            ContactModel::Backlash,
        ] {
            let mut gs = GearSet::load("yang2017").unwrap();
            gs.mesh.contact.model = contact;
            gs.mesh.contact.sun_backlash_m = 50e-6;
            gs.mesh.contact.ring_backlash_m = 50e-6;
            let mut config = RunConfig::paper(237.0);
            config.faults = vec![crate::mesh::Fault::planet_break(0, 1, 1.0)];
            let model = Model::new(&gs, gs.mass_matrix);
            let mesh = MeshModel::new(&gs, &config.faults).unwrap();
            let run = |avx2: bool| {
                let mut core = Core::<18, 6>::new(&model, StepParams::for_run(&gs, &config));
                core.avx2 = avx2;
                let mut a0 = [0.0; 18];
                a0[model::CARRIER + 2] = 1.0;
                core.set_state(&mesh, &[0.0; 18], &[0.0; 18], &a0);
                core.advance(&mesh, 20_000).unwrap();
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
