//! Parametric stability (issue 11): the Floquet multipliers of the linearised,
//! mesh-periodic model at constant speed, computed with the project's own Newmark kernel.
//!
//! With the train turning rigidly at a constant carrier speed Ω and no load, the planet
//! spins advance at the rigid rate and every mesh stiffness k_j(t) is periodic with the
//! mesh period T_m = 2π / (z_p (r_br/r_bp) Ω) (the model's own mesh rate). Small motions
//! about that rigid rotation obey the homogeneous, T_m-periodic linear equations
//! M ẍ + (αM + βK(t)) ẋ + K(t) x = 0 in the carrier frame: the equations the kernel
//! integrates, with the loads' constant parts gone (see below for their changes). The kernel steps each of 2D small initial states (D
//! degrees of freedom: each coordinate and each velocity in turn) over one period, with
//! the mesh phase advanced at the rigid spin rate (so k(t) follows the nominal motion,
//! switching at its instants); the final states divided by the perturbation are the
//! columns of the monodromy matrix Φ of the Newmark map (Floquet theory: e.g. Nayfeh & Mook, *Nonlinear
//! Oscillations*, 1979, §5.2; for gears, Lin & Parker, J. Sound Vib. 249 (2002)). Its
//! eigenvalues are the multipliers: the run is stable when all lie inside the unit circle.
//!
//! The rigid-body rotation (a displacement along the rigid mode r, K r = 0: the train's
//! angle) is neutral, multiplier exactly 1: it is excluded by taking the eigenvalues of Φ
//! on the orthogonal complement of (r, 0). A rigid *speed* change is kept: the load
//! brings it back (that multiplier is the speed regulation, e^{−λT_m} with
//! λ ≈ 2 T_s θ_s/(Ω J_lss), plus the α damping).
//!
//! The load is linearised too: Eq. 16's sun torque T_s (θ̇_c/Ω)² changes by
//! −2 T_s δθ̇_c/Ω, a velocity coupling from the carrier to the sun that the kernel applies
//! by measuring θ̇_c from Ω (`reference_speed_rad_s`). It is a non-conservative coupling
//! and can be far larger than the modal damping: on the rig at 300 rpm 2T_s/Ω = 0.53
//! N m s, against ~0.007 N m s of Rayleigh damping in the first rotational mode.
//!
//! What this linearisation leaves out (documented, not hidden): the speed slip (it is
//! taken about the set speed Ω, not the settled 0.99 Ω), the broken tooth (the analysis
//! is of the healthy stage: a fault makes the period a planet revolution), and the contact
//! law (linear springs, no separation).

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::config::{ConfigError, RunConfig, SimError};
use super::kernel::{self, StepParams};
use super::model::{self, Model};
use crate::gearset::{Contact, GearSet};
use crate::mesh::{MeshModel, ToothMemo};

/// |multiplier| above which the model is called unstable: 1 plus a margin for rounding
/// (an undamped model has multipliers on the unit circle).
pub const UNSTABLE_ABOVE: f64 = 1.0 + 1e-6;

/// The stability of the linearised model at one speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stability {
    /// The carrier speed, rpm.
    pub speed_rpm: f64,
    /// The largest |multiplier| over one mesh period, the rigid angle excluded.
    pub max_multiplier: f64,
    /// max_multiplier ≤ [`UNSTABLE_ABOVE`].
    pub stable: bool,
    /// ln(max_multiplier) / T_m: the growth (> 0) or decay rate of the least damped
    /// motion, 1/s.
    pub growth_rate_per_s: f64,
    /// The model's mesh period T_m, s.
    pub mesh_period_s: f64,
    /// Newmark steps per period (dt = T_m / steps ≤ the requested dt).
    pub steps: u64,
    /// Every multiplier (the rigid angle excluded) as [re, im], largest modulus first.
    pub multipliers: Vec<[f64; 2]>,
}

/// Why the multipliers could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StabilityError {
    /// The run configuration is out of range.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A Newmark step of the period map failed.
    #[error("the Newmark step failed while computing the monodromy matrix: {0}")]
    Step(#[from] SimError),
    /// The rigid angle's column of the period map is off by this residual.
    #[error("the rigid angle is not invariant under the period map (residual {0:.3e})")]
    NotInvariant(f64),
    /// An overflow (e.g. absurd loads): the eigenvalue iteration would not end on it.
    #[error(
        "the period map is not finite (the linearised stage overflows: check the preset's loads and damping)"
    )]
    NotFinite,
}

