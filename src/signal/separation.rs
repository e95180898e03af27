//! Planet separation (issue 13, item 4): McFadden's windowed averages, one tooth-mesh
//! signal per planet (P. D. McFadden, "Window functions for the calculation of the time
//! domain averages of the vibration of the individual planet gears and sun gear in an
//! epicyclic gearbox", J. Vib. Acoust. 116, 1994; McFadden & Howard 1990).
//!
//! The input is sampled at `m` samples per mesh period in the mesh angle u = mesh order ×
//! carrier angle (revolutions). A planet's tooth in ring mesh advances one tooth per mesh
//! period, so after z_p mesh periods the same tooth meshes again: planet p's average is
//! a record of L = z_p m samples, sample b the weighted mean of every input sample j with
//! j mod L = b, weighted by the window w(d) of that planet's angular distance d from the
//! sensor (d = ψ_p + 2π θ_j − sensor angle, wrapped to (−π, π]): only while the planet
//! passes the sensor does its mesh dominate what the sensor hears. Position b/m of the
//! record is the planet tooth that was in ring mesh at carrier angle 0, plus b/m teeth.

use serde::Serialize;

use super::SignalError;
use super::orders::AngleSignal;

/// Shape of the separation window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SeparationWindow {
    /// cos²(π d / W) for |d| < W/2 (McFadden's choice).
    #[default]
    Hann,
    /// Tukey with α = 0.5: flat over the middle half of W, cosine tapers outside.
    Tukey,
}

impl SeparationWindow {
    /// Weight at distance `d_rad` from the sensor for full width `width_rad`.
    pub fn weight(self, d_rad: f64, width_rad: f64) -> f64 {
        let x = d_rad.abs() / width_rad; // 0 at the centre, 0.5 at the edge
        if x >= 0.5 {
            return 0.0;
        }
        match self {
            Self::Hann => (std::f64::consts::PI * x).cos().powi(2),
            Self::Tukey => {
                // α = 0.5: flat for x ≤ 0.25, cos² taper to 0 at x = 0.5.
                if x <= 0.25 {
                    1.0
                } else {
                    (std::f64::consts::TAU * (x - 0.25)).cos().powi(2)
                }
            }
        }
    }
}

/// Settings of [`separate`] (the samples per mesh period of its input grid are given
/// with the input).
#[derive(Debug, Clone, PartialEq)]
pub struct SeparationOptions {
    /// ψ_p, rad (the gear set's planet angles).
    pub planet_angles_rad: Vec<f64>,
    /// Teeth of a planet (the planet's mesh order z_p).
    pub planet_teeth: u32,
    /// Angle of the housing sensor, rad (the frame of the planet angles).
    pub sensor_angle_rad: f64,
    /// The shape of each planet's window around the sensor.
    pub window: SeparationWindow,
    /// Full window width W, rad (default 2π/N).
    pub width_rad: f64,
    /// Mesh periods per carrier revolution (z_r, or a simulation's own rate).
    pub mesh_order: f64,
}

impl SeparationOptions {
    /// McFadden's default for `gs`: a Hann window 2π/N wide around the preset's sensor
    /// angle (`[sensor] angle_deg`), planets at their angles ψ_p, `mesh_order` mesh
    /// periods per carrier revolution.
    pub fn of_gear_set(gs: &crate::gearset::GearSet, mesh_order: f64) -> Self {
        Self {
            planet_angles_rad: gs.planet_angles_rad.clone(),
            planet_teeth: gs.teeth.planet,
            sensor_angle_rad: gs.sensor.angle_rad,
            window: SeparationWindow::Hann,
            width_rad: std::f64::consts::TAU / gs.planet_count() as f64,
            mesh_order,
        }
    }
}

/// One planet's averaged tooth-mesh signal.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanetAverage {
    /// 1-based planet number.
    pub planet: usize,
    /// z_p × samples_per_mesh samples.
    pub average: Vec<f64>,
    /// Times the planet passed the sensor (window openings seen whole or in part).
    pub passes: usize,
}

