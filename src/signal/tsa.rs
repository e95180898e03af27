//! Time-synchronous averaging (issue 13, item 3) and the TSA's residual, difference and
//! regular signals.
//!
//! The TSA is the mean of the whole revolutions of an angle-domain signal (McFadden,
//! "A revised model for the extraction of periodic waveforms by time domain averaging",
//! MSSP 1987). Its decomposition follows MATLAB's `tsaresidual` and `tsadifference`
//! (Predictive Maintenance Toolbox), on the record's DFT, where bin k is order k of the
//! record's revolution:
//! - **residual** = TSA minus its mean, minus the shaft orders 1..=`shaft_harmonics`,
//!   minus the mesh harmonics k·`mesh_bin` (k = 1..=`mesh_harmonics`, 0 = every one below
//!   the Nyquist order);
//! - **difference** = residual minus the sidebands k·`mesh_bin` ± s, s = 1..=`sidebands`,
//!   of those mesh harmonics;
//! - **regular** = TSA − mean − difference: the removed periodic meshing components.
//!
//! Removing a bin zeroes it (and, for a real record, its mirror): the components are
//! exact orders of the record, so nothing leaks into neighbouring bins.

use realfft::RealFftPlanner;
use rustfft::num_complex::Complex64;

use super::SignalError;

/// Fewest revolutions averaged.
pub const MIN_REVOLUTIONS: usize = 3;

/// Which orders the decomposition removes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TsaOrders {
    /// Mesh order in the record's revolution (z_r for a carrier TSA, z_p for a planet's
    /// tooth-mesh average).
    pub mesh_bin: usize,
    /// Mesh harmonics removed (0: every one below the Nyquist order).
    pub mesh_harmonics: usize,
    /// Shaft orders 1..=this removed from the residual.
    pub shaft_harmonics: usize,
    /// Sidebands ±1..=this around each removed mesh harmonic removed from the difference.
    pub sidebands: usize,
}

impl TsaOrders {
    /// MATLAB's defaults around mesh order `mesh_bin`: every mesh harmonic, shaft order
    /// 1, first-order sidebands.
    pub fn standard(mesh_bin: usize) -> Self {
        Self {
            mesh_bin,
            mesh_harmonics: 0,
            shaft_harmonics: 1,
            sidebands: 1,
        }
    }
}

/// A TSA record and its decomposition.
#[derive(Debug, Clone, PartialEq)]
pub struct TsaParts {
    /// The synchronous average, one revolution.
    pub tsa: Vec<f64>,
    /// The residual: the TSA less its shaft and mesh orders.
    pub residual: Vec<f64>,
    /// The difference signal: the residual less the mesh sidebands too.
    pub difference: Vec<f64>,
    /// The regular signal: the TSA less its mean and the difference signal (the periodic meshing components).
    pub regular: Vec<f64>,
    /// Amplitude of order k of the TSA (k = 0..=len/2), signal units.
    pub order_amplitude: Vec<f64>,
    /// The mesh harmonics removed (their orders).
    pub mesh_orders: Vec<usize>,
}

/// The TSA of `whole` (`revolutions` × `samples_per_rev` samples).
pub fn average(whole: &[f64], samples_per_rev: usize) -> Result<Vec<f64>, SignalError> {
    let revolutions = whole.len() / samples_per_rev.max(1);
    if revolutions < MIN_REVOLUTIONS {
        return Err(SignalError::Revolutions {
            got: revolutions,
            need: MIN_REVOLUTIONS,
        });
    }
    let mut tsa = vec![0.0; samples_per_rev];
    for rev in whole.chunks_exact(samples_per_rev) {
        for (a, v) in tsa.iter_mut().zip(rev) {
            *a += v;
        }
    }
    let scale = 1.0 / revolutions as f64;
    tsa.iter_mut().for_each(|a| *a *= scale);
    Ok(tsa)
}