/// Perturbations of q (m or rad) and of q̇ (m/s or rad/s). Their size cancels out of Φ:
/// the perturbation is stepped alone, so nothing large is subtracted and any size is
/// exact to rounding. This one makes the model's two nonlinearities vanish: the frame
/// rotation by the perturbed carrier angle (relative size ~ the angle) and the
/// perturbed spin's share of the mesh phase (below the phase's last bit).
const DQ: f64 = 1e-20;
const DV: f64 = 1e-20;

/// The monodromy matrix Φ of `gs` (healthy, linear contact) at `speed_rpm`, stepped with
/// at most `dt_s` per step, with the rigid mode r, the period T_m and the step count.
type Monodromy = (DMatrix<f64>, DVector<f64>, f64, u64);

fn monodromy(gs: &GearSet, speed_rpm: f64, dt_s: f64) -> Result<Monodromy, StabilityError> {
    // A run's checks of speed and step (one step per "sample": the rate always fits).
    let config = RunConfig {
        speed_profile: None,
        set_speed_rpm: speed_rpm,
        dt_s,
        sample_rate_hz: 1.0 / dt_s,
        faults: Vec::new(),
    };
    config.validate(gs)?;
    let model = Model::new(gs, gs.mass_matrix);
    let d = model.dof;
    let run_params = StepParams::for_run(gs, &config);
    let omega = run_params.omega_set;
    let mesh_hz =
        f64::from(gs.teeth.planet) * gs.model_planet_ratio().abs() * omega / std::f64::consts::TAU;
    let period = 1.0 / mesh_hz;
    let steps = (period / dt_s).ceil().max(1.0) as u64;
    // The run's constants less the drive's constant torque, with linear contact and the
    // load linearised about Ω.
    let params = StepParams {
        dt: period / steps as f64,
        drive_torque_n_m: 0.0,
        contact: Contact::default(),
        reference_speed_rad_s: omega,
        ..run_params
    };
    // The perturbation's equation is homogeneous: the manufacturing errors' forcing is
    // left out (their phase shifts stay in the stiffness).
    let base = MeshModel::healthy(gs).without_excitation();
    let rigid = DVector::from_vec(model.rigid_mode(gs));
    // The perturbation alone is stepped (no rigid rotation to subtract, so no rounding
    // of large angles): the mesh phase advances with the nominal rigid spin instead, one
    // pitch per period, at the predictor's time where the kernel evaluates k. The period
    // starts half a step in (Floquet multipliers do not depend on where it starts), so no
    // step sits exactly on a tooth pair's entry or exit, where the perturbation's own
    // tiny spin would pick a side of the jump in k.
    let phase = |n: f64, base: &MeshModel, mesh: &mut MeshModel| {
        mesh.shift_phase_offsets(base.phasing(), (n + 0.5) / steps as f64);
    };
    let mut mesh = base.clone();
    phase(0.0, &base, &mut mesh);
    let mut k0 = vec![0.0; model.mesh_vectors.len()];
    mesh.all_stiffness(
        &vec![0.0; model.planets],
        &mut k0,
        &mut vec![ToothMemo::EMPTY; 2 * model.planets],
    );
    // a = M⁻¹(−C v − K q) at the period's start.
    let k = model.stiffness_carrier_frame(&k0);
    let c = &model.mass * gs.damping.alpha_per_s + &k * gs.damping.beta_s;
    let m_chol = model
        .mass
        .clone()
        .cholesky()
        .expect("M is positive definite");
    // The linearised load: −2 T_s/Ω on the sun per unit carrier speed.
    let load_gain = 2.0 * params.sun_load_n_m / omega;
    let run = |q: &DVector<f64>, v: &DVector<f64>, mesh: &mut MeshModel| {
        let mut f = -(&c * v) - &k * q;
        f[model::SUN + 2] -= load_gain * v[model::CARRIER + 2];
        let a = m_chol.solve(&f);
        let mut ker = kernel::for_model(&model, params.clone());
        phase(0.0, &base, mesh);
        ker.set_state(mesh, q.as_slice(), v.as_slice(), a.as_slice());
        for n in 1..=steps {
            phase(n as f64, &base, mesh);
            ker.advance(mesh, 1, false)?;
        }
        let mut x = DVector::zeros(2 * d);
        x.rows_mut(0, d).copy_from_slice(ker.displacement());
        x.rows_mut(d, d).copy_from_slice(ker.velocity());
        Ok::<_, SimError>(x)
    };
    let mut phi = DMatrix::zeros(2 * d, 2 * d);
    for i in 0..2 * d {
        let (mut q, mut v) = (DVector::zeros(d), DVector::zeros(d));
        let h = if i < d { DQ } else { DV };
        if i < d {
            q[i] = h;
        } else {
            v[i - d] = h;
        }
        let col = run(&q, &v, &mut mesh)? / h;
        phi.set_column(i, &col);
    }
    Ok((phi, rigid, period, steps))
}

