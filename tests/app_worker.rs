//! The explorer's simulation thread: it streams contiguous samples and poses, pauses,
//! resets to t = 0 with new settings, stops at its duration, and shuts down on drop.
#![cfg(feature = "gui")]

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use gearscope::app::settings::RunSetup;
use gearscope::app::worker::{Batch, Command, Halt, Worker};
use gearscope::dynamics::RunConfig;
use gearscope::gearset::GearSet;

const FS: f64 = 40_000.0;

fn setup(rpm: f64, duration_s: Option<f64>) -> RunSetup {
    RunSetup {
        gear_set: GearSet::load("yang2017").unwrap(),
        config: RunConfig::paper(rpm).with_breakage(0, 1, 1.0),
        with_healthy: true,
        duration_s,
        pose_every: 4,
    }
}

/// Batches until `done` says stop (or 20 s pass).
fn collect(w: &Worker, mut done: impl FnMut(&[Batch]) -> bool) -> Vec<Batch> {
    let start = Instant::now();
    let mut out = Vec::new();
    while !done(&out) {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "timed out after {} batches",
            out.len()
        );
        if let Some(b) = w.receive_timeout(Duration::from_millis(50)) {
            out.push(b);
        }
    }
    out
}

fn samples(b: &[Batch]) -> usize {
    b.iter().map(|b| b.samples.len()).sum()
}

#[test]
fn streams_pauses_resets_and_finishes() {
    let notified = Arc::new(AtomicUsize::new(0));
    let n = Arc::clone(&notified);
    let w = Worker::spawn(setup(237.0, None), move || {
        n.fetch_add(1, Ordering::Relaxed);
    })
    .unwrap();
    // Paused at start: the first batch carries the t = 0 pose and no samples.
    let first = collect(&w, |b| !b.is_empty());
    assert_eq!(first[0].samples.len(), 0);
    assert_eq!(first[0].poses[0].time_s, 0.0);
    assert_eq!(first[0].halt, Some(Halt::Paused));

    assert!(w.send(Command::Run));
    let run = collect(&w, |b| samples(b) >= 4000);
    let all: Vec<f64> = run
        .iter()
        .flat_map(|b| b.samples.iter().map(|s| s.time_s))
        .collect();
    // Contiguous at 1/fs from the first sample (t = 25 µs), to rounding.
    for (i, t) in all.iter().enumerate() {
        assert!((t - (i + 1) as f64 / FS).abs() < 1e-9, "sample {i} at {t}");
    }
    // The healthy twin: one sample per sample, same times.
    let healthy: usize = run.iter().map(|b| b.healthy.len()).sum();
    assert_eq!(healthy, all.len());
    // A pose every 4 samples.
    let poses: usize = run.iter().map(|b| b.poses.len()).sum();
    assert_eq!(poses, all.len() / 4);
    assert!(run.iter().any(|b| b.speed_x_real_time > 0.0));
    assert!(notified.load(Ordering::Relaxed) >= run.len());

    // Pause: a batch says so, then nothing more is simulated.
    assert!(w.send(Command::Pause));
    collect(&w, |b| {
        b.last().is_some_and(|b| b.halt == Some(Halt::Paused))
    });
    std::thread::sleep(Duration::from_millis(200));
    assert_eq!(samples(&w.receive()), 0, "samples after pause");

    // Reset with another speed: a new run id, paused at t = 0; then it runs from t = 0.
    assert!(w.send(Command::Reset {
        run: 1,
        setup: Box::new(setup(317.0, Some(0.01))),
    }));
    let reset = collect(&w, |b| !b.is_empty());
    assert_eq!(reset[0].run, 1);
    assert_eq!(reset[0].poses[0].time_s, 0.0);
    assert!(w.send(Command::Run));
    let finished = collect(&w, |b| {
        b.last().is_some_and(|b| b.halt == Some(Halt::Finished))
    });
    let times: Vec<f64> = finished
        .iter()
        .flat_map(|b| b.samples.iter().map(|s| s.time_s))
        .collect();
    // 0.01 s at 40 kHz = 400 samples, the first at 1/fs.
    assert_eq!(times.len(), 400);
    assert!((times[0] - 1.0 / FS).abs() < 1e-12 && (times[399] - 0.01).abs() < 1e-9);
    assert!(finished.iter().all(|b| b.run == 1));
    // Run after the end does nothing.
    assert!(w.send(Command::Run));
    std::thread::sleep(Duration::from_millis(100));
    assert_eq!(samples(&w.receive()), 0);
}

