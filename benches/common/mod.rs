//! The step benchmarks' cases, shared by `stepper` (criterion, one case at a time) and
//! `variants` (every case interleaved, against the paper's p = 1 case).

use gearscope::dynamics::{RunConfig, Simulation};
use gearscope::gearset::{ContactModel, GearSet};
use gearscope::mesh::Fault;
use std::time::{Duration, Instant};

/// The paper's speed, rpm.
pub const RPM: f64 = 237.0;

/// The paper's run length, s: the step benchmarks time steps of runs no longer than this
/// ([`Run`]).
pub const RUN_S: f64 = 5.0;

/// A case's run, started again from its warmed state before it would pass [`RUN_S`]. A
/// benchmark that stepped one run for as long as it measures (criterion: 5 s of this
/// machine's time, ≈ 25 s of the run's) timed states no run of the paper's length
/// reaches, and `separation` at p = 1 rattles until its carrier runs away: NaN from
/// t = 6.19 s (docs/performance.md), whose steps (the mesh-by-mesh stiffness path, the
/// rotation's exact `sin_cos`) were what criterion measured for that case.
pub struct Run {
    make: Box<dyn Fn() -> Simulation>,
    sim: Simulation,
    dt_s: f64,
}

impl Run {
    /// The run of the case `make` builds (warmed up, see [`warmed`]).
    pub fn new(make: impl Fn() -> Simulation + 'static) -> Self {
        Self {
            sim: make(),
            make: Box::new(make),
            dt_s: RunConfig::paper(RPM).dt_s,
        }
    }

    /// The time `steps` steps take; the run is started again first (not timed) where
    /// they would take it past [`RUN_S`]. Panics where the run's state is no longer
    /// finite after them (`step` does not check it; a time of NaN steps is no measure of
    /// the case).
    pub fn time_steps(&mut self, steps: u64) -> Duration {
        if self.sim.time_s() + steps as f64 * self.dt_s > RUN_S {
            self.sim = (self.make)();
        }
        let start = Instant::now();
        for _ in 0..steps {
            self.sim.step().unwrap();
        }
        let elapsed = start.elapsed();
        let state = self.sim.state();
        assert!(
            state.displacement.iter().all(|q| q.is_finite()),
            "the run diverged by t = {} s: its steps' time would be NaN arithmetic's",
            state.time_s
        );
        elapsed
    }
}

/// A run of `gs` past its start-up (0.2 s: the load and the mesh impulses are on).
pub fn warmed(gs: &GearSet, config: &RunConfig) -> Simulation {
    let mut sim = Simulation::new(gs, config);
    sim.judge_from(0.2);
    for _ in 0..8_000 {
        sim.next_sample().unwrap();
    }
    sim
}

/// yang2017 at 237 rpm with planet 1's tooth 1 broken by `p` (0: healthy) under the
/// contact law `contact` (50 µm backlash on both meshes), warmed up.
pub fn paper(contact: ContactModel, p: f64) -> Simulation {
    let mut config = RunConfig::paper(RPM);
    config.faults = vec![Fault::planet_break(0, 1, p)];
    let mut gs = GearSet::load("yang2017").unwrap();
    gs.mesh.contact.model = contact;
    gs.mesh.contact.sun_backlash_m = 50e-6;
    gs.mesh.contact.ring_backlash_m = 50e-6;
    warmed(&gs, &config)
}

/// `energy-demo` (the energy method's stiffness tables) and its two faults: a crack on
/// planet 1's tooth 1 and a spall on the sun's tooth 3.
pub fn energy_demo() -> (GearSet, [Fault; 2]) {
    let gs = GearSet::load("energy-demo").unwrap();
    let two = [
        Fault::parse("crack@planet1#1,depth=0.5").unwrap(),
        Fault::parse("spall@sun#3,start=0.3,length=0.3,width=0.5").unwrap(),
    ];
    (gs, two)
}

/// `energy-demo` at 237 rpm with `faults`, warmed up.
pub fn energy(faults: &[Fault]) -> Simulation {
    let (gs, _) = energy_demo();
    let mut config = RunConfig::paper(RPM);
    config.faults = faults.to_vec();
    warmed(&gs, &config)
}
