//! Building the kernel from the model: A0⁻¹ (mass, bearings, supports, no mesh), Z =
//! A0⁻¹W and G = WᵀZ, the springs and mesh directions in the step's layout, the damping
//! and load constants.

use nalgebra::DMatrix;

use super::super::model::Model;
use super::dispatch::has_avx2;
use super::layout::{MeshVec, MeshVecs, StateVec, mesh_layout, planet_bearings};
use super::rotation::CarrierRotation;
use super::{Core, DECOUPLED, StepParams, coupled};
use crate::mesh::{ExcitationMemos, FrictionMemos, MeshMemos, RealismMemos};

impl<const D: usize, const M: usize> Core<D, M> {
    /// Builds the kernel for `model` (which must have D DOFs and M meshes).
    pub fn new(model: &Model, p: StepParams) -> Self {
        assert_eq!(
            (model.dof, model.mesh_vectors.len()),
            (D, M),
            "kernel sizes"
        );
        let dt = p.dt;
        let c_k = p.beta * dt / 2.0 + dt * dt / 4.0;
        let a_m = 1.0 + p.alpha * dt / 2.0;
        let mut diag_k = [0.0; D];
        for s in model.springs.iter().filter(|s| s.v.len == 1) {
            diag_k[s.v.idx[0]] += s.k * s.v.val[0] * s.v.val[0];
        }
        let bearings = planet_bearings(&model.springs);
        let mut w = [MeshVec { val: [0.0; 7] }; M];
        for (j, (dst, v)) in w.iter_mut().zip(&model.mesh_vectors).enumerate() {
            assert_eq!(
                (v.len, v.idx),
                (7, mesh_layout(j, M)),
                "mesh {j} has the model's layout"
            );
            dst.val.copy_from_slice(&v.val[..7]);
        }
        let k_fixed = model.stiffness_carrier_frame(&[0.0; M]);
        let a0_inv = (&model.mass * a_m + k_fixed * c_k)
            .cholesky()
            .expect("M is positive definite and the supports positive semi-definite")
            .inverse();
        // Without the meshes the sun and the ring are held by their own supports alone
        // (diagonal springs and masses), so A0⁻¹ couples their coordinates to nothing:
        // `solve_free` relies on it.
        for j in DECOUPLED {
            for i in (0..D).filter(|&i| i != j) {
                assert!(
                    a0_inv[(i, j)] == 0.0 && a0_inv[(j, i)] == 0.0,
                    "A0⁻¹ couples coordinates {i} and {j}: entries ({i}, {j}) = {}, ({j}, {i}) = {}",
                    a0_inv[(i, j)],
                    a0_inv[(j, i)]
                );
            }
        }
        // The step's friction relies on every planet's friction direction being the same,
        // (cos α, −σ sin α) in its sun mesh and (cos α, σ sin α) in its ring mesh.
        for d in &model.friction_directions {
            let first = model.friction_directions[0];
            assert!(
                d[2] == first[2] && d[3].abs() == first[3].abs(),
                "planet friction directions {d:?} vs {first:?}"
            );
        }
        let wd = DMatrix::from_fn(D, M, |i, j| model.mesh_vectors[j].to_dense(D)[i]);
        let z = &a0_inv * &wd;
        let g = wd.transpose() * &z;
        let mut mass_diag = [0.0; D];
        let mut mass_off = Vec::new();
        for i in 0..D {
            for j in 0..D {
                let m = model.mass[(i, j)];
                if i == j {
                    mass_diag[i] = m;
                } else if m != 0.0 {
                    mass_off.push((i, j, m));
                }
            }
        }
        Self {
            c_k,
            inv_c_k: 1.0 / c_k,
            // The products the step forms first (left to right), formed once: the same bits.
            alpha_mass_diag: mass_diag.map(|m| p.alpha * m),
            mass_off,
            neg_diag_k: diag_k.map(|k| -k),
            bearings,
            wt: MeshVecs::new(&w),
            a0_inv_coupled: std::array::from_fn(|c| {
                std::array::from_fn(|r| {
                    let n = D - DECOUPLED.len();
                    if c < n && r < n {
                        a0_inv[(coupled(r), coupled(c))]
                    } else {
                        0.0
                    }
                })
            }),
            a0_inv_diag: std::array::from_fn(|i| a0_inv[(i, i)]),
            z_cols: std::array::from_fn(|j| std::array::from_fn(|i| z[(i, j)])),
            g_cols: std::array::from_fn(|k| std::array::from_fn(|i| g[(i, k)])),
            q: StateVec([0.0; D]),
            v: StateVec([0.0; D]),
            a: StateVec([0.0; D]),
            mesh_k: [0.0; M],
            mesh_force: [0.0; M],
            geometric_k: [0.0; M],
            excitation_m: [0.0; M],
            tooth_memo: MeshMemos::EMPTY,
            excitation_memo: ExcitationMemos::EMPTY,
            friction_lanes: [[0.0; M]; 3],
            friction_memo: FrictionMemos::EMPTY,
            realism_memo: RealismMemos::EMPTY,
            friction_dirs: std::array::from_fn(|k| {
                std::array::from_fn(|j| model.friction_directions[j][k])
            }),
            contact: p.contact.model,
            backlash: std::array::from_fn(|j| {
                if j < M / 2 {
                    p.contact.sun_backlash_m
                } else {
                    p.contact.ring_backlash_m
                }
            }),
            loss_counts: [0; M],
            counted: 0,
            t0: (p.reference_speed_rad_s > 0.0).then_some(0.0),
            p,
            step: 0,
            sun_torque: 0.0,
            rotation: CarrierRotation::exact(0.0),
            avx2: has_avx2(),
        }
    }
}
