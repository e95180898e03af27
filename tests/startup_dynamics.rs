//! Paper validation of the dynamic run: start-up (Eqs. 15–17), Table 3's speed slip, and
//! convergence in the time step (readings §14.5, §14.7).

use gearscope::dynamics::{RunConfig, Simulation};
use gearscope::gearset::GearSet;
use gearscope::mesh::Fault;

/// Runs `samples` samples and returns (time, signal, carrier rpm) triples.
fn run(gs: &GearSet, config: &RunConfig, samples: usize) -> (Simulation, Vec<(f64, f64, f64)>) {
    let mut sim = Simulation::new(gs, config);
    let out = (0..samples)
        .map(|_| {
            let s = sim.next_sample().unwrap();
            (s.time_s, s.signal_m_per_s2, s.carrier_speed_rpm)
        })
        .collect();
    (sim, out)
}

/// t₀ = 0.1312 s (the α drag lengthens πJ/3 = 0.1301 s), and the mean carrier speed over
/// 1–5 s is 0.99214 × the set speed (Table 3's 0.992). Tolerances: the reference values'
/// last digit (5e-5 s, 1e-5).
#[test]
fn startup_time_and_mean_speed_at_237_rpm() {
    let gs = GearSet::load("yang2017").unwrap();
    let (sim, out) = run(&gs, &RunConfig::paper(237.0), 200_000);
    let t0 = sim.state().load_on_since_s.expect("the load comes on");
    assert!((t0 - 0.1312).abs() < 5e-5, "t0 = {t0}");
    let after: Vec<f64> = out.iter().filter(|s| s.0 > 1.0).map(|s| s.2).collect();
    let mean = after.iter().sum::<f64>() / after.len() as f64 / 237.0;
    assert!((mean - 0.99214).abs() < 1e-5, "mean speed ratio {mean}");
}

/// With the printed α = 0.01256 the slip is ~0.08 % (readings §8: 0.9992).
#[test]
fn printed_alpha_gives_small_slip() {
    let gs = GearSet::load("yang2017").unwrap();
    let mut printed = gs.clone();
    printed.damping.alpha_per_s = 0.01256;
    let (_, out) = run(&printed, &RunConfig::paper(117.0), 120_000);
    let after: Vec<f64> = out.iter().filter(|s| s.0 > 1.5).map(|s| s.2).collect();
    let mean = after.iter().sum::<f64>() / after.len() as f64 / 117.0;
    // The 3-s run is still settling toward 0.9992 (the drag time constant is long).
    assert!(mean > 0.998 && mean < 1.002, "{mean}");
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Halving dt (1 µs → 0.5 µs) changes the RMS of the sensor signal by < 1 % (§14.7),
/// on a short run with a broken tooth (0.4 s, analysed after the load is on).
#[test]
fn dt_halving_changes_rms_by_less_than_one_percent() {
    let gs = GearSet::load("yang2017").unwrap();
    let mut c = RunConfig::paper(237.0);
    c.faults = vec![Fault::planet_break(0, 1, 1.0)];
    let sig = |config: &RunConfig| -> Vec<f64> {
        let (_, out) = run(&gs, config, 16_000);
        out.iter().filter(|s| s.0 > 0.2).map(|s| s.1).collect()
    };
    let coarse = rms(&sig(&c));
    c.dt_s = 0.5e-6;
    let fine = rms(&sig(&c));
    let change = (coarse - fine).abs() / fine;
    assert!(change < 0.01, "RMS {coarse} vs {fine}: {change}");
    assert!(
        coarse > 1.0,
        "a broken tooth shakes the ring: RMS {coarse} m/s²"
    );
}

/// The drive torque alone accelerates the rigid train: before t₀ the carrier speed grows
/// as T₁ t / J_lss (Eq. 17's reasoning), within 1 % (the α drag).
#[test]
fn speed_grows_linearly_before_the_load() {
    let gs = GearSet::load("yang2017").unwrap();
    let (_, out) = run(&gs, &RunConfig::paper(77.0), 2_000);
    let (t, _, rpm) = out[1_999];
    let j = 0.12422;
    let want = 7.7 * t / j * 60.0 / std::f64::consts::TAU;
    assert!((rpm - want).abs() < 0.01 * want, "{rpm} vs {want}");
}

/// Every planet count has its own fixed-size kernel: each accelerates the rigid train as
/// T₁ t / J_lss (J from its own mass matrix) before t₀, within 1 % (the α drag).
#[test]
fn every_planet_count_runs() {
    for n in [4, 7, 12] {
        let text = gearscope::gearset::BUILTIN[0]
            .1
            .replace("count = 3", &format!("count = {n}"));
        let gs = GearSet::from_toml(&text, "test").unwrap();
        let j = gearscope::dynamics::Model::new(&gs, gs.mass_matrix).rigid_inertia_kg_m2(&gs);
        let (_, out) = run(&gs, &RunConfig::paper(77.0), 2_000);
        let (t, _, rpm) = out[1_999];
        let want = 7.7 * t / j * 60.0 / std::f64::consts::TAU;
        assert!((rpm - want).abs() < 0.01 * want, "N = {n}: {rpm} vs {want}");
    }
}
