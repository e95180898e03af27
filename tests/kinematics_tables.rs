//! Paper validation: Tables 3 and 4 (characteristic frequencies).

use gearscope::gearset::{GearSet, Kinematics};

/// Each printed value must match to half a unit in its last digit, plus (Table 3 only)
/// the effect of the speed column's own rounding to 0.1 rpm (±0.05 rpm), since the paper
/// computed f_m from unrounded speeds (readings §12: 249.17, 312.7, 503.1).
fn check(row: &[f64; 5], k: &Kinematics, digits: [f64; 4], speed_rounding_rpm: f64) {
    let got = [k.carrier_hz, k.sun_hz, k.mesh_hz, k.planet_hz];
    let per_rpm = [
        got[0] / k.carrier_rpm,
        got[1] / k.carrier_rpm,
        got[2] / k.carrier_rpm,
        got[3] / k.carrier_rpm,
    ];
    for i in 0..4 {
        let tol = 0.5 * digits[i] + per_rpm[i] * speed_rounding_rpm + 1e-9;
        assert!(
            (got[i] - row[i + 1]).abs() <= tol,
            "speed {} rpm, column {i}: got {}, printed {} (tol {tol})",
            row[0],
            got[i],
            row[i + 1]
        );
    }
}

/// Table 3, computed from the θ̇_cZ column. Row 5's printed 135.1 rpm is a typo for 235.1.
#[test]
fn table3() {
    let gs = GearSet::load("yang2017").unwrap();
    let rows: [([f64; 5], [f64; 4]); 7] = [
        ([76.4, 1.27, 5.80, 122.2, 3.5], [0.01, 0.01, 0.1, 0.1]),
        ([116.1, 1.93, 8.81, 185.7, 5.3], [0.01, 0.01, 0.1, 0.1]),
        ([155.7, 2.60, 11.8, 249.17, 7.12], [0.01, 0.1, 0.01, 0.01]),
        ([195.4, 3.26, 14.8, 312.7, 8.93], [0.01, 0.1, 0.1, 0.01]),
        ([235.1, 3.92, 17.9, 376.1, 10.8], [0.01, 0.1, 0.1, 0.1]),
        ([274.8, 4.58, 20.9, 439.6, 12.6], [0.01, 0.1, 0.1, 0.1]),
        ([314.4, 5.24, 23.9, 503.1, 14.4], [0.01, 0.1, 0.1, 0.1]),
    ];
    for (row, digits) in rows {
        // Row 5's f_c = 3.92 and f_p = 10.8 imply 235.16-235.2 rpm, i.e. the speed behind
        // that row is only known to ±0.1 rpm (readings §12).
        let speed_rounding = if row[0] == 235.1 { 0.1 } else { 0.05 };
        check(&row, &Kinematics::new(&gs, row[0]), digits, speed_rounding);
    }
    let k = Kinematics::new(&gs, 235.1);
    // 7 f_m = 2633 Hz: the paper's "2632 Hz" harmonic resonance.
    assert!((7.0 * k.mesh_hz - 2633.1).abs() < 0.1);
}

/// Table 4 (the rig, z_s = 26, z_p = 20, z_r = 67), computed from C directly.
#[test]
fn table4() {
    let gs = GearSet::load("rig2017").unwrap();
    let rows = [
        [77.0, 1.28, 4.59, 85.98, 4.3],
        [117.0, 1.95, 6.98, 130.7, 6.53],
        [157.0, 2.62, 9.36, 175.3, 8.77],
        [197.0, 3.28, 11.7, 220.0, 11.0],
        [237.0, 3.95, 14.1, 264.7, 13.2],
        [277.0, 4.62, 16.5, 309.3, 15.5],
        [317.0, 5.28, 18.9, 354.0, 17.7],
    ];
    for row in rows {
        let d_fs = if row[2] >= 10.0 { 0.1 } else { 0.01 };
        let d_fm = if row[3] >= 100.0 { 0.1 } else { 0.01 };
        let d_fp = if row[4] >= 10.0 || row[0] == 77.0 {
            0.1
        } else {
            0.01
        };
        check(
            &row,
            &Kinematics::new(&gs, row[0]),
            [0.01, d_fs, d_fm, d_fp],
            0.0,
        );
    }
    assert!((Kinematics::new(&gs, 237.0).ratio - 3.577).abs() < 5e-4);
}