/// Windowed per-planet averages of `x` (sampled on the mesh grid at `samples_per_mesh`
/// samples per mesh period, see the module docs). Errors when some position of a
/// planet's record never came under its window (too few revolutions, or a window too
/// narrow).
pub fn separate(
    x: &AngleSignal,
    s: &SeparationOptions,
    samples_per_mesh: usize,
) -> Result<Vec<PlanetAverage>, SignalError> {
    let len = s.planet_teeth as usize * samples_per_mesh;
    let spr = s.mesh_order * samples_per_mesh as f64;
    let mut out = Vec::with_capacity(s.planet_angles_rad.len());
    for (p, &psi) in s.planet_angles_rad.iter().enumerate() {
        let mut sum = vec![0.0; len];
        let mut weight = vec![0.0; len];
        let mut passes = 0;
        let mut inside = false;
        for (j, &v) in x.samples.iter().enumerate() {
            let idx = x.first_index + j as i64;
            let theta = idx as f64 / spr;
            let turns = (psi - s.sensor_angle_rad) / std::f64::consts::TAU + theta;
            let d = (turns - turns.round()) * std::f64::consts::TAU;
            let w = s.window.weight(d, s.width_rad);
            if w > 0.0 && !inside {
                passes += 1;
            }
            inside = w > 0.0;
            let b = idx.rem_euclid(len as i64) as usize;
            sum[b] += w * v;
            weight[b] += w;
        }
        let mean_weight = weight.iter().sum::<f64>() / len as f64;
        let thin = weight
            .iter()
            .filter(|&&w| w <= 0.05 * mean_weight || w.is_nan())
            .count();
        if thin > 0 {
            return Err(SignalError::Separation {
                planet: p + 1,
                uncovered: thin,
                len,
            });
        }
        out.push(PlanetAverage {
            planet: p + 1,
            average: sum.iter().zip(&weight).map(|(s, w)| s / w).collect(),
            passes,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows() {
        let w = std::f64::consts::PI;
        for shape in [SeparationWindow::Hann, SeparationWindow::Tukey] {
            assert_eq!(shape.weight(0.0, w), 1.0);
            assert_eq!(shape.weight(0.5 * w, w), 0.0);
            assert!(shape.weight(0.3 * w, w) < 1.0);
        }
        assert_eq!(SeparationWindow::Tukey.weight(0.2 * w, w), 1.0);
    }

    /// A tone that only planet 2's window hears, at a fixed tooth of the record, lands in
    /// planet 2's average at full amplitude and nowhere else above the window's leak.
    #[test]
    fn each_planet_gets_its_own_signal() {
        let (zp, m, mesh) = (5_u32, 4_usize, 13.0);
        let s = SeparationOptions {
            planet_angles_rad: (0..3)
                .map(|p| p as f64 * std::f64::consts::TAU / 3.0)
                .collect(),
            planet_teeth: zp,
            sensor_angle_rad: 0.0,
            window: SeparationWindow::Hann,
            width_rad: std::f64::consts::TAU / 3.0,
            mesh_order: mesh,
        };
        let spr = mesh * m as f64;
        let len = zp as usize * m;
        let n = (spr * 40.0) as usize;
        // An impulse at record position 7 whenever planet 2 (ψ = 120°) is within 30° of
        // the sensor.
        let samples: Vec<f64> = (0..n)
            .map(|j| {
                let th = j as f64 / spr;
                let turns = 1.0 / 3.0 + th;
                let d = (turns - turns.round()).abs() * 360.0;
                if j % len == 7 && d < 30.0 { 1.0 } else { 0.0 }
            })
            .collect();
        let x = AngleSignal {
            samples,
            samples_per_rev: spr,
            first_index: 0,
        };
        let avg = separate(&x, &s, m).unwrap();
        assert_eq!(avg.len(), 3);
        let peak = |p: usize| avg[p].average.iter().cloned().fold(0.0, f64::max);
        assert!(peak(1) > 0.5, "planet 2 {}", peak(1));
        assert!(peak(0) < 0.05 && peak(2) < 0.05, "{} {}", peak(0), peak(2));
        assert_eq!(avg[1].passes, 40);
    }
}
