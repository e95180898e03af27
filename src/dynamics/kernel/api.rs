//! The [`Kernel`] trait for the fixed-size kernel: what the simulation calls, whatever
//! the sizes.

use super::super::config::SimError;
use super::super::model;
use super::super::sensor::Sensors;
use super::rotation::CarrierRotation;
use super::{Core, Kernel};
use crate::mesh::MeshModel;

impl<const D: usize, const M: usize> Kernel for Core<D, M> {
    fn advance(
        &mut self,
        mesh: &MeshModel,
        steps: u64,
        forces_at_end: bool,
    ) -> Result<(), SimError> {
        let forced = u64::from(forces_at_end && steps > 0);
        let plain = steps - forced;
        // The loop of manufacturing errors and friction is compiled apart (without
        // either, the loop of before) and per law too (read at run time, the linear step
        // took ≈ 75 instructions more, callgrind).
        if mesh.has_realism() {
            return by_law!(self.contact, LAW => {
                #[cfg(target_arch = "x86_64")]
                if self.avx2 {
                    // SAFETY: `avx2` is set only where the CPU reports AVX2 (see `Core::new`).
                    return unsafe { self.run_avx2::<LAW, true>(mesh, plain, forced) };
                }
                self.run::<LAW, true>(mesh, plain, forced)
            });
        }
        by_law!(self.contact, LAW => {
            #[cfg(target_arch = "x86_64")]
            if self.avx2 {
                // SAFETY: as above.
                return unsafe { self.run_avx2::<LAW, false>(mesh, plain, forced) };
            }
            self.run::<LAW, false>(mesh, plain, forced)
        })
    }

    fn advance_sensed(
        &mut self,
        mesh: &MeshModel,
        steps: u64,
        sensors: &mut Sensors,
    ) -> Result<(), SimError> {
        let excited = mesh.has_realism();
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: as in `advance`.
            return unsafe {
                if excited {
                    self.run_sensed_avx2::<true>(mesh, steps, sensors)
                } else {
                    self.run_sensed_avx2::<false>(mesh, steps, sensors)
                }
            };
        }
        if excited {
            self.run_sensed::<true>(mesh, steps, sensors)
        } else {
            self.run_sensed::<false>(mesh, steps, sensors)
        }
    }

    fn displacement(&self) -> &[f64] {
        &self.q.0
    }

    fn velocity(&self) -> &[f64] {
        &self.v.0
    }

    fn acceleration(&self) -> &[f64] {
        &self.a.0
    }

    fn mesh_stiffness(&self) -> &[f64] {
        &self.mesh_k
    }

    fn mesh_force(&self) -> &[f64] {
        &self.mesh_force
    }

    fn count_contact(&mut self) {
        // The compression c_j = −w_j·(T q) + e_j < 0: w_j·(T q) − e_j > 0.
        let wq = self.less_excitation::<true>(
            self.projections_at(&self.q, self.q[model::CARRIER + 2].sin_cos()),
        );
        for j in 0..M {
            self.loss_counts[j] += u64::from(wq[j] > 0.0 && self.geometric_k[j] > 0.0);
        }
        self.counted += 1;
    }

    fn sample_sensors(&self, sensors: &Sensors) -> (f64, f64) {
        let mut f = [0.0; M];
        let f = self.sensor_forces(sensors.elastic_forces(), &mut f);
        sensors.sample(&self.step_state(f))
    }

    fn contact_loss(&self) -> (u64, &[u64]) {
        (self.counted, &self.loss_counts)
    }

    fn step_count(&self) -> u64 {
        self.step
    }

    fn load_on_since(&self) -> Option<f64> {
        self.t0
    }

    fn set_state(&mut self, mesh: &MeshModel, q: &[f64], v: &[f64], a: &[f64]) {
        self.q.copy_from_slice(q);
        self.rotation = CarrierRotation::exact(self.q[model::CARRIER + 2]);
        self.v.copy_from_slice(v);
        self.a.copy_from_slice(a);
        let q = self.q.0;
        if mesh.has_realism() {
            self.update_mesh::<true>(mesh, &q);
        } else {
            self.update_mesh::<false>(mesh, &q);
        }
        self.mesh_k = self.geometric_k;
    }
}