/// The stability of `gs` at `speed_rpm` (see the module docs).
pub fn stability(gs: &GearSet, speed_rpm: f64, dt_s: f64) -> Result<Stability, StabilityError> {
    let (phi, rigid, period, steps) = monodromy(gs, speed_rpm, dt_s)?;
    let multipliers = restricted_eigenvalues(&phi, &rigid)?;
    let max_multiplier = multipliers.first().map_or(0.0, |m| m[0].hypot(m[1]));
    Ok(Stability {
        speed_rpm,
        max_multiplier,
        stable: max_multiplier <= UNSTABLE_ABOVE,
        growth_rate_per_s: max_multiplier.ln() / period,
        mesh_period_s: period,
        steps,
        multipliers,
    })
}

/// A speed where a mesh harmonic meets a natural frequency: `h f_m = f_n` (a forced
/// resonance) or `h f_m = 2 f_n` (the principal parametric resonance of Mathieu-type
/// equations, where instability regions of a periodically stiffened system open).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossing {
    /// The carrier speed at which the orders cross, rpm.
    pub speed_rpm: f64,
    /// The mesh harmonic h.
    pub harmonic: u32,
    /// The natural frequency f_n crossed, Hz.
    pub natural_hz: f64,
    /// 1: h f_m = f_n; 2: h f_m = 2 f_n.
    pub multiple: u32,
}

/// The crossings of the mesh harmonics 1..=`max_harmonic` with the natural frequencies
/// `natural_hz` (at mean mesh stiffness) between `lo_rpm` and `hi_rpm`, by speed.
pub fn crossings(
    gs: &GearSet,
    natural_hz: &[f64],
    lo_rpm: f64,
    hi_rpm: f64,
    max_harmonic: u32,
) -> Vec<Crossing> {
    // The model's mesh rate per rpm of the carrier.
    let mesh_hz_per_rpm = f64::from(gs.teeth.planet) * gs.model_planet_ratio().abs() / 60.0;
    let mut out = Vec::new();
    for &f in natural_hz.iter().filter(|f| **f > 1e-6) {
        for multiple in [1, 2] {
            for h in 1..=max_harmonic {
                let speed = f64::from(multiple) * f / (f64::from(h) * mesh_hz_per_rpm);
                if (lo_rpm..=hi_rpm).contains(&speed) {
                    out.push(Crossing {
                        speed_rpm: speed,
                        harmonic: h,
                        natural_hz: f,
                        multiple,
                    });
                }
            }
        }
    }
    out.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
    out
}

