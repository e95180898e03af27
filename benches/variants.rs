//! The step's variants against the paper's p = 1 case, interleaved (`cargo bench --bench
//! variants [-- ROUNDS [SLICE]]`): issue 15 asks for the contact laws' and the energy
//! model's steps within 10 % of the paper's. Criterion measures one case after another,
//! seconds apart, and a virtual machine's speed can swing by 10–20 % between them (docs/performance.md,
//! "Speed"); here every round times one slice of `SLICE` steps (default 10 000, ≈ 2 ms)
//! of each case in turn, so each case's time is divided by the paper case's time of the
//! same round, and the ratio's median over the rounds (default 400) and its quartiles are
//! reported beside each case's median steps/s. A ratio of 0.9 is 10 % slower. Each case
//! runs from its warmed state to the paper's 5 s and again (`common::Run`).

mod common;

use common::{Run, energy, energy_demo, paper};
use gearscope::gearset::ContactModel;
use gearscope::mesh::Fault;

/// The value at fraction `q` ∈ [0, 1] of the sorted `v` (nearest rank).
fn quantile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// A positive integer argument, or `default` where there is none; an error names it.
fn count(arg: Option<&String>, what: &str, default: usize) -> usize {
    match arg {
        None => default,
        Some(s) => match s.parse::<usize>() {
            Ok(n) if n > 0 => n,
            _ => panic!("{what} must be a positive integer, got {s:?}"),
        },
    }
}

fn main() {
    // `cargo bench` hands the harness `--bench` (and criterion's options to the others):
    // only the plain numbers are ours.
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let rounds = count(args.first(), "ROUNDS", 400);
    let slice = count(args.get(1), "SLICE", 10_000);
    let (_, two) = energy_demo();
    let break_1 = [Fault::planet_break(0, 1, 1.0)];
    let mut cases: Vec<(&str, Run)> = vec![
        (
            "paper p = 1 (linear)",
            Run::new(|| paper(ContactModel::Linear, 1.0)),
        ),
        (
            "separation p = 1",
            Run::new(|| paper(ContactModel::Separation, 1.0)),
        ),
        (
            "backlash p = 1",
            Run::new(|| paper(ContactModel::Backlash, 1.0)),
        ),
        (
            "separation healthy",
            Run::new(|| paper(ContactModel::Separation, 0.0)),
        ),
        ("energy-demo, two faults", Run::new(move || energy(&two))),
        ("energy-demo, p = 1", Run::new(move || energy(&break_1))),
    ];
    let mut seconds = vec![Vec::with_capacity(rounds); cases.len()];
    for _ in 0..rounds {
        for ((_, run), s) in cases.iter_mut().zip(&mut seconds) {
            s.push(run.time_steps(slice as u64).as_secs_f64());
        }
    }
    println!(
        "{rounds} rounds of {slice} steps a case, interleaved; ratio = the paper case's \
         time over the case's, same round"
    );
    println!(
        "{:26} {:>13} {:>8} {:>17}",
        "case", "M steps/s", "ratio", "quartiles"
    );
    for (k, (name, _)) in cases.iter().enumerate() {
        let mut ratios: Vec<f64> = (0..rounds).map(|r| seconds[0][r] / seconds[k][r]).collect();
        let median_s = quantile(&mut seconds[k].clone(), 0.5);
        println!(
            "{name:26} {:>13.3} {:>8.3} {:>8.3} {:>8.3}",
            slice as f64 / median_s / 1e6,
            quantile(&mut ratios, 0.5),
            quantile(&mut ratios, 0.25),
            quantile(&mut ratios, 0.75),
        );
    }
}
