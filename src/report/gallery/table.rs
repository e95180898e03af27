//! `gallery.md`: the fault gallery's table (issue 10), and where each fault shows
//! (issue 40): the fault's own envelope line against the healthy twin's, and where it is
//! not there, the residual against the twin.

use super::{GALLERY_PRESET, GALLERY_RPM, GalleryLine, REALISTIC_PRESET, VISIBLE_RATIO, durations};
use crate::signal::LineValue;

/// An amplitude, m/s², to four decimals, or in exponent form below 1e-3.
fn amp(v: f64) -> String {
    if v == 0.0 || v >= 1e-3 {
        format!("{v:.4}")
    } else {
        format!("{v:.2e}")
    }
}

/// A ratio to two decimals below 10, whole below 1000, else in exponent form.
fn times(r: f64) -> String {
    if r < 10.0 {
        format!("{r:.2}")
    } else if r < 1000.0 {
        format!("{r:.0}")
    } else {
        format!("{r:.1e}")
    }
}

/// Where the fault of `l` shows: in the envelope spectrum (its line at least
/// [`VISIBLE_RATIO`] times the healthy twin's), else only against the twin.
fn shows_in(l: &GalleryLine) -> String {
    let Some(f) = &l.fault_line else {
        return "—".into();
    };
    match (f.ratio(), l.residual_share_pct) {
        (Some(r), _) if r >= VISIBLE_RATIO => {
            format!(
                "the envelope spectrum: {} ×{} the twin's",
                f.label,
                times(r)
            )
        }
        (Some(r), Some(share)) => format!(
            "not the envelope ({} ×{} the twin's): the residual against the healthy twin, {share:.2} % of the RMS (the explorer's residual view)",
            f.label,
            times(r)
        ),
        (None, _) => format!("unresolved: {} too near another line (below)", f.label),
        (Some(_), None) => "—".into(),
    }
}

/// A line's value as the table prints it.
fn value(v: &LineValue) -> String {
    match v {
        LineValue::Resolved { amplitude } => amp(*amplitude),
        LineValue::Unresolved { .. } => "unresolved".into(),
    }
}

/// The Markdown table of `lines`.
pub fn markdown(lines: &[GalleryLine], quick: bool) -> String {
    let (d, from) = durations(quick);
    let mut md = format!(
        "# Fault gallery\n\nPreset `{GALLERY_PRESET}` (energy-method stiffness; the last two cases `{REALISTIC_PRESET}`, the same stage with manufacturing errors, friction and a measurement chain, their spectra beside energy-demo's in [realistic_spectra.png](realistic_spectra.png)), {GALLERY_RPM} rpm, {d} s runs analysed from {from} s. The envelope band is the fast kurtogram's pick of the residual against the healthy twin (the signal minus the same run without the fault: where the fault's own impulses ring), of the signal itself for a healthy case; each figure draws the twin's envelope in the same band. A fault line at least {VISIBLE_RATIO} times the twin's is called visible. Regenerate with `gearscope gallery --out DIR{}`.\n\n| case | faults | RMS (m/s²) | kurtosis | envelope band (Hz) | fault line: faulty / twin (m/s²) | strongest envelope line | where the fault shows | verdict |\n|---|---|---|---|---|---|---|---|---|\n",
        if quick { " --quick" } else { "" }
    );
    for l in lines {
        let env = match &l.envelope_line {
            Some((hz, a, label)) => format!(
                "{hz:.2} Hz, {a:.4} m/s² ({})",
                label.as_deref().unwrap_or("unlabelled")
            ),
            None => "none".into(),
        };
        let fault = l.fault_line.as_ref().map_or("—".into(), |f| {
            format!(
                "{} = {:.2} Hz: {} / {}",
                f.label,
                f.hz,
                value(&f.amplitude),
                value(&f.healthy_amplitude)
            )
        });
        md.push_str(&format!(
            "| [{}]({}) | {} | {:.4} | {:.3} | {:.0}–{:.0} | {fault} | {env} | {} | {} |\n",
            l.title,
            l.file
                .file_name()
                .map(|f| f.to_string_lossy())
                .unwrap_or_default(),
            l.faults.replace('|', "/"),
            l.rms,
            l.kurtosis,
            l.band_hz[0],
            l.band_hz[1],
            shows_in(l),
            l.verdict.name()
        ));
    }
    let mut notes: Vec<String> = Vec::new();
    for l in lines {
        for r in &l.reasons {
            notes.push(format!("{} is {}: {r}", l.title, l.verdict.name()));
        }
    }
    for l in lines {
        if let Some(w) = l
            .fault_line
            .as_ref()
            .and_then(|f| f.amplitude.warning(&f.label))
        {
            notes.push(format!("{}: {w}", l.title));
        }
    }
    for w in lines.iter().flat_map(|l| &l.model_warnings) {
        let w = format!("model: {w}");
        if !notes.contains(&w) {
            notes.push(w);
        }
    }
    if !notes.is_empty() {
        md.push_str("\nRead with care:\n\n");
        for n in notes {
            md.push_str(&format!("- {n}\n"));
        }
    }
    md
}