/// Eigenvalues of `phi` (2D × 2D) on the orthogonal complement of the rigid angle
/// (r, 0), largest modulus first.
fn restricted_eigenvalues(
    phi: &DMatrix<f64>,
    rigid: &DVector<f64>,
) -> Result<Vec<[f64; 2]>, StabilityError> {
    if !phi.iter().all(|x| x.is_finite()) {
        return Err(StabilityError::NotFinite);
    }
    let n = phi.nrows();
    let d = n / 2;
    let r = rigid.normalize();
    let mut v = DVector::zeros(n);
    v.rows_mut(0, d).copy_from(&r);
    let mut basis: Vec<DVector<f64>> = vec![v];
    // Gram–Schmidt (twice, for orthogonality to rounding) of the unit vectors against
    // the rigid angle: the first 2D − 1 survivors span the complement.
    for i in 0..n {
        let mut e = DVector::zeros(n);
        e[i] = 1.0;
        for _ in 0..2 {
            for b in &basis {
                let p = b.dot(&e);
                e.axpy(-p, b, 1.0);
            }
        }
        let norm = e.norm();
        if norm > 1e-6 && basis.len() < n {
            basis.push(e / norm);
        }
    }
    let v = DMatrix::from_columns(&basis[..1]);
    let p = DMatrix::from_columns(&basis[1..]);
    // Invariance check: the part of Φ V outside V, relative to ‖Φ‖ (rounding only).
    let leak = (p.transpose() * (phi * &v)).norm() / phi.norm().max(f64::MIN_POSITIVE);
    if leak.is_nan() || leak > 1e-9 {
        return Err(StabilityError::NotInvariant(leak));
    }
    let a22 = p.transpose() * phi * &p;
    let mut mu: Vec<[f64; 2]> = a22
        .complex_eigenvalues()
        .iter()
        .map(|z| [z.re, z.im])
        .collect();
    mu.sort_by(|a, b| b[0].hypot(b[1]).total_cmp(&a[0].hypot(a[1])));
    Ok(mu)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_overflowing_stage_is_an_error_not_a_hang() {
        // Found by tests/app_threads.rs: with a drive torque of 1e300 N m/rpm the period
        // map is NaN, on which the eigenvalue iteration never ended.
        let mut gs = GearSet::load("yang2017").unwrap();
        gs.drive_torque_n_m_per_rpm = 1e300;
        let e = stability(&gs, 237.0, 1e-6).unwrap_err();
        assert!(matches!(e, StabilityError::NotFinite), "{e}");
    }

    #[test]
    fn constant_stiffness_gives_the_modal_decay() {
        // One pair always in contact (e = 1) of constant stiffness (m = 1): K is constant,
        // so each mode decays by e^{−ζωT} with Rayleigh ζω = (α + βω²)/2, and a rigid
        // speed change by e^{−αT} (the load's feedback made negligible).
        let mut gs = GearSet::load("yang2017").unwrap();
        gs.contact_ratio = 1.0;
        gs.mesh.m_external = 1.0;
        gs.mesh.m_internal = 1.0;
        gs.drive_torque_n_m_per_rpm = 1e-12;
        let s = stability(&gs, 237.0, 1e-6).unwrap();
        // 2D − 1 = 35 multipliers (18 DOF, the rigid angle excluded).
        assert_eq!(s.multipliers.len(), 35);
        let (a, b, t) = (gs.damping.alpha_per_s, gs.damping.beta_s, s.mesh_period_s);
        let rigid = (-a * t).exp();
        assert!(
            (s.max_multiplier - rigid).abs() < 1e-9,
            "{} vs {rigid}",
            s.max_multiplier
        );
        // The least damped vibration: the lowest mode, 743.20 Hz (Table 2), a pair.
        let w = std::f64::consts::TAU * 743.20;
        let want = (-(a + b * w * w) / 2.0 * t).exp();
        let second = s.multipliers[1][0].hypot(s.multipliers[1][1]);
        // Newmark's amplitude is exact for constant K; 1e-5 covers ωΔt = 0.005 effects.
        assert!((second - want).abs() < 1e-5, "{second} vs {want}");
    }

    #[test]
    fn manufacturing_errors_force_the_run_not_its_stability() {
        // A run-out shifts no mesh phase: the period map is the perfect gear set's, bit for
        // bit (the forcing, stepped with the perturbation, had made it affine).
        let gs = GearSet::load("yang2017").unwrap();
        let mut with = gs.clone();
        let spec = ["runout@sun,amplitude_um=5".to_string()];
        crate::gearset::errors::add_specs(&mut with, &spec).unwrap();
        let (a, b) = (
            stability(&gs, 237.0, 2e-6).unwrap(),
            stability(&with, 237.0, 2e-6).unwrap(),
        );
        assert_eq!(a.max_multiplier.to_bits(), b.max_multiplier.to_bits());
    }

    #[test]
    fn bad_speed_is_refused() {
        let gs = GearSet::load("yang2017").unwrap();
        let e = stability(&gs, -1.0, 1e-6).unwrap_err().to_string();
        assert!(e.contains("--speed") && e.contains("-1"), "{e}");
    }
}
