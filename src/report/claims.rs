//! The paper's claims of sections 3–4, each beside our number and a verdict.

use std::fmt::Write;

use super::{DetailRun, Results, row};
use crate::gearset::Kinematics;
use crate::mesh::{Fault, MeshKind, MeshModel};
use crate::signal::{Analysis, Peak};
use crate::sweep::SweepRow;

/// One claim.
pub struct Claim {
    /// The paper's section or figure the claim is from.
    pub section: &'static str,
    /// The claim, in the paper's words or close to them.
    pub claim: String,
    /// What the paper gives.
    pub paper: String,
    /// What gearscope measures.
    pub ours: String,
    /// Starts with `reproduced` or `differs`.
    pub verdict: String,
}

const TABLE2_ROT: [f64; 6] = [0.0, 1334.0, 1891.3, 2662.8, 8045.4, 11822.3];
const TABLE2_TRANS: [f64; 6] = [743.2, 1102.7, 1896.5, 2276.5, 6989.0, 9651.7];
/// Table 3: C, θ̇_cZ (row 5 read as 235.1), f_c, f_s, f_m, f_p.
const TABLE3: [[f64; 6]; 7] = [
    [77.0, 76.4, 1.27, 5.80, 122.2, 3.5],
    [117.0, 116.1, 1.93, 8.81, 185.7, 5.3],
    [157.0, 155.7, 2.60, 11.8, 249.17, 7.12],
    [197.0, 195.4, 3.26, 14.8, 312.7, 8.93],
    [237.0, 235.1, 3.92, 17.9, 376.1, 10.8],
    [277.0, 274.8, 4.58, 20.9, 439.6, 12.6],
    [317.0, 314.4, 5.24, 23.9, 503.1, 14.4],
];

fn verdict(ok: bool, differs: String) -> String {
    if ok {
        "reproduced".into()
    } else {
        format!("differs: {differs}")
    }
}

/// [`verdict`] for a claim on line amplitudes: `unresolved` when one of them is NaN (the
/// line is closer than 2 analysis bins to another cursor), never a misleading "differs".
fn line_verdict(values: &[f64], ok: bool, differs: String) -> String {
    if values.iter().any(|v| v.is_nan()) {
        "unresolved: a line lies closer than 2 analysis bins to another cursor at this \
         window's resolution (a longer window resolves it)"
            .into()
    } else {
        verdict(ok, differs)
    }
}

/// Width (pitches) of zero total stiffness of the broken sun mesh of planet 1.
fn zero_width(r: &Results, p: f64) -> f64 {
    let m =
        MeshModel::new(&r.gs, &[Fault::planet_break(0, 1, p)]).expect("planet 1 tooth 1 exists");
    let step = 1e-4;
    let z = f64::from(r.gs.teeth.planet);
    (0..20_000)
        .filter(|&i| {
            m.mesh(
                MeshKind::Sun,
                0,
                -(i as f64 * step) * std::f64::consts::TAU / z,
            )
            .stiffness_n_per_m
                == 0.0
        })
        .count() as f64
        * step
}

/// Contact position (pitches) where the broken mesh first loses all stiffness.
fn first_zero(r: &Results, kind: MeshKind) -> Option<f64> {
    let m =
        MeshModel::new(&r.gs, &[Fault::planet_break(0, 1, 1.0)]).expect("planet 1 tooth 1 exists");
    let z = f64::from(r.gs.teeth.planet);
    (0..400_000).map(|i| i as f64 * 1e-4).find(|&g| {
        m.mesh(kind, 0, -g * std::f64::consts::TAU / z)
            .stiffness_n_per_m
            == 0.0
    })
}

