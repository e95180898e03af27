//! The gallery's spectra figure: energy-demo's healthy and broken stage beside
//! rig-realistic's.

use std::path::{Path, PathBuf};

use super::{GALLERY_PRESET, GALLERY_RPM, GalleryLine, REALISTIC_PRESET, SPECTRA_MAX_HZ};
use crate::dynamics::Verdict;
use crate::report::plot::{Panel, Series, decimate, draw};

/// The figure of the realistic cases: the spectra of the healthy and the broken stage
/// (p = 1 on planet 1) of `GALLERY_PRESET`, a perfect stage, beside those of
/// `REALISTIC_PRESET`, the same stage with errors, friction and a measurement chain, in
/// dB re 1 m/s², as `realistic_spectra.png` in `dir`. None where `lines` lacks a case.
pub fn spectra_figure(dir: &Path, lines: &[GalleryLine]) -> Result<Option<PathBuf>, String> {
    let find = |stem: &str| {
        lines
            .iter()
            .find(|l| l.file.file_stem().is_some_and(|f| f == stem))
    };
    let db = |l: &GalleryLine| -> Vec<(f64, f64)> {
        l.spectrum
            .iter()
            .map(|&(f, a)| (f, 20.0 * a.max(1e-9).log10()))
            .collect()
    };
    let mut panels = Vec::new();
    for (preset, healthy, broken, what) in [
        (GALLERY_PRESET, "healthy", "break100", "a perfect stage"),
        (
            REALISTIC_PRESET,
            "realistic_healthy",
            "realistic_break100",
            "ISO 6 errors, friction 0.06, accelerometer, noise, ADC",
        ),
    ] {
        let (Some(h), Some(b)) = (find(healthy), find(broken)) else {
            return Ok(None);
        };
        panels.push(Panel {
            title: format!("{preset} ({what}) at {GALLERY_RPM} rpm: ring sensor spectrum"),
            x_label: "frequency (Hz)".into(),
            y_label: "amplitude (dB re 1 m/s^2)".into(),
            series: [(b, "broken tooth p = 1"), (h, "healthy")]
                .map(|(l, name)| Series {
                    // A run the verdict does not call valid says so in its label.
                    label: match l.verdict {
                        Verdict::Valid => name.to_string(),
                        v => format!("{name} (verdict {})", v.name()),
                    },
                    points: decimate(&db(l), 1500),
                    grey: false,
                })
                .into(),
            markers: Vec::new(),
            x_range: Some((0.0, SPECTRA_MAX_HZ)),
        });
    }
    let path = dir.join("realistic_spectra.png");
    draw(&path, 1100, 320, &panels)?;
    Ok(Some(path))
}
