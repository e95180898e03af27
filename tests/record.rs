//! `gearscope record`: the `.rrd` file is read back with Rerun's own query engine and
//! checked against the simulation's own output.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use common::{gearscope, stderr};
use rerun::dataframe::{
    ChunkStoreConfig, EntityPathFilter, QueryEngine, QueryExpression, StorageEngine, TimelineName,
    ViewContentsSelector,
};
use rerun::external::arrow::array::{Array, AsArray};
use rerun::external::arrow::datatypes::{DataType, Float64Type};

type Engine = QueryEngine<StorageEngine>;

fn engine(path: &Path) -> Engine {
    let engines =
        QueryEngine::from_rrd_filepath(&ChunkStoreConfig::DEFAULT, path).expect("a readable .rrd");
    engines
        .into_iter()
        .find(|(id, _)| id.is_recording())
        .expect("one recording")
        .1
}

fn entities(e: &Engine) -> Vec<String> {
    e.iter_entity_paths_sorted(&EntityPathFilter::parse_strict("/**").unwrap())
        .map(|p| p.to_string())
        .collect()
}

/// (sim_time in s, scalar) rows of a Scalars entity.
fn series(e: &Engine, entity: &str) -> Vec<(f64, f64)> {
    let mut contents = BTreeMap::new();
    contents.insert(rerun::EntityPath::from(entity), None);
    let query = QueryExpression {
        filtered_index: Some(TimelineName::try_new("sim_time").unwrap()),
        view_contents: Some(ViewContentsSelector(contents)),
        ..Default::default()
    };
    let mut out = Vec::new();
    for batch in e.query(query).into_batch_iter() {
        let schema = batch.schema();
        let t = schema
            .fields()
            .iter()
            .position(|f| f.name() == "sim_time")
            .expect("sim_time column");
        let v = schema
            .fields()
            .iter()
            .position(|f| {
                f.name().contains("scalars") && matches!(f.data_type(), DataType::List(_))
            })
            .unwrap_or_else(|| {
                panic!(
                    "no scalars column in {:?}",
                    schema.fields().iter().map(|f| f.name()).collect::<Vec<_>>()
                )
            });
        let times = batch
            .column(t)
            .as_primitive::<rerun::external::arrow::datatypes::DurationNanosecondType>();
        let values = batch.column(v).as_list::<i32>();
        for row in 0..batch.num_rows() {
            if values.is_null(row) {
                continue;
            }
            let cell = values.value(row);
            let cell = cell.as_primitive::<Float64Type>();
            for i in 0..cell.len() {
                out.push((times.value(row) as f64 * 1e-9, cell.value(i)));
            }
        }
    }
    out
}