fn r_squared(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    if points.len() < 3 {
        return f64::NAN;
    }
    let (mx, my) = (
        points.iter().map(|p| p.0).sum::<f64>() / n,
        points.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let syy: f64 = points.iter().map(|p| (p.1 - my).powi(2)).sum();
    sxy * sxy / (sxx * syy)
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s.get(s.len() / 2).copied().unwrap_or(0.0)
}

/// The envelope line `label` at `hz`, NaN when it is not resolved from its neighbours.
fn env_level(a: &Analysis, hz: f64, label: &str) -> f64 {
    crate::signal::line_value(&a.envelope, hz, label, &a.cursors).or_nan()
}

fn peak_rank(peaks: &[Peak], label: &str) -> Option<usize> {
    peaks
        .iter()
        .position(|p| p.label.as_deref() == Some(label))
        .map(|i| i + 1)
}

fn detail(r: &Results, p: f64) -> &DetailRun {
    r.details
        .iter()
        .find(|d| d.breakage == p)
        .expect("the three detailed runs exist")
}

/// Evaluates every claim.
pub fn evaluate(r: &Results) -> Vec<Claim> {
    let mut c = Vec::new();
    let mut add = |section, claim: &str, paper: String, ours: String, verdict: String| {
        c.push(Claim {
            section,
            claim: claim.into(),
            paper,
            ours,
            verdict,
        });
    };
    // Table 2.
    let ours: Vec<f64> = r
        .modes
        .rotational_hz
        .iter()
        .chain(&r.modes.translational_hz)
        .copied()
        .collect();
    let paper: Vec<f64> = TABLE2_ROT.iter().chain(&TABLE2_TRANS).copied().collect();
    let worst = ours
        .iter()
        .zip(&paper)
        .filter(|(_, p)| **p > 0.0)
        .map(|(o, p)| ((o - p) / p).abs() * 100.0)
        .fold(0.0, f64::max);
    add(
        "3, Table 2",
        "six rotational and six translational natural frequencies",
        "0, 1334.0 … 11822.3 Hz; 743.2 … 9651.7 Hz".into(),
        format!("{} frequencies, largest error {worst:.4} %", ours.len()),
        verdict(
            ours.len() == 12 && worst <= 0.01,
            format!("largest error {worst:.3} %"),
        ),
    );
    let j = r.modes.rigid_inertia_kg_m2;
    add(
        "4, Eq. 17",
        "inertia cast on the carrier J_lss",
        "0.1242 kg m^2".into(),
        format!("{j:.5} kg m^2"),
        verdict(
            (j - 0.1242).abs() < 1e-3 * 0.1242,
            format!("{:.2} %", (j / 0.1242 - 1.0) * 100.0),
        ),
    );
    let t0_est = std::f64::consts::PI * 0.1242 / 3.0;
    let t0 = detail(r, 0.0).t0_s.unwrap_or(f64::NAN);
    add(
        "4, Eq. 17",
        "t0 = pi J_lss / 3: the time the carrier first reaches the set speed",
        format!("{t0_est:.4} s"),
        format!("{t0:.4} s (simulated, 237 rpm)"),
        verdict(
            (t0 / t0_est - 1.0).abs() < 0.02,
            format!("{:.1} %", (t0 / t0_est - 1.0) * 100.0),
        ),
    );
    // Table 3.
    let healthy: Vec<&SweepRow> = r.sweep.rows.iter().filter(|x| x.breakage == 0.0).collect();
    let ratios: Vec<f64> = healthy
        .iter()
        .map(|x| x.carrier_rpm_mean / x.speed_rpm)
        .collect();
    let mean_ratio = ratios.iter().sum::<f64>() / ratios.len().max(1) as f64;
    add(
        "4, Table 3",
        "the carrier settles slightly below the set speed, theta_cZ / C = 0.992",
        "0.992 (76.4 … 314.4 rpm)".into(),
        format!("{mean_ratio:.5} (mean over {} healthy runs)", ratios.len()),
        verdict(
            (mean_ratio - 0.992).abs() < 0.001,
            format!("{mean_ratio:.4}"),
        ),
    );
    let mut worst_f = 0.0_f64;
    for t in TABLE3 {
        let k = Kinematics::new(&r.gs, t[1]);
        for (ours, printed) in [k.carrier_hz, k.sun_hz, k.mesh_hz, k.planet_hz]
            .iter()
            .zip(&t[2..])
        {
            worst_f = worst_f.max(((ours - printed) / printed).abs() * 100.0);
        }
    }
    add(
        "4, Table 3",
        "f_c, f_s, f_m, f_p of the seven speeds",
        "Table 3 (row 5 speed printed 135.1)".into(),
        format!("largest difference {worst_f:.2} % (row 5 computed at 235.1 rpm)"),
        verdict(worst_f < 1.0, format!("{worst_f:.2} %")),
    );
    // Mesh stiffness.
    let widths: Vec<f64> = [0.2, 0.5, 1.0].iter().map(|&p| zero_width(r, p)).collect();
    add(
        "3, Figs. 4-5",
        "the width of the stiffness impulse grows with the breakage size",
        "grows with p".into(),
        format!(
            "zero-stiffness stretch {:.3} / {:.3} / {:.3} pitch at p = 0.2 / 0.5 / 1",
            widths[0], widths[1], widths[2]
        ),
        verdict(
            widths[0] < widths[1] && widths[1] < widths[2],
            "not increasing".into(),
        ),
    );
    add(
        "3, Fig. 5",
        "with the whole tooth broken the mesh stiffness drops to zero (n_mesh 1 -> 0 -> 1)",
        "zero stretch (no number)".into(),
        format!("{:.3} pitch of zero stiffness per passage", widths[2]),
        verdict(widths[2] > 0.5, format!("{:.3} pitch", widths[2])),
    );
    let lag = match (first_zero(r, MeshKind::Sun), first_zero(r, MeshKind::Ring)) {
        (Some(s), Some(g)) => (g - s) / f64::from(r.gs.teeth.planet),
        _ => f64::NAN,
    };
    add(
        "3, Fig. 3",
        "the sun-mesh and ring-mesh impulses of the broken tooth are phase-shifted",
        "shifted (no number)".into(),
        format!(
            "ring impulse lags the sun impulse by {lag:.4} of the planet's tooth period (17/35 = 0.4857)"
        ),
        verdict((lag - 17.0 / 35.0).abs() < 1e-3, format!("{lag:.4}")),
    );
    // RMS (Fig. 6).
    let rows = &r.sweep.rows;
    let g = &r.study.grid;
    let (mut above, mut total) = (0, 0);
    for &s in &g.speeds_rpm {
        let Some(h) = row(rows, 0.0, s) else { continue };
        for &p in g.breakages.iter().filter(|&&p| p > 0.0) {
            if let Some(f) = row(rows, p, s) {
                total += 1;
                above += usize::from(f.rms > h.rms);
            }
        }
    }
    add(
        "4, Fig. 6",
        "the RMS of every faulty gear exceeds the healthy one at every speed",
        "all".into(),
        format!("{above} of {total} faulty runs"),
        verdict(
            above == total && total > 0,
            format!("{} of {total} below the healthy RMS", total - above),
        ),
    );
    let non_monotone: Vec<f64> = g
        .speeds_rpm
        .iter()
        .copied()
        .filter(|&s| {
            let v: Vec<f64> = g
                .breakages
                .iter()
                .filter_map(|&p| row(rows, p, s).map(|x| x.rms))
                .collect();
            v.windows(2).any(|w| w[1] < w[0])
        })
        .collect();
    add(
        "4, Fig. 6a",
        "at some speeds the RMS does not grow monotonically with the breakage size",
        "some speeds".into(),
        format!("non-monotone at {non_monotone:?} rpm"),
        verdict(!non_monotone.is_empty(), "monotone at every speed".into()),
    );
    let at197: Vec<(f64, f64)> = g
        .breakages
        .iter()
        .filter_map(|&p| row(rows, p, 197.0).map(|x| (p, x.rms)))
        .collect();
    let best = at197.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
    match best {
        Some((p, rms)) => add(
            "4, Fig. 6a",
            "at 197 rpm the half-broken tooth (p = 0.5) has the largest RMS",
            "p = 0.5".into(),
            format!("largest RMS at p = {p} ({rms:.1} m/s^2)"),
            verdict(p == 0.5, format!("largest at p = {p}")),
        ),
        None => add(
            "4, Fig. 6a",
            "at 197 rpm the half-broken tooth (p = 0.5) has the largest RMS",
            "p = 0.5".into(),
            "197 rpm not in this grid".into(),
            "differs: not evaluated (197 rpm not in the grid)".into(),
        ),
    }
    let line = |p: f64| -> Vec<(f64, f64)> {
        g.speeds_rpm
            .iter()
            .filter_map(|&s| row(rows, p, s).map(|x| (s, x.rms)))
            .collect()
    };
    let r2_healthy = r_squared(&line(0.0));
    add(
        "4, Fig. 6b",
        "the healthy RMS grows almost linearly with speed",
        "almost linear".into(),
        format!("R^2 of a straight line = {r2_healthy:.3}"),
        verdict(r2_healthy >= 0.95, format!("R^2 = {r2_healthy:.3}")),
    );
    let r2_fault = r_squared(&line(1.0));
    add(
        "4, Fig. 6b",
        "the faulty RMS grows nonlinearly with speed",
        "nonlinear".into(),
        format!("R^2 of a straight line for p = 1: {r2_fault:.3}"),
        verdict(r2_fault < 0.95, format!("R^2 = {r2_fault:.3}")),
    );
    // Waveforms (Fig. 7).
    let (h, q, b) = (detail(r, 0.0), detail(r, 0.2), detail(r, 1.0));
    let rms_ratio = q.paper_band.stats.rms / h.paper_band.stats.rms;
    add(
        "4, Fig. 7",
        "at 237 rpm the p = 0.2 fault changes the vibration only slightly",
        "slight".into(),
        format!("RMS ratio p = 0.2 / healthy = {rms_ratio:.3}"),
        verdict(rms_ratio < 1.25, format!("ratio {rms_ratio:.2}")),
    );
    let peak_ratio = b.paper_band.stats.peak / h.paper_band.stats.peak;
    add(
        "4, Fig. 7",
        "with the whole tooth broken the peak value rises nearly forty-fold",
        "~40x".into(),
        format!("{peak_ratio:.1}x"),
        verdict(
            (25.0..=55.0).contains(&peak_ratio),
            format!("{peak_ratio:.1}x, about half"),
        ),
    );
    // Spectra (Fig. 8).
    let rank = peak_rank(&h.paper_band.spectrum_peaks, "7f_m");
    add(
        "4, Fig. 8",
        "an outstanding component at 7 f_m = 2632 Hz (harmonic resonance near the 2662.8 Hz mode)",
        "the outstanding line".into(),
        match rank {
            Some(k) => format!("7f_m is peak #{k} of the healthy spectrum"),
            None => "7f_m not among the 12 strongest peaks".into(),
        },
        verdict(
            rank == Some(1),
            format!(
                "{}; the strongest lines are mesh harmonics near 9.4 kHz",
                rank.map_or("not among the strongest".into(), |k| format!("rank {k}"))
            ),
        ),
    );
    let mesh_lines = h
        .paper_band
        .spectrum_peaks
        .iter()
        .filter(|p| p.hz > 5000.0 && p.label.as_deref().is_some_and(|l| l.contains("f_m")))
        .count();
    add(
        "4, Fig. 8",
        "sidebands in the high-frequency region spaced by f_m (modulation)",
        "present".into(),
        format!("{mesh_lines} of the 12 strongest peaks are mesh harmonics above 5 kHz"),
        verdict(mesh_lines >= 4, format!("{mesh_lines} such peaks")),
    );
    let corr = {
        let (a, b2) = (
            &h.paper_band.spectrum.amplitude,
            &q.paper_band.spectrum.amplitude,
        );
        let dot: f64 = a.iter().zip(b2).map(|(x, y)| x * y).sum();
        dot / (a.iter().map(|x| x * x).sum::<f64>().sqrt()
            * b2.iter().map(|x| x * x).sum::<f64>().sqrt())
    };
    add(
        "4, Fig. 8",
        "the spectrum of the p = 0.2 fault is close to the healthy one",
        "close".into(),
        format!("correlation of the two spectra {corr:.3}"),
        verdict(corr > 0.9, format!("correlation {corr:.3}")),
    );
    // Envelope spectra (Fig. 9).
    let k = b
        .paper_band
        .cursors
        .iter()
        .find(|c| c.label == "f_p")
        .map(|c| c.hz)
        .unwrap_or(f64::NAN);
    let fc = b
        .paper_band
        .cursors
        .iter()
        .find(|c| c.label == "f_c")
        .map(|c| c.hz)
        .unwrap_or(f64::NAN);
    let level = |a: &Analysis| median(&a.envelope.amplitude[1..]);
    let (lm, lp) = (
        env_level(&b.paper_band, k - fc, "f_p-f_c") / level(&b.paper_band),
        env_level(&b.paper_band, k + fc, "f_p+f_c") / level(&b.paper_band),
    );
    add(
        "4, Fig. 9",
        "the envelope spectrum (1700-2500 Hz) of the faulty gear shows f_p - f_c and f_p + f_c",
        "both present".into(),
        format!("p = 1: f_p - f_c at {lm:.1}x and f_p + f_c at {lp:.1}x the median envelope level"),
        line_verdict(
            &[lm, lp],
            lm > 5.0 && lp > 5.0,
            format!("{lm:.1}x and {lp:.1}x the median"),
        ),
    );
    let hf = env_level(&h.paper_band, k, "f_p") / level(&h.paper_band);
    let bf = env_level(&b.paper_band, k, "f_p") / level(&b.paper_band);
    add(
        "4, Fig. 9",
        "the fault frequency f_p is absent from the healthy envelope spectrum and appears with the fault",
        "absent / present".into(),
        format!("f_p at {hf:.1}x (healthy) and {bf:.1}x (p = 1) the median level"),
        line_verdict(
            &[hf, bf],
            hf < 5.0 && bf > 5.0,
            format!("{hf:.1}x healthy, {bf:.1}x faulty"),
        ),
    );
    c.push(super::run_up::claim(&r.run_up));
    c
}

/// How many sweep runs are valid, warnings or invalid, their largest contact loss, and
/// the warnings (unresolved lines, verdict reasons).
fn validity_section(s: &mut String, r: &Results) {
    use crate::dynamics::Verdict;
    let rows = &r.sweep.rows;
    let count = |v: Verdict| rows.iter().filter(|x| x.verdict == v).count();
    let loss = rows.iter().map(|x| x.contact_loss_max).fold(0.0, f64::max);
    let _ = writeln!(
        s,
        "**Validity of the {} sweep runs** (linear contact, the paper's): {} valid, {} warning, {} invalid; largest contact-loss fraction {:.3} % of the analysed samples (the share in which a linear mesh spring pulls).\n",
        rows.len(),
        count(Verdict::Valid),
        count(Verdict::Warning),
        count(Verdict::Invalid),
        100.0 * loss
    );
    if !r.sweep_warnings.is_empty() {
        let _ = writeln!(s, "Warnings of the sweep:\n");
        for w in &r.sweep_warnings {
            let _ = writeln!(s, "- {w}");
        }
        let _ = writeln!(s);
    }
}

/// The report as Markdown.
pub fn markdown(r: &Results, claims: &[Claim]) -> String {
    let mut s = String::new();
    let reproduced = claims
        .iter()
        .filter(|c| c.verdict.starts_with("reproduced"))
        .count();
    let unresolved = claims
        .iter()
        .filter(|c| c.verdict.starts_with("unresolved"))
        .count();
    let _ = writeln!(s, "# Reproduction report: Yang, Jiang & Han (2017)\n");
    let _ = writeln!(
        s,
        "Preset `yang2017` (Table 1 with the errata of the guide's readings chapter, docs/guide/src/readings.md). {}: {} breakage sizes x {} speeds, {} s per run, analysed from {} s; sweep time {:.1} s on {} threads. Regenerate with `gearscope reproduce --out DIR`{}.\n",
        if r.study.is_full() {
            "The paper's full study"
        } else {
            "A QUICK (shortened) study, not the paper's settings"
        },
        r.study.grid.breakages.len(),
        r.study.grid.speeds_rpm.len(),
        r.study.sweep.duration_s,
        r.study.sweep.analyze_from_s,
        r.sweep_seconds,
        r.study.jobs,
        if r.study.is_full() {
            ""
        } else {
            " (without --quick for the paper's settings)"
        }
    );
    let _ = writeln!(
        s,
        "**Verdicts: {reproduced} reproduced, {} differ{}** (of {}). Differences are findings about the model as published, not bugs to tune away (docs/guide/src/readings.md §16).\n",
        claims.len() - reproduced - unresolved,
        if unresolved > 0 {
            format!(", {unresolved} unresolved")
        } else {
            String::new()
        },
        claims.len()
    );
    validity_section(&mut s, r);
    let _ = writeln!(
        s,
        "## Claims\n\n| # | section | claim | paper | gearscope | verdict |\n|---|---|---|---|---|---|"
    );
    for (i, c) in claims.iter().enumerate() {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            i + 1,
            c.section,
            c.claim,
            c.paper,
            c.ours,
            c.verdict
        );
    }
    s.push('\n');
    s.push_str(&r.symmetry.markdown());
    s.push_str(&r.diagnostics.markdown());
    let _ = writeln!(
        s,
        "## Table 2, recomputed\n\n| # | rotational, paper (Hz) | ours | translational, paper (Hz) | ours |\n|---|---|---|---|---|"
    );
    for i in 0..6 {
        let o = |v: &[f64]| v.get(i).map_or("-".into(), |x| format!("{x:.2}"));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            i + 1,
            TABLE2_ROT[i],
            o(&r.modes.rotational_hz),
            TABLE2_TRANS[i],
            o(&r.modes.translational_hz)
        );
    }
    let _ = writeln!(
        s,
        "\n## Table 3, recomputed (mean carrier speed from the healthy runs)\n\n| C (rpm) | theta_cZ paper | ours | f_c (Hz) | f_s (Hz) | f_m (Hz) | f_p (Hz) |\n|---|---|---|---|---|---|---|"
    );
    for t in TABLE3 {
        let ours = row(&r.sweep.rows, 0.0, t[0]).map(|x| x.carrier_rpm_mean);
        let k = Kinematics::new(&r.gs, ours.unwrap_or(t[1]));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} |",
            t[0],
            t[1],
            ours.map_or("(not run)".into(), |v| format!("{v:.2}")),
            k.carrier_hz,
            k.sun_hz,
            k.mesh_hz,
            k.planet_hz
        );
    }
    let _ = writeln!(s, "\n## Figures\n");
    for (f, what) in [
        (
            "fig3_mesh_stiffness.png",
            "Fig. 3: the four mesh stiffnesses of planets 1 and 2 (p = 1, 77 rpm)",
        ),
        (
            "fig4_5_stiffness_breakage.png",
            "Figs. 4-5: sun-mesh stiffness for p = 0, 0.2, 0.5, 1 with the n_mesh transitions A-E",
        ),
        ("fig6a_rms_vs_breakage.png", "Fig. 6a: RMS vs breakage size"),
        ("fig6b_rms_vs_speed.png", "Fig. 6b: RMS vs speed"),
        (
            "fig7_waveforms.png",
            "Fig. 7: waveforms at 237 rpm, p = 0, 0.2, 1",
        ),
        ("fig8_spectra.png", "Fig. 8: spectra"),
        (
            "fig9_envelope.png",
            "Fig. 9: envelope spectra, 1700-2500 Hz",
        ),
        (
            "fig9_envelope_auto_band.png",
            "Fig. 9 with the band chosen by the kurtogram",
        ),
    ] {
        let _ = writeln!(s, "- [{what}]({f})");
    }
    let _ = writeln!(s, "\nThe sweep's numbers are in [sweep.csv](sweep.csv).");
    s
}