impl TsaParts {
    /// Decomposes the record `tsa` (one revolution).
    pub fn of(tsa: Vec<f64>, orders: TsaOrders) -> Self {
        let n = tsa.len();
        let mut planner = RealFftPlanner::<f64>::new();
        let fwd = planner.plan_fft_forward(n);
        let inv = planner.plan_fft_inverse(n);
        let mut buf = tsa.clone();
        let mut spec = fwd.make_output_vec();
        fwd.process(&mut buf, &mut spec)
            .expect("buffer lengths come from the plan");
        let nyq = n / 2;
        let order_amplitude = spec
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let once = k == 0 || (n.is_multiple_of(2) && k == nyq);
                c.norm() / n as f64 * if once { 1.0 } else { 2.0 }
            })
            .collect();
        let top = if orders.mesh_harmonics == 0 {
            usize::MAX
        } else {
            orders.mesh_harmonics
        };
        let mesh_orders: Vec<usize> = (1..)
            .map(|k| k * orders.mesh_bin.max(1))
            .take_while(|&o| o <= nyq)
            .take(top)
            .collect();
        let mut residual_spec = spec.clone();
        let zero = Complex64::new(0.0, 0.0);
        residual_spec[0] = zero;
        for c in residual_spec
            .iter_mut()
            .take(orders.shaft_harmonics.min(nyq) + 1)
            .skip(1)
        {
            *c = zero;
        }
        for &o in &mesh_orders {
            residual_spec[o] = zero;
        }
        let mut difference_spec = residual_spec.clone();
        for &o in &mesh_orders {
            for s in 1..=orders.sidebands {
                if o + s <= nyq {
                    difference_spec[o + s] = zero;
                }
                if s < o {
                    difference_spec[o - s] = zero;
                }
            }
        }
        let back = |mut spec: Vec<Complex64>| -> Vec<f64> {
            // The inverse of a real record: DC and Nyquist bins must be real.
            spec[0].im = 0.0;
            if n.is_multiple_of(2) {
                spec[nyq].im = 0.0;
            }
            let mut out = vec![0.0; n];
            inv.process(&mut spec, &mut out)
                .expect("buffer lengths come from the plan");
            out.iter_mut().for_each(|v| *v /= n as f64);
            out
        };
        let residual = back(residual_spec);
        let difference = back(difference_spec);
        let mean = tsa.iter().sum::<f64>() / n as f64;
        let regular = tsa
            .iter()
            .zip(&difference)
            .map(|(t, d)| t - mean - d)
            .collect();
        Self {
            tsa,
            residual,
            difference,
            regular,
            order_amplitude,
            mesh_orders,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// Each part keeps exactly the orders it should: mesh 10 (harmonics 10, 20), sidebands
    /// 9 and 11, shaft order 1, and a "fault" order 4.
    #[test]
    fn decomposition_keeps_the_right_orders() {
        let n = 64;
        let tone = |order: f64, amp: f64| -> Vec<f64> {
            (0..n)
                .map(|i| amp * (TAU * order * i as f64 / n as f64).cos())
                .collect()
        };
        let sum = |parts: &[Vec<f64>]| -> Vec<f64> {
            (0..n).map(|i| parts.iter().map(|p| p[i]).sum()).collect()
        };
        let (mesh, side, shaft, fault) = (
            sum(&[tone(10.0, 3.0), tone(20.0, 1.0)]),
            sum(&[tone(9.0, 0.5), tone(11.0, 0.5)]),
            tone(1.0, 2.0),
            tone(4.0, 0.25),
        );
        let tsa: Vec<f64> = sum(&[mesh.clone(), side.clone(), shaft, fault.clone()])
            .iter()
            .map(|v| v + 7.0)
            .collect();
        let parts = TsaParts::of(
            tsa,
            TsaOrders {
                mesh_bin: 10,
                mesh_harmonics: 0,
                shaft_harmonics: 1,
                sidebands: 1,
            },
        );
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
        assert!(close(&parts.difference, &fault));
        assert!(close(&parts.residual, &sum(&[side.clone(), fault])));
        assert!(close(&parts.regular, &sum(&[mesh, side, tone(1.0, 2.0)])));
        assert_eq!(parts.mesh_orders, vec![10, 20, 30]);
        assert!((parts.order_amplitude[10] - 3.0).abs() < 1e-12);
        assert!((parts.order_amplitude[0] - 7.0).abs() < 1e-12);
    }

    #[test]
    fn too_few_revolutions() {
        assert_eq!(
            average(&[0.0; 20], 8),
            Err(SignalError::Revolutions { got: 2, need: 3 })
        );
        assert_eq!(
            average(&[1.0, 3.0, 2.0, 4.0, 3.0, 5.0], 2).unwrap(),
            vec![2.0, 4.0]
        );
    }
}
