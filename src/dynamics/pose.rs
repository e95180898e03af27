//! The bodies' poses for animation (recorder and explorer): absolute positions and angles
//! of carrier, ring, sun and planets, fixed axes, from a simulation's state.

use std::f64::consts::TAU;

use super::model;
use super::stepper::Simulation;
use crate::gearset::GearSet;

/// The bodies' poses for one animation frame, fixed axes (m, rad).
#[derive(Debug, Clone)]
pub struct Pose {
    /// Simulated time, s.
    pub time_s: f64,
    /// Carrier x, y (m) and angle (rad).
    pub carrier: [f64; 3],
    /// Ring x, y (m) and angle (rad).
    pub ring: [f64; 3],
    /// Sun x, y (m) and angle (rad).
    pub sun: [f64; 3],
    /// Planet centre and absolute spin angle.
    pub planets: Vec<[f64; 3]>,
    /// Absolute planet spin speeds, rpm.
    pub planet_rpm: Vec<f64>,
    /// Pairs in contact per mesh (sun meshes first).
    pub pairs: Vec<u8>,
}

impl Pose {
    /// The pose of a simulation's current state.
    pub fn of(sim: &Simulation, gs: &GearSet) -> Self {
        let q = sim.state().displacement;
        let v = sim.state().velocity;
        let th_c = q[model::CARRIER + 2];
        let rpm = 60.0 / TAU;
        let planets = gs
            .planet_angles_rad
            .iter()
            .enumerate()
            .map(|(p, &psi)| {
                let b = model::planet(p);
                let a = psi + th_c;
                let (s, c) = a.sin_cos();
                let (zeta, eta) = (q[b], q[b + 1]);
                let r = gs.carrier_radius_m;
                [
                    r * c + zeta * c - eta * s,
                    r * s + zeta * s + eta * c,
                    th_c + q[b + 2],
                ]
            })
            .collect();
        Self {
            time_s: sim.time_s(),
            carrier: [q[0], q[1], th_c],
            ring: [q[3], q[4], q[5]],
            sun: [q[6], q[7], q[8]],
            planets,
            planet_rpm: (0..gs.planet_count())
                .map(|p| (v[model::CARRIER + 2] + v[model::planet(p) + 2]) * rpm)
                .collect(),
            pairs: sim
                .mesh_states()
                .iter()
                .map(|m| m.pairs_in_contact)
                .collect(),
        }
    }
}