/// A 0.2-s record read back: entity paths, one signal sample per 25 µs, and the values
/// equal to `simulate`'s CSV (both are the same f64 stream; the CSV prints 17 digits).
#[test]
fn recording_reads_back_and_matches_simulate() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("run.rrd");
    let csv = dir.path().join("run.csv");
    let common = [
        "--speed",
        "237",
        "--breakage",
        "1",
        "--duration",
        "0.2",
        "--analyze-from",
        "0.1",
    ];
    let mut args = vec!["record"];
    args.extend_from_slice(&common);
    args.extend_from_slice(&["--out", rrd.to_str().unwrap()]);
    let o = gearscope(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = gearscope(&[
        "simulate",
        "--speed",
        "237",
        "--breakage",
        "1",
        "--duration",
        "0.2",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));

    let e = engine(&rrd);
    let names = entities(&e);
    for want in [
        "/signal/ring_accel",
        "/mesh/sun_planet_1/stiffness",
        "/mesh/ring_planet_3/stiffness",
        "/mesh/sun_planet_2/pairs_in_contact",
        "/speed/carrier_rpm",
        "/speed/sun_rpm",
        "/speed/planet_1_rpm",
        "/gearbox/ring",
        "/gearbox/sun",
        "/gearbox/carrier",
        "/gearbox/planet_1",
        "/gearbox/planet_1/fault_1",
        "/gearbox/contacts",
        "/analysis/spectrum",
        "/analysis/envelope_spectrum",
        "/analysis/envelope_cursors",
        "/analysis/peaks",
        "/run/parameters",
        "/run/status",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} not in {names:?}");
    }
    let signal = series(&e, "/signal/ring_accel");
    assert_eq!(signal.len(), 8000, "0.2 s at 40 kHz");
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<(f64, f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<f64> = l.split(',').take(4).map(|x| x.parse().unwrap()).collect();
            (c[0], c[1], c[3])
        })
        .collect();
    for i in [0, 1, 999, 4321, 7999] {
        let (t, v) = signal[i];
        // Times: the timeline stores whole nanoseconds.
        assert!(
            (t - rows[i].0).abs() < 1e-9,
            "time {i}: {t} vs {}",
            rows[i].0
        );
        assert_eq!(v, rows[i].1, "sample {i}");
    }
    let k = series(&e, "/mesh/sun_planet_1/stiffness");
    assert_eq!(k.len(), 8000);
    // The CSV prints stiffness with 7 significant digits.
    assert!((k[4321].1 - rows[4321].2).abs() <= 1e-6 * rows[4321].2.max(1.0));
    // 500 Hz animation: one pairs-in-contact value per frame, 1 or 2 pairs (e = 1.24).
    let pairs = series(&e, "/mesh/sun_planet_2/pairs_in_contact");
    assert_eq!(pairs.len(), 100);
    assert!(pairs.iter().all(|p| p.1 == 1.0 || p.1 == 2.0));
}

