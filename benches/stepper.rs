//! Newmark steps per second of the 18-DOF yang2017 model with time-varying mesh stiffness,
//! a broken tooth and Rayleigh damping (`cargo bench --bench stepper`).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gearscope::dynamics::{RunConfig, Simulation};
use gearscope::gearset::GearSet;
use gearscope::mesh::Breakage;

fn steps(c: &mut Criterion) {
    let gs = GearSet::load("yang2017").unwrap();
    let mut config = RunConfig::paper(237.0);
    config.breakage = Some(Breakage {
        planet: 0,
        tooth: 1,
        size: 1.0,
    });
    let mut sim = Simulation::new(&gs, &config);
    // Past the start-up, so the load and the mesh impulses are on.
    for _ in 0..8_000 {
        sim.next_sample().unwrap();
    }
    const STEPS: u64 = 100_000;
    let mut group = c.benchmark_group("newmark");
    group.throughput(Throughput::Elements(STEPS));
    group.bench_function("yang2017_18dof_steps", |b| {
        b.iter(|| {
            for _ in 0..STEPS {
                sim.step().unwrap();
            }
        })
    });
    group.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
