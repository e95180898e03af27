//! Newmark steps per second of the 18-DOF yang2017 model with time-varying mesh stiffness,
//! a broken tooth and Rayleigh damping (`cargo bench --bench stepper`): the paper's linear
//! contact, and the `separation` and `backlash` contact laws (issue 11; the validity
//! monitor runs in every case, as in every run); the energy-method stiffness of
//! `energy-demo` with two faults (issue 10); the sensors and sampling of issue 12; and how
//! long a preset's stiffness tables take.

mod common;

use common::{RPM, Run, warmed};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gearscope::dynamics::RunConfig;
use gearscope::gearset::{ContactModel, GearSet, MeshForce, Sampling, SensorModel};
use gearscope::mesh::{Fault, MeshModel};

fn steps(c: &mut Criterion) {
    let mut config = RunConfig::paper(RPM);
    const STEPS: u64 = 100_000;
    let mut group = c.benchmark_group("newmark");
    group.throughput(Throughput::Elements(STEPS));
    // The p = 1 runs of `separation` and `backlash` rattle (contact flips in many steps,
    // each a second solve): their worst case; `separation_healthy` keeps contact. Each
    // case's steps are timed within runs of the paper's 5 s (`common::Run`).
    for (name, contact, p) in [
        ("yang2017_18dof_steps", ContactModel::Linear, 1.0),
        (
            "yang2017_18dof_steps_separation",
            ContactModel::Separation,
            1.0,
        ),
        ("yang2017_18dof_steps_backlash", ContactModel::Backlash, 1.0),
        (
            "yang2017_18dof_steps_separation_healthy",
            ContactModel::Separation,
            0.0,
        ),
    ] {
        let mut run = Run::new(move || common::paper(contact, p));
        group.bench_function(name, |b| {
            b.iter_custom(|iters| (0..iters).map(|_| run.time_steps(STEPS)).sum())
        });
        if contact == ContactModel::Linear {
            // Whole samples: the sensor and the validity monitor on top of 25 steps each.
            let mut sim = common::paper(contact, p);
            group.bench_function("yang2017_18dof_steps_via_samples", |b| {
                b.iter(|| {
                    for _ in 0..STEPS / 25 {
                        sim.next_sample().unwrap();
                    }
                })
            });
        }
    }
    // The sensors of issue 12, in whole samples as above: the transfer path (point
    // sampling: evaluated once per sample), the anti-alias filter on the ring sensor
    // (every step), the transfer path filtered (its forces every step, from the step's
    // solve; the ring sensor is filtered too, for the validity verdict), the same with
    // the forces' elastic parts (a dot product per mesh and step more) and both sensors
    // filtered.
    config.faults = vec![Fault::planet_break(0, 1, 1.0)];
    let (total, elastic) = (MeshForce::Total, MeshForce::Elastic);
    for (name, sensor, sampling, force) in [
        (
            "yang2017_18dof_steps_via_samples_transfer_path",
            SensorModel::TransferPath,
            Sampling::Point,
            total,
        ),
        (
            "yang2017_18dof_steps_via_samples_antialiased",
            SensorModel::Paper,
            Sampling::Antialiased,
            total,
        ),
        (
            "yang2017_18dof_steps_via_samples_transfer_path_antialiased",
            SensorModel::TransferPath,
            Sampling::Antialiased,
            total,
        ),
        (
            "yang2017_18dof_steps_via_samples_transfer_path_antialiased_elastic",
            SensorModel::TransferPath,
            Sampling::Antialiased,
            elastic,
        ),
        (
            "yang2017_18dof_steps_via_samples_both_antialiased",
            SensorModel::Both,
            Sampling::Antialiased,
            total,
        ),
    ] {
        let mut gs = GearSet::load("yang2017").unwrap();
        gs.sensor.model = sensor;
        gs.sensor.sampling = sampling;
        gs.sensor.mesh_force = force;
        let mut sim = warmed(&gs, &config);
        group.bench_function(name, |b| {
            b.iter(|| {
                for _ in 0..STEPS / 25 {
                    sim.next_sample().unwrap();
                }
            })
        });
    }
    // The energy model with a crack and a spall: table lookups instead of the parabola.
    let (gs, two) = common::energy_demo();
    let mut run = Run::new(move || common::energy(&two));
    group.bench_function("energy_demo_18dof_steps_two_faults", |b| {
        b.iter_custom(|iters| (0..iters).map(|_| run.time_steps(STEPS)).sum())
    });
    group.finish();
    // Building the energy tables of a preset: healthy pairs of both meshes and one table
    // per faulted tooth and mesh.
    let mut tables = c.benchmark_group("mesh_tables");
    tables.bench_function("energy_demo_two_faults", |b| {
        b.iter(|| MeshModel::new(&gs, &two).unwrap())
    });
    tables.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
