//! Soak: a 10-minute explorer session under Xvfb with *compare with healthy* on (two
//! simulations, the analysis thread, every plot live). Resident memory must not grow
//! (after 2 min and after 10 min within 5 %) and, after the first second, no frame's UI
//! code may take over 100 ms of wall time (a UI thread that blocks or stalls). The
//! interval between frames is reported, not asserted: under lavapipe it is the software
//! rasteriser's pace (about 200 ms at 1280×800 on 2 cores, docs/performance.md), not a hitch of
//! the explorer's. Ignored by `cargo test` (it takes 10 minutes);
//! `scripts/soak.sh` runs it. `GEARSCOPE_SOAK_S` shortens the session to try the test
//! itself (the memory samples then sit at 20 % and at the end of it).
#![cfg(feature = "gui")]

mod common;

use std::process::Command;
use std::time::{Duration, Instant};

use common::display::Display;
use common::stderr;

/// Resident set size of process `pid`, bytes (Linux `/proc/PID/status`, `VmRSS` in kB).
fn rss_bytes(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    let kb = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .expect("VmRSS in /proc/PID/status")
        .trim()
        .trim_end_matches("kB")
        .trim();
    kb.parse::<u64>().unwrap() * 1024
}

fn sleep_until(start: Instant, at_s: f64) {
    let left = at_s - start.elapsed().as_secs_f64();
    if left > 0.0 {
        std::thread::sleep(Duration::from_secs_f64(left));
    }
}

#[test]
#[ignore = "a 10-minute session: run scripts/soak.sh"]
fn ten_minutes_with_compare_healthy_keep_memory_and_frame_times() {
    let session_s: f64 = std::env::var("GEARSCOPE_SOAK_S")
        .ok()
        .map_or(600.0, |s| s.parse().expect("GEARSCOPE_SOAK_S: seconds"));
    let display = Display::get();
    let dir = tempfile::tempdir().unwrap();
    let stats = dir.path().join("stats.json");
    let xdg = dir.path().join("xdg");
    std::fs::create_dir(&xdg).unwrap();
    let exit_after = format!("{}", session_s + 5.0);
    let start = Instant::now();
    let child = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(["app", "--run", "--compare-healthy", "--size", "1280x800"])
        .args(["--exit-after", &exit_after])
        .arg("--stats-out")
        .arg(&stats)
        .env("DISPLAY", &display.name)
        .env("XDG_RUNTIME_DIR", &xdg)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // 2 min and 10 min into the default session (the ring buffers hold 10 s of history,
    // so both samples see them full).
    let (early_s, late_s) = (session_s * 0.2, session_s);
    sleep_until(start, early_s);
    let early = rss_bytes(child.id());
    sleep_until(start, late_s);
    let late = rss_bytes(child.id());
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status,
        stderr(&out)
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    let growth = late as f64 / early as f64 - 1.0;
    let worst_ms = s["ui_wall_ms_max_after_1s"].as_f64().unwrap();
    let interval_ms = s["frame_interval_ms_max_after_1s"].as_f64().unwrap();
    println!(
        "soak {session_s} s: RSS {:.1} MB at {early_s} s, {:.1} MB at {late_s} s ({:+.2} %); \
         {} frames, {:.1} fps mean, {:.1} fps p5, longest frame interval after 1 s {interval_ms:.1} ms; \
         UI per frame: longest {worst_ms:.1} ms wall after 1 s, CPU {:.2} ms mean, {:.2} ms max; \
         simulation {:.2}× real time, {:.1} s simulated; adapter {}, MSAA {}",
        early as f64 / 1e6,
        late as f64 / 1e6,
        growth * 100.0,
        s["frames"],
        s["fps_mean"].as_f64().unwrap(),
        s["fps_p5"].as_f64().unwrap(),
        s["ui_cpu_ms_per_frame"]["mean"].as_f64().unwrap(),
        s["ui_cpu_ms_per_frame"]["max"].as_f64().unwrap(),
        s["sim_speed_x_real_time_mean"].as_f64().unwrap(),
        s["simulated_s"].as_f64().unwrap(),
        s["adapter"]["name"],
        s["msaa_samples"],
    );
    // The bounds: memory flat to 5 % (a leak of one history's worth per minute
    // would exceed it), and no UI frame that stalls for 100 ms (10 frames/s).
    assert!(growth.abs() <= 0.05, "RSS {early} -> {late} bytes");
    assert!(worst_ms <= 100.0, "a UI frame of {worst_ms} ms");
}