/// A run stopped by Ctrl-C leaves a complete, readable file whose status says so.
#[test]
fn faults_on_every_gear_are_drawn_and_listed() {
    // energy-demo, stiffness only (rigid kinematics): a crack on planet 2, a spall on the
    // sun and a break on the ring each get an entity on their gear, and run/parameters
    // lists them with the stiffness model.
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("faults.rrd");
    let o = gearscope(&[
        "record",
        "--preset",
        "energy-demo",
        "--speed",
        "237",
        "--duration",
        "0.05",
        "--stiffness-only",
        "--fault",
        "crack@planet2#3,depth=0.5",
        "--fault",
        "spall@sun#2,start=0.2,length=0.3,width=0.5",
        "--fault",
        "break@ring#7,size=1",
        "--out",
        rrd.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let names = entities(&engine(&rrd));
    for want in [
        "/gearbox/planet_2/fault_1",
        "/gearbox/sun/fault_2",
        "/gearbox/ring/fault_3",
    ] {
        assert!(
            names.iter().any(|n| n == want),
            "{want} missing from {names:?}"
        );
    }
}

#[test]
fn interrupted_recording_is_valid() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("long.rrd");
    let o = common::interrupt_after(
        &[
            "record",
            "--speed",
            "237",
            "--duration",
            "120",
            "--out",
            rrd.to_str().unwrap(),
        ],
        2000,
    );
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    let e = engine(&rrd);
    assert!(
        series(&e, "/signal/ring_accel").len() > 4000,
        "samples before the signal are in the file"
    );
    assert!(entities(&e).iter().any(|n| n == "/run/status"));
}

#[test]
fn bad_outputs_are_errors_not_panics() {
    let run = |extra: &[&str]| {
        let mut a = vec![
            "record",
            "--speed",
            "237",
            "--duration",
            "0.01",
            "--analyze-from",
            "0",
        ];
        a.extend_from_slice(extra);
        gearscope(&a)
    };
    for (extra, code, needle) in [
        (vec!["--out", "/tmp/x.txt"], 2, ".rrd"),
        (vec!["--out", "/no/such/dir/x.rrd"], 2, "/no/such/dir"),
        (vec![], 2, "--out"),
        (vec!["--connect", "not a url"], 2, "--connect"),
    ] {
        let o = run(&extra);
        assert_eq!(o.status.code(), Some(code), "{extra:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{extra:?}: {}", stderr(&o));
    }
    // A path that exists but cannot be created as a file (a folder): exit 1 with a message.
    let dir = tempfile::tempdir().unwrap();
    let clash = dir.path().join("taken.rrd");
    std::fs::create_dir(&clash).unwrap();
    let o = run(&["--out", clash.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("taken.rrd") && !stderr(&o).contains("panicked"),
        "{}",
        stderr(&o)
    );
}

/// Both sensors, antialiased: `signal/transfer_path` beside `signal/ring_accel`, and the
/// STFT of the analysed window as `analysis/spectrogram` with its axes.
#[test]
fn both_sensors_and_the_spectrogram_are_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("both.rrd");
    let o = gearscope(&[
        "record",
        "--speed",
        "237",
        "--duration",
        "0.2",
        "--analyze-from",
        "0.1",
        "--sensor",
        "both",
        "--sampling",
        "antialiased",
        "--out",
        rrd.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = engine(&rrd);
    let names = entities(&e);
    for want in [
        "/signal/ring_accel",
        "/signal/transfer_path",
        "/analysis/spectrogram",
        "/analysis/spectrogram_axes",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} not in {names:?}");
    }
    // 0.1 s analysed is 0.4 carrier revolutions: no order spectrum, no TSA (the peaks
    // document says why).
    assert!(
        !names.iter().any(|n| n == "/analysis/order_spectrum"),
        "{names:?}"
    );
    let tp = series(&e, "/signal/transfer_path");
    assert_eq!(tp.len(), 8000, "0.2 s at 40 kHz");
    assert!(tp.iter().all(|p| p.1.is_finite()));
    // After the filter's start (its 1343 taps, 54 samples) the housing sensor hears the
    // meshes: not a flat line.
    let late: Vec<f64> = tp[4000..].iter().map(|p| p.1).collect();
    let (lo, hi) = late
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    assert!(hi - lo > 1e-3, "{lo} .. {hi}");
}

/// A recording with 5 whole carrier revolutions analysed (1.8 s at 237 rpm from 0.3 s:
/// carrier angles 1.2 to 7.1 revolutions) has the order spectrum and the TSA.
#[test]
fn orders_and_tsa_are_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("orders.rrd");
    let o = gearscope(&[
        "record",
        "--speed",
        "237",
        "--breakage",
        "1",
        "--duration",
        "1.8",
        "--analyze-from",
        "0.3",
        "--out",
        rrd.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let names = entities(&engine(&rrd));
    for want in ["/analysis/order_spectrum", "/analysis/tsa"] {
        assert!(names.iter().any(|n| n == want), "{want} not in {names:?}");
    }
}

#[test]
fn a_realistic_run_records_its_load_shares_and_a_perfect_one_does_not() {
    // energy-demo with a pin error and friction: run/load_share/{mean,peak}/planetN and
    // k_gamma; the parameters list the friction. A perfect gear set's recording keeps
    // the entities it had (its shares are 1).
    let dir = tempfile::tempdir().unwrap();
    let rec = |name: &str, extra: &[&str]| {
        let rrd = dir.path().join(name);
        let mut args = vec![
            "record",
            "--preset",
            "energy-demo",
            "--speed",
            "237",
            "--duration",
            "0.2",
            "--out",
            rrd.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let o = gearscope(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        entities(&engine(&rrd))
    };
    let real = rec(
        "real.rrd",
        &[
            "--error",
            "pin@planet1,tangential_um=2",
            "--friction",
            "0.05",
        ],
    );
    for n in 1..=3 {
        for what in ["mean", "peak"] {
            let want = format!("/run/load_share/{what}/planet{n}");
            assert!(real.contains(&want), "{want} missing from {real:?}");
        }
    }
    assert!(real.iter().any(|n| n == "/run/load_share/k_gamma"));
    let perfect = rec("perfect.rrd", &[]);
    assert!(
        !perfect.iter().any(|n| n.starts_with("/run/load_share")),
        "{perfect:?}"
    );
}
