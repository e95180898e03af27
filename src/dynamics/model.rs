//! Assembly of the planar 3(N+3)-DOF model (readings §2–4).
//!
//! Coordinates q = [x_c, y_c, θ_c, x_r, y_r, θ_r, x_s, y_s, θ_s, (ζ_n, η_n, φ_n) n = 1..N].
//! Central members use fixed axes; planet n uses the frame revolving with the
//! instantaneous carrier angle. Every spring is k_e v_e v_eᵀ with δ_e = v_e·q.
//!
//! All spring vectors depend on the carrier angle Θ only through the direction of the
//! central members' translations. Expressed in the *carrier frame* — central
//! translations rotated by −Θ — every vector is constant. [`Model`] stores them in that
//! frame; [`rotation`] maps fixed-frame translations into it.

use nalgebra::DMatrix;

use crate::gearset::{GearSet, MassMatrixVariant};

/// Index of x_c; y_c and θ_c follow.
pub const CARRIER: usize = 0;
/// Index of x_r; y_r and θ_r follow.
pub const RING: usize = 3;
/// Index of x_s; y_s and θ_s follow.
pub const SUN: usize = 6;
/// Index of ζ_n of planet `n` (0-based); η_n and φ_n follow.
pub const fn planet(n: usize) -> usize {
    9 + 3 * n
}
/// Indices of the central members' translations (x, y pairs), rotated between frames.
pub const CENTRAL_TRANSLATIONS: [usize; 3] = [CARRIER, RING, SUN];

/// A sparse vector with at most 7 entries (a mesh spring touches 7 coordinates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SparseVec {
    /// The coordinates of the entries (the first `len`).
    pub idx: [usize; 7],
    /// The entries' values.
    pub val: [f64; 7],
    /// Number of entries in use.
    pub len: usize,
}

impl SparseVec {
    fn new(entries: &[(usize, f64)]) -> Self {
        let mut v = Self {
            idx: [0; 7],
            val: [0.0; 7],
            len: entries.len(),
        };
        for (k, &(i, x)) in entries.iter().enumerate() {
            v.idx[k] = i;
            v.val[k] = x;
        }
        v
    }

    /// Dense copy of length `n`.
    pub fn to_dense(&self, n: usize) -> Vec<f64> {
        let mut d = vec![0.0; n];
        for k in 0..self.len {
            d[self.idx[k]] += self.val[k];
        }
        d
    }
}

/// A spring of constant stiffness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spring {
    /// The spring's direction: its deflection is v·q.
    pub v: SparseVec,
    /// Its stiffness, N/m (or N m/rad).
    pub k: f64,
}

/// The model's constant parts: mass matrix, constant springs (carrier frame) and the
/// 2N mesh directions (carrier frame; sun meshes first, then ring meshes).
#[derive(Debug, Clone)]
pub struct Model {
    /// Degrees of freedom, 3(N + 3).
    pub dof: usize,
    /// Number of planets N.
    pub planets: usize,
    /// M, kg and kg m² (constant in these coordinates).
    pub mass: DMatrix<f64>,
    /// Bearings and torsional supports.
    pub springs: Vec<Spring>,
    /// Mesh vectors v_e; their stiffness k_e(t) comes from [`crate::mesh::MeshModel`].
    pub mesh_vectors: Vec<SparseVec>,
    /// Tooth friction's direction on each mesh's bodies, in the 2N order (carrier frame):
    /// the unit force perpendicular to the line of action on the central member's x, y and
    /// the planet's ζ, η, as the generalised force of f = μ λ N, positive λ where the
    /// central gear slides in +n (its friction force is −f n): central −n, planet +n, with
    /// n = (cos β, sin β), β the line's angle ψ ∓ σα (`mesh::FrictionTables` has the
    /// derivation; the moments are its arms).
    pub friction_directions: Vec<[f64; 4]>,
}