#[test]
fn drop_joins_a_running_thread_that_nobody_reads() {
    // The UI stops reading (its batch channel fills up) and then drops the handle: the
    // thread must still stop and be joined.
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let w = Worker::spawn(setup(237.0, None), || {}).unwrap();
        w.send(Command::Run);
        std::thread::sleep(Duration::from_millis(300));
        drop(w);
        tx.send(()).unwrap();
    });
    // Liveness, not speed: a drop that never returns is the failure.
    rx.recv_timeout(Duration::from_secs(10))
        .expect("drop did not return within 10 s");
}

/// `Command::Pace`: held to 0.25× real time, the thread simulates at most a quarter of
/// the wall time that passed, plus the 40 samples (1 ms simulated) it steps between two
/// looks at the pace, within 0.01 s (the stepper's speed does not enter: it stopped a
/// whole batch, 15 ms of stepping, past the limit before, 0.056 s simulated at 3.7× real
/// time); and it does go on (the pace sleeps, it does not stop).
#[test]
fn the_pace_holds_the_simulation_to_a_multiple_of_real_time() {
    let mut s = setup(237.0, None);
    s.with_healthy = false;
    let w = Worker::spawn(s, || {}).unwrap();
    assert!(w.send(Command::Pace(Some(0.25))));
    let start = Instant::now();
    assert!(w.send(Command::Run));
    let batches = collect(&w, |_| start.elapsed() >= Duration::from_secs(2));
    let wall_s = start.elapsed().as_secs_f64();
    let simulated_s = samples(&batches) as f64 / FS;
    println!("paced at 0.25×: {simulated_s:.3} s simulated in {wall_s:.3} s");
    assert!(
        simulated_s <= 0.25 * wall_s + 0.01,
        "{simulated_s} s simulated in {wall_s} s"
    );
    assert!(
        simulated_s > 0.05,
        "{simulated_s} s simulated in {wall_s} s"
    );
}

/// A gear set with a pin error: the thread reports the planets' load shares from 1 s on,
/// the same numbers `LoadShareMeter` gives on the run's own mesh forces (so the explorer's
/// row says what `simulate` says); a preset's `snr_db` is measured on the thread before
/// the run.
#[test]
fn realistic_runs_report_load_shares_and_measure_an_snr() {
    let mut gs = GearSet::load("yang2017").unwrap();
    gearscope::gearset::errors::add_specs(&mut gs, &["pin@planet1,tangential_um=2".into()])
        .unwrap();
    gs.daq.snr_db = Some(20.0);
    let run = RunSetup {
        gear_set: gs,
        config: RunConfig::paper(237.0),
        with_healthy: false,
        duration_s: Some(1.1),
        pose_every: 400,
    };
    let w = Worker::spawn(run, || {}).unwrap();
    assert!(w.send(Command::Run));
    let batches = collect(&w, |b| b.iter().any(|x| x.halt == Some(Halt::Finished)));
    let before: Vec<_> = batches
        .iter()
        .filter(|b| b.samples.last().is_some_and(|s| s.time_s < 1.0))
        .collect();
    assert!(before.iter().all(|b| b.load_share.is_none()));
    let last = batches
        .iter()
        .rev()
        .find_map(|b| b.load_share.clone())
        .unwrap();
    // 2 µm of pin error on yang2017 (linear law): planet 1 carries more, the shares sum to
    // N (to rounding: they are N F_n / ΣF).
    assert!(last.load_share[0] > 1.05, "{:?}", last.load_share);
    let sum: f64 = last.load_share.iter().sum();
    assert!((sum - 3.0).abs() < 1e-9, "{sum}");
    // The noise is in: against the same run without it, over 1-1.1 s, the difference's
    // RMS is 0.1 of the signal's (20 dB; the level was measured over 1-2 s, whose RMS
    // differs from this window's by a few %, and 4 400 noise samples scatter by 1 %: 10 %).
    let mut clean_gs = GearSet::load("yang2017").unwrap();
    gearscope::gearset::errors::add_specs(&mut clean_gs, &["pin@planet1,tangential_um=2".into()])
        .unwrap();
    let mut sim = gearscope::dynamics::Simulation::new(&clean_gs, &RunConfig::paper(237.0));
    let (mut signal, mut noise) = (0.0, 0.0);
    for s in batches.iter().flat_map(|b| &b.samples) {
        let c = sim.next_sample().unwrap();
        assert_eq!(c.time_s, s.time_s);
        if s.time_s > 1.0 {
            signal += c.signal_m_per_s2 * c.signal_m_per_s2;
            noise += (s.signal_m_per_s2 - c.signal_m_per_s2).powi(2);
        }
    }
    let ratio = (noise / signal).sqrt();
    assert!((ratio - 0.1).abs() < 0.01, "{ratio}");
}
