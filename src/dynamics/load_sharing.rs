//! Load sharing between the planets: each planet's share L_n = N F_n / Σ F of the load
//! (F_n its sun–planet mesh force) and the load-sharing factor K_γ = max L_n (ISO 6336-1,
//! AGMA 6123), quasi-static (here) or over a run (the command's `--duration`).

use nalgebra::{DMatrix, DVector};

use super::model::{self, Model};
use crate::gearset::GearSet;
use crate::mesh::{MeshKind, MeshModel};

/// The planets' shares of the load: L_n (they sum to N) and K_γ.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LoadShare {
    /// L_n = N F_n / Σ F, planet 1 first.
    pub load_share: Vec<f64>,
    /// max L_n.
    pub k_gamma: f64,
}

impl LoadShare {
    /// The shares of the planets' forces `forces_n` (N, one a planet).
    pub fn of(forces_n: &[f64]) -> Self {
        let n = forces_n.len() as f64;
        let total: f64 = forces_n.iter().sum();
        let load_share: Vec<f64> = forces_n.iter().map(|f| n * f / total).collect();
        let k_gamma = load_share.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Self {
            load_share,
            k_gamma,
        }
    }
}

/// The shares of a run: each planet's mean and peak sun-mesh force over the samples it
/// is handed ([`Self::add`]), as [`LoadShare`]s.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadShareMeter {
    sum_n: Vec<f64>,
    peak_n: Vec<f64>,
    samples: u64,
}

impl LoadShareMeter {
    /// A meter for `planets` planets, nothing counted.
    pub fn new(planets: usize) -> Self {
        Self {
            sum_n: vec![0.0; planets],
            peak_n: vec![f64::NEG_INFINITY; planets],
            samples: 0,
        }
    }

    /// Counts one sample's mesh forces (`Simulation::mesh_forces_n`: the sun meshes first).
    pub fn add(&mut self, mesh_forces_n: &[f64]) {
        for ((s, p), &f) in self
            .sum_n
            .iter_mut()
            .zip(&mut self.peak_n)
            .zip(mesh_forces_n)
        {
            *s += f;
            *p = p.max(f);
        }
        self.samples += 1;
    }

    /// The shares of the mean and of the peak forces, or None before any sample.
    pub fn shares(&self) -> Option<(LoadShare, LoadShare)> {
        (self.samples > 0).then(|| {
            let mean: Vec<f64> = self.sum_n.iter().map(|s| s / self.samples as f64).collect();
            (LoadShare::of(&mean), LoadShare::of(&self.peak_n))
        })
    }
}

/// Why a quasi-static solution failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("no static equilibrium: {0}")]
pub struct LoadShareError(String);

/// The static equilibrium of `gs` at the mean mesh stiffness under the sun's load torque
/// at carrier speed `speed_rpm` (Eq. 16 at the set speed, T_s = drive/ratio), the
/// carrier's rotation held (it reacts the drive torque), with the manufacturing errors'
/// excitation at t = 0 (pins and the carrier's run-out are constant; a gear's run-out
/// or pitch errors at their t = 0 position): K q = F + Σ_j k_j e_j w_j, the mesh forces
/// F_j = k_j (e_j − w_j·q). Returns each planet's sun-mesh force, N, and the shares.
pub fn quasi_static(gs: &GearSet, speed_rpm: f64) -> Result<(Vec<f64>, LoadShare), LoadShareError> {
    let model = Model::new(gs, gs.mass_matrix);
    let mesh = MeshModel::healthy(gs);
    let n = gs.planet_count();
    let k_mesh: Vec<f64> = (0..2 * n)
        .map(|j| mesh.mean_stiffness_n_per_m(if j < n { MeshKind::Sun } else { MeshKind::Ring }))
        .collect();
    let e: Vec<f64> = (0..2 * n)
        .map(|j| {
            let kind = if j < n { MeshKind::Sun } else { MeshKind::Ring };
            mesh.excitation().map_or(0.0, |x| x.at(kind, j % n, 0.0))
        })
        .collect();
    let k = model.stiffness_carrier_frame(&k_mesh);
    let mut f = DVector::zeros(model.dof);
    let drive = gs.drive_torque_n_m_per_rpm * speed_rpm;
    f[model::SUN + 2] -= drive / gs.load_ratio;
    for (j, v) in model.mesh_vectors.iter().enumerate() {
        for a in 0..v.len {
            f[v.idx[a]] += k_mesh[j] * e[j] * v.val[a];
        }
    }
    // The carrier's rotation held: its row and column out.
    let keep: Vec<usize> = (0..model.dof)
        .filter(|&i| i != model::CARRIER + 2)
        .collect();
    let kr = DMatrix::from_fn(keep.len(), keep.len(), |a, b| k[(keep[a], keep[b])]);
    let fr = DVector::from_fn(keep.len(), |a, _| f[keep[a]]);
    let qr = kr
        .lu()
        .solve(&fr)
        .filter(|q| q.iter().all(|x| x.is_finite()))
        .ok_or_else(|| {
            LoadShareError(format!(
                "the stiffness matrix of preset `{}` with the carrier held is singular (a member without support?)",
                gs.name
            ))
        })?;
    let mut q = DVector::zeros(model.dof);
    for (a, &i) in keep.iter().enumerate() {
        q[i] = qr[a];
    }
    let forces: Vec<f64> = (0..n)
        .map(|j| {
            let v = &model.mesh_vectors[j];
            let wq: f64 = (0..v.len).map(|a| v.val[a] * q[v.idx[a]]).sum();
            k_mesh[j] * (e[j] - wq)
        })
        .collect();
    let share = LoadShare::of(&forces);
    Ok((forces, share))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_perfect_gear_set_shares_equally_and_the_forces_carry_the_torque() {
        let gs = GearSet::load("yang2017").unwrap();
        let (forces, share) = quasi_static(&gs, 237.0).unwrap();
        for l in &share.load_share {
            assert!((l - 1.0).abs() < 1e-9, "{share:?}");
        }
        // Σ F r_bs = T_s (the sun's load, carried by its meshes): to rounding.
        let ts = gs.drive_torque_n_m_per_rpm * 237.0 / gs.load_ratio;
        let torque: f64 = forces.iter().sum::<f64>() * gs.sun_base_radius_m;
        assert!((torque / ts - 1.0).abs() < 1e-9, "{torque} vs {ts}");
    }
}