impl Model {
    /// Assembles the model of `gs` with the mass matrix `variant`.
    pub fn new(gs: &GearSet, variant: MassMatrixVariant) -> Self {
        let n = gs.planet_count();
        let dof = gs.dof_count();
        let (m, i) = (gs.mass_kg, gs.inertia_kg_m2);
        let rc = gs.carrier_radius_m;
        let nf = n as f64;
        let mut mass = DMatrix::zeros(dof, dof);
        let diag = [
            m.carrier,
            m.carrier,
            i.carrier + nf * m.planet * rc * rc,
            m.ring,
            m.ring,
            i.ring,
            m.sun,
            m.sun,
            i.sun,
        ];
        for (k, &d) in diag.iter().enumerate() {
            mass[(k, k)] = d;
        }
        let th_c = CARRIER + 2;
        for p in 0..n {
            let b = planet(p);
            mass[(b, b)] = m.planet;
            mass[(b + 1, b + 1)] = m.planet;
            mass[(b + 2, b + 2)] = i.planet;
            if variant == MassMatrixVariant::Consistent {
                // T ⊃ m_p r_c θ̇_c η̇_n + I_p θ̇_c φ̇_n + ½ I_p θ̇_c² per planet.
                mass[(th_c, th_c)] += i.planet;
                mass[(th_c, b + 1)] = m.planet * rc;
                mass[(b + 1, th_c)] = m.planet * rc;
                mass[(th_c, b + 2)] = i.planet;
                mass[(b + 2, th_c)] = i.planet;
            }
        }

        let bear = gs.bearings_n_per_m.0;
        let tors = gs.torsion_n_m_per_rad.0;
        let mut springs = Vec::new();
        let mut push = |entries: &[(usize, f64)], k: f64| {
            if k > 0.0 {
                springs.push(Spring {
                    v: SparseVec::new(entries),
                    k,
                });
            }
        };
        for (base, kb, kt) in [
            (CARRIER, bear.carrier, tors.carrier),
            (RING, bear.ring, tors.ring),
            (SUN, bear.sun, tors.sun),
        ] {
            push(&[(base, 1.0)], kb);
            push(&[(base + 1, 1.0)], kb);
            push(&[(base + 2, 1.0)], kt);
        }
        for (p, &psi) in gs.planet_angles_rad.iter().enumerate() {
            let b = planet(p);
            let (s, c) = psi.sin_cos();
            push(&[(CARRIER, c), (CARRIER + 1, s), (b, -1.0)], bear.planet);
            push(
                &[(CARRIER, -s), (CARRIER + 1, c), (b + 1, -1.0)],
                bear.planet,
            );
            push(&[(b + 2, 1.0)], tors.planet);
        }

        let (rbs, rbp, rbr) = (
            gs.sun_base_radius_m,
            gs.planet_base_radius_m,
            gs.ring_base_radius_m,
        );
        let sigma = gs.flank_sign;
        let (sa, ca) = gs.pressure_angle_rad.sin_cos();
        let mut sun_meshes = Vec::with_capacity(n);
        let mut ring_meshes = Vec::with_capacity(n);
        let mut sun_friction = Vec::with_capacity(n);
        let mut ring_friction = Vec::with_capacity(n);
        for (p, &psi) in gs.planet_angles_rad.iter().enumerate() {
            let b = planet(p);
            let bs = psi - sigma * gs.pressure_angle_rad;
            let br = psi + sigma * gs.pressure_angle_rad;
            // n in the planet's frame: (cos α, ∓σ sin α).
            sun_friction.push([-bs.cos(), -bs.sin(), ca, -sigma * sa]);
            ring_friction.push([-br.cos(), -br.sin(), ca, sigma * sa]);
            sun_meshes.push(SparseVec::new(&[
                (SUN, -bs.sin()),
                (SUN + 1, bs.cos()),
                (SUN + 2, rbs),
                (th_c, -rbs),
                (b, -sigma * sa),
                (b + 1, -ca),
                (b + 2, rbp),
            ]));
            ring_meshes.push(SparseVec::new(&[
                (RING, -br.sin()),
                (RING + 1, br.cos()),
                (RING + 2, rbr),
                (th_c, -rbr),
                (b, sigma * sa),
                (b + 1, -ca),
                (b + 2, -rbp),
            ]));
        }
        sun_meshes.extend(ring_meshes);
        sun_friction.extend(ring_friction);
        Self {
            dof,
            planets: n,
            mass,
            springs,
            mesh_vectors: sun_meshes,
            friction_directions: sun_friction,
        }
    }

    /// K in the carrier frame for mesh stiffnesses `mesh_k` (N/m, length 2N).
    pub fn stiffness_carrier_frame(&self, mesh_k: &[f64]) -> DMatrix<f64> {
        let mut k = DMatrix::zeros(self.dof, self.dof);
        let mut add = |v: &SparseVec, ke: f64| {
            for a in 0..v.len {
                for b in 0..v.len {
                    k[(v.idx[a], v.idx[b])] += ke * v.val[a] * v.val[b];
                }
            }
        };
        for s in &self.springs {
            add(&s.v, s.k);
        }
        for (v, &ke) in self.mesh_vectors.iter().zip(mesh_k) {
            add(v, ke);
        }
        k
    }

    /// K in fixed axes at carrier angle `carrier_angle_rad`: Tᵀ K' T.
    pub fn stiffness_fixed_frame(&self, mesh_k: &[f64], carrier_angle_rad: f64) -> DMatrix<f64> {
        let t = rotation(self.dof, carrier_angle_rad);
        t.transpose() * self.stiffness_carrier_frame(mesh_k) * t
    }

    /// The rigid-body rotation of the train with the ring fixed, normalised to θ_c = 1:
    /// θ_s = 1 + r_br/r_bs and φ_n = −r_br/r_bp.
    pub fn rigid_mode(&self, gs: &GearSet) -> Vec<f64> {
        let mut phi = vec![0.0; self.dof];
        phi[CARRIER + 2] = 1.0;
        phi[SUN + 2] = gs.model_ratio();
        for p in 0..self.planets {
            phi[planet(p) + 2] = gs.model_planet_ratio();
        }
        phi
    }

    /// J_lss = φᵀMφ of the rigid mode, kg m² (the paper's Eq. 17 inertia).
    pub fn rigid_inertia_kg_m2(&self, gs: &GearSet) -> f64 {
        let phi = nalgebra::DVector::from_vec(self.rigid_mode(gs));
        (phi.transpose() * &self.mass * &phi)[(0, 0)]
    }
}

/// T(Θ): maps fixed-axis coordinates to the carrier frame (central translations rotated
/// by −Θ, everything else unchanged). Orthogonal, and M is invariant under it.
pub fn rotation(dof: usize, carrier_angle_rad: f64) -> DMatrix<f64> {
    let mut t = DMatrix::identity(dof, dof);
    let (s, c) = carrier_angle_rad.sin_cos();
    for b in CENTRAL_TRANSLATIONS {
        t[(b, b)] = c;
        t[(b, b + 1)] = s;
        t[(b + 1, b)] = -s;
        t[(b + 1, b + 1)] = c;
    }
    t
}
