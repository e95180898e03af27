//! Guided lessons (issue 40): a lesson is data, `assets/lessons/NAME.toml` (or a file of
//! the user's own), a title and steps; each step a short text of what to notice, the run
//! settings it applies, the views it shows, where the playhead goes and optionally a
//! characteristic frequency highlighted in the spectra. The explorer applies one step at
//! a time (the *Lessons* panel, the L key, `gearscope app --lesson NAME --step K`).
//!
//! Every step is checked when the lesson is loaded: a key that is not a setting, a value
//! out of its range, a highlight that names no cursor, a playhead the run never reaches
//! is an error naming the lesson, the step and the value, so a lesson that loads applies.
//!
//! The file: `title`, `summary`, an optional `[settings]` and `[view]` for every step,
//! then `[[step]]` tables with `title`, `text` and their own `[step.settings]` and
//! `[step.view]`, which override the lesson's key by key. A step starts from
//! [`Settings::default`] and [`View::default`]: what neither table names is the
//! explorer's default, so a step is the same whichever step came before it.

use serde::Deserialize;

use super::diagnostics::MIN_REVOLUTIONS;
use super::live::LiveOptions;
use super::pane::Pane;
use super::settings::Settings;
use crate::signal::{Cursor, cursors};

/// The built-in lessons, in teaching order: (name, TOML text).
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "stiffness",
        include_str!("../../assets/lessons/stiffness.toml"),
    ),
    (
        "broken-tooth",
        include_str!("../../assets/lessons/broken-tooth.toml"),
    ),
    (
        "sidebands",
        include_str!("../../assets/lessons/sidebands.toml"),
    ),
    (
        "envelope",
        include_str!("../../assets/lessons/envelope.toml"),
    ),
    ("crack", include_str!("../../assets/lessons/crack.toml")),
    (
        "sun-planet-ring",
        include_str!("../../assets/lessons/sun-planet-ring.toml"),
    ),
    ("run-up", include_str!("../../assets/lessons/run-up.toml")),
    ("trust", include_str!("../../assets/lessons/trust.toml")),
];

/// A lesson, every step checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Lesson {
    /// Its name (a built-in's, or the file's stem).
    pub name: String,
    /// What it teaches, one line.
    pub title: String,
    /// What it shows, a sentence (`gearscope lessons`).
    pub summary: String,
    /// At least one.
    pub steps: Vec<Step>,
}

/// One step of a lesson: what to notice and what it applies.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// A few words.
    pub title: String,
    /// What to look at and what to notice.
    pub text: String,
    /// The run it applies (checked: [`Settings::setup`] takes it).
    pub settings: Settings,
    /// The views it shows.
    pub view: View,
    /// The highlighted characteristic frequency, resolved at the step's set speed.
    pub highlight: Option<Cursor>,
}

/// What a step shows: the views and spans of [`LiveOptions`] it sets, the playhead and
/// the highlighted frequency (a `[view]` table; an unknown key is an error).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct View {
    /// The spectra in carrier orders.
    pub orders: bool,
    /// The TSA views.
    pub tsa: bool,
    /// The residual (run − healthy twin) in the waveform and Hz spectra; needs
    /// `compare_healthy = true`.
    pub residual: bool,
    /// The spectrogram (a run-up shows it anyway).
    pub spectrogram: bool,
    /// The time plots' span, s: (0, the history].
    pub time_span_s: f64,
    /// The spectrum's left end, Hz: [0, spectrum_max_hz).
    pub spectrum_min_hz: f64,
    /// The spectrum's right end, Hz: (0, fs/2].
    pub spectrum_max_hz: f64,
    /// The envelope spectrum's right end, Hz: (0, fs/2].
    pub envelope_max_hz: f64,
    /// Carrier revolutions of the orders and TSA views, ≥ 3.
    pub revolutions: f64,
    /// The playhead goes here (paused) once the run has reached it, s; within the run's
    /// stop time when it has one.
    pub playhead_s: Option<f64>,
    /// A cursor's label (`f_m`, `2f_p`, `f_sf`, `f_m+f_c`, as the spectra name them),
    /// drawn bold in the Hz spectra; it must lie within one of their spans.
    pub highlight: Option<String>,
    /// The view shown alone over the whole area (`gear`, `stiffness`, `waveform`,
    /// `spectrogram`, `spectrum`, `envelope`, `tsa`); none: the tiles. The spectrogram
    /// needs `spectrogram = true` (or a run-up), the TSA `tsa = true`.
    pub enlarge: Option<Pane>,
}

impl Default for View {
    /// The explorer's defaults ([`LiveOptions::default`]), no playhead, no highlight.
    fn default() -> Self {
        let l = LiveOptions::default();
        Self {
            orders: l.orders,
            tsa: l.tsa,
            residual: l.residual,
            spectrogram: l.spectrogram,
            time_span_s: l.time_span_s,
            spectrum_min_hz: l.spectrum_min_hz,
            spectrum_max_hz: l.spectrum_max_hz,
            envelope_max_hz: l.envelope_max_hz,
            revolutions: l.revolutions,
            playhead_s: None,
            highlight: None,
            enlarge: None,
        }
    }
}

impl View {
    /// `now` with this view's options (the pace and the overlay kept: they are the
    /// machine's and the user's, not the lesson's).
    pub fn live(&self, now: LiveOptions) -> LiveOptions {
        LiveOptions {
            orders: self.orders,
            tsa: self.tsa,
            residual: self.residual,
            spectrogram: self.spectrogram,
            time_span_s: self.time_span_s,
            spectrum_min_hz: self.spectrum_min_hz,
            spectrum_max_hz: self.spectrum_max_hz,
            envelope_max_hz: self.envelope_max_hz,
            revolutions: self.revolutions,
            ..now
        }
    }
}

/// Why a lesson cannot be loaded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LessonError {
    /// No built-in lesson has the name, and it is no `.toml` file.
    #[error("no lesson `{name}`: the lessons are {available} (or a path to a .toml file)")]
    Unknown {
        /// The name given.
        name: String,
        /// The built-in names, comma-separated.
        available: String,
    },
    /// The file could not be read.
    #[error("cannot read lesson {path}: {reason}")]
    Read {
        /// The path given.
        path: String,
        /// The system's reason.
        reason: String,
    },
    /// The file is not a lesson (TOML syntax, a missing or unknown top-level key).
    #[error("lesson `{lesson}`: {reason}")]
    Parse {
        /// The lesson's name.
        lesson: String,
        /// The parser's message.
        reason: String,
    },
    /// A step names a bad setting or view.
    #[error("lesson `{lesson}` step {step} ({title}): {reason}")]
    Step {
        /// The lesson's name.
        lesson: String,
        /// 1-based.
        step: usize,
        /// The step's title.
        title: String,
        /// What is wrong, with the value and the allowed range.
        reason: String,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLesson {
    title: String,
    summary: String,
    #[serde(default)]
    settings: toml::Table,
    #[serde(default)]
    view: toml::Table,
    step: Vec<RawStep>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStep {
    title: String,
    text: String,
    #[serde(default)]
    settings: toml::Table,
    #[serde(default)]
    view: toml::Table,
}

/// `base` with `over`'s keys put over it, as `T` (its defaults where neither names a key).
fn layered<T: serde::de::DeserializeOwned>(
    base: &toml::Table,
    over: &toml::Table,
    what: &str,
) -> Result<T, String> {
    let mut t = base.clone();
    t.extend(over.iter().map(|(k, v)| (k.clone(), v.clone())));
    toml::Value::Table(t)
        .try_into()
        .map_err(|e: toml::de::Error| format!("[{what}] {}", e.message().trim()))
}

/// The built-in lessons' (name, title), read without checking their steps (a menu).
pub fn titles() -> Vec<(&'static str, String)> {
    #[derive(Deserialize)]
    struct Head {
        title: String,
    }
    BUILTIN
        .iter()
        .map(|(name, text)| {
            let title = toml::from_str::<Head>(text).map_or_else(|e| e.to_string(), |h| h.title);
            (*name, title)
        })
        .collect()
}

/// The built-in lessons' names, comma-separated (for messages).
pub fn names() -> String {
    BUILTIN
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

impl Lesson {
    /// A built-in lesson by name, or a lesson file (a path ending in `.toml`).
    pub fn load(name_or_path: &str) -> Result<Self, LessonError> {
        if let Some((name, text)) = BUILTIN.iter().find(|(n, _)| *n == name_or_path) {
            return Self::parse(text, name);
        }
        let path = std::path::Path::new(name_or_path);
        if path.extension().is_none_or(|e| e != "toml") {
            return Err(LessonError::Unknown {
                name: name_or_path.into(),
                available: names(),
            });
        }
        let text = std::fs::read_to_string(path).map_err(|e| LessonError::Read {
            path: name_or_path.into(),
            reason: e.to_string(),
        })?;
        let stem = path
            .file_stem()
            .map_or(name_or_path.into(), |s| s.to_string_lossy().into_owned());
        Self::parse(&text, &stem)
    }

    /// Reads and checks a lesson from its TOML `text`, named `name`.
    pub fn parse(text: &str, name: &str) -> Result<Self, LessonError> {
        let raw: RawLesson = toml::from_str(text).map_err(|e| LessonError::Parse {
            lesson: name.into(),
            reason: e.message().trim().to_string(),
        })?;
        if raw.step.is_empty() {
            return Err(LessonError::Parse {
                lesson: name.into(),
                reason: "it has no [[step]]".into(),
            });
        }
        let steps = raw
            .step
            .iter()
            .enumerate()
            .map(|(i, s)| {
                step(&raw, s).map_err(|reason| LessonError::Step {
                    lesson: name.into(),
                    step: i + 1,
                    title: s.title.clone(),
                    reason,
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            name: name.into(),
            title: raw.title,
            summary: raw.summary,
            steps,
        })
    }
}

/// A `[view]` key's range check: `ok`, else "[view] KEY = VALUE is out of range: allowed …".
fn need(ok: bool, key: &'static str, value: f64, allowed: &'static str) -> Result<(), String> {
    super::settings::check(ok, key, value, allowed).map_err(|e| format!("[view] {e}"))
}

/// One step of `lesson`, checked.
fn step(lesson: &RawLesson, raw: &RawStep) -> Result<Step, String> {
    let settings: Settings = layered(&lesson.settings, &raw.settings, "settings")?;
    let view: View = layered(&lesson.view, &raw.view, "view")?;
    let setup = settings.setup().map_err(|e| format!("[settings] {e}"))?;
    let nyquist_hz = settings.sample_rate_hz / 2.0;
    if let Some([lo, hi]) = settings.band_hz
        && !(lo > 0.0 && lo < hi && hi <= nyquist_hz)
    {
        return Err(format!(
            "[settings] band_hz = [{lo}, {hi}]: allowed 0 < lo < hi <= {nyquist_hz} Hz (fs/2), or \"auto\""
        ));
    }
    let span = settings.history_s;
    need(
        view.time_span_s > 0.0 && view.time_span_s <= span,
        "time_span_s",
        view.time_span_s,
        "(0, history_s] s",
    )?;
    for (key, v) in [
        ("spectrum_max_hz", view.spectrum_max_hz),
        ("envelope_max_hz", view.envelope_max_hz),
    ] {
        need(v > 0.0 && v <= nyquist_hz, key, v, "(0, fs/2] Hz")?;
    }
    need(
        view.spectrum_min_hz >= 0.0 && view.spectrum_min_hz < view.spectrum_max_hz,
        "spectrum_min_hz",
        view.spectrum_min_hz,
        "[0, spectrum_max_hz) Hz",
    )?;
    need(
        (MIN_REVOLUTIONS..=100_000.0).contains(&view.revolutions),
        "revolutions",
        view.revolutions,
        "[3, 100000]",
    )?;
    if let Some(t) = view.playhead_s {
        let end = settings.duration_s;
        need(
            t.is_finite() && t >= 0.0 && (end == 0.0 || t <= end),
            "playhead_s",
            t,
            "[0, duration_s] s (any time ≥ 0 with duration_s = 0)",
        )?;
    }
    match view.enlarge {
        Some(Pane::Tsa) if !view.tsa => {
            return Err("[view] enlarge = \"tsa\" needs tsa = true in the step's [view]".into());
        }
        Some(Pane::Spectrogram) if !view.spectrogram && !settings.run_up => {
            return Err(
                "[view] enlarge = \"spectrogram\" needs spectrogram = true (or a run-up)".into(),
            );
        }
        _ => {}
    }
    if view.residual && !settings.compare_healthy {
        return Err("[view] residual = true needs [settings] compare_healthy = true".into());
    }
    let highlight = match &view.highlight {
        None => None,
        Some(_) if settings.run_up => {
            return Err("[view] highlight: a run-up has no one frequency to mark".into());
        }
        Some(label) => {
            let gs = &setup.gear_set;
            let k = crate::mesh::faults::model_kinematics(
                gs,
                &setup.config.faults,
                settings.set_speed_rpm,
            );
            let max_hz = view.spectrum_max_hz.max(view.envelope_max_hz);
            // In the spectrum's span or the envelope's.
            let shown = |hz: f64| {
                (view.spectrum_min_hz..=view.spectrum_max_hz).contains(&hz)
                    || hz <= view.envelope_max_hz
            };
            let found = cursors(&k, max_hz)
                .into_iter()
                .find(|c| &c.label == label && shown(c.hz));
            Some(found.ok_or_else(|| {
                format!(
                    "[view] highlight = \"{label}\": no such cursor in the spectrum's {}-{} Hz or the envelope's 0-{} Hz at {} rpm (labels as the spectra show them: f_c, f_p, 2f_p, f_m, f_m+f_c, f_sf with a sun fault, f_rf with a ring fault)",
                    view.spectrum_min_hz,
                    view.spectrum_max_hz,
                    view.envelope_max_hz,
                    settings.set_speed_rpm
                )
            })?)
        }
    };
    Ok(Step {
        title: raw.title.clone(),
        text: raw.text.trim().to_string(),
        settings,
        view,
        highlight,
    })
}

/// A lesson open in the explorer and the step shown.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    /// The lesson.
    pub lesson: Lesson,
    /// The step shown, 0-based.
    pub step: usize,
}

impl Progress {
    /// The step shown.
    pub fn current(&self) -> &Step {
        &self.lesson.steps[self.step]
    }

    /// Whether a step follows this one.
    pub fn has_next(&self) -> bool {
        self.step + 1 < self.lesson.steps.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
title = "t"
summary = "s"
[settings]
preset = "yang2017"
breakage_size = 0.0
[[step]]
title = "one"
text = "look"
[[step]]
title = "two"
text = "again"
[step.settings]
breakage_size = 0.5
set_speed_rpm = 300
band_hz = "auto"
[step.view]
highlight = "f_m"
spectrum_max_hz = 1000
"#;

    #[test]
    fn steps_layer_the_lessons_keys_over_the_defaults() {
        let l = Lesson::parse(MINIMAL, "m").unwrap();
        assert_eq!(l.steps.len(), 2);
        let (a, b) = (&l.steps[0], &l.steps[1]);
        assert_eq!(a.settings.breakage_size, 0.0);
        assert_eq!(a.settings.set_speed_rpm, 237.0);
        assert_eq!(a.settings.band_hz, Some([1700.0, 2500.0]));
        assert_eq!(b.settings.breakage_size, 0.5);
        assert_eq!(b.settings.band_hz, None);
        assert_eq!(a.view, View::default());
        // f_m at 300 rpm is the model's mesh rate: yang2017's 96 f_c less 0.04 %
        // (379.0503 Hz at 237 rpm, `gearscope frequencies`).
        let h = b.highlight.as_ref().unwrap();
        assert_eq!(h.label, "f_m");
        assert!((h.hz - 379.0503 * 300.0 / 237.0).abs() < 1e-3, "{}", h.hz);
    }

    #[test]
    fn a_bad_step_is_named_with_its_value_and_range() {
        let bad = |from: &str, to: &str| {
            let text = MINIMAL.replace(from, to);
            Lesson::parse(&text, "m").unwrap_err().to_string()
        };
        let e = bad("set_speed_rpm = 300", "speed = 300");
        assert!(
            e.contains("step 2 (two)") && e.contains("unknown field `speed`"),
            "{e}"
        );
        let e = bad("breakage_size = 0.5", "breakage_size = 1.5");
        assert!(
            e.contains("breakage size p = 1.5") && e.contains("0 ..= 1"),
            "{e}"
        );
        let e = bad("highlight = \"f_m\"", "highlight = \"f_q\"");
        assert!(
            e.contains("highlight = \"f_q\"") && e.contains("no such cursor"),
            "{e}"
        );
        // A view enlarged must be one that is shown, by its name.
        let e = bad(
            "spectrum_max_hz = 1000",
            "spectrum_max_hz = 1000\nenlarge = \"tsa\"",
        );
        assert!(e.contains("enlarge = \"tsa\" needs tsa = true"), "{e}");
        let e = bad(
            "spectrum_max_hz = 1000",
            "spectrum_max_hz = 1000\nenlarge = \"fft\"",
        );
        assert!(
            e.contains("unknown variant `fft`") && e.contains("`envelope`"),
            "{e}"
        );
        let l = Lesson::parse(
            &MINIMAL.replace(
                "spectrum_max_hz = 1000",
                "spectrum_max_hz = 1000\nenlarge = \"envelope\"",
            ),
            "m",
        )
        .unwrap();
        assert_eq!(l.steps[1].view.enlarge, Some(Pane::Envelope));
        // 2 f_m = 960 Hz at 300 rpm lies in the 1000-Hz spectrum, 3 f_m does not.
        assert!(Lesson::parse(&MINIMAL.replace("\"f_m\"", "\"2f_m\""), "m").is_ok());
        let e = bad("\"f_m\"", "\"3f_m\"");
        assert!(e.contains("spectrum's 0-1000 Hz"), "{e}");
        // Nor one left of the spectrum's zoom (f_m = 479.8 Hz at 300 rpm; above the envelope's 100 Hz).
        let e = bad(
            "spectrum_max_hz = 1000",
            "spectrum_max_hz = 1000\nspectrum_min_hz = 500",
        );
        assert!(e.contains("no such cursor"), "{e}");
        let e = bad(
            "spectrum_max_hz = 1000",
            "spectrum_max_hz = 1000\nspectrum_min_hz = 1000",
        );
        assert!(e.contains("spectrum_min_hz = 1000"), "{e}");
        let e = bad("spectrum_max_hz = 1000", "spectrum_max_hz = 30000");
        assert!(
            e.contains("spectrum_max_hz = 30000") && e.contains("fs/2"),
            "{e}"
        );
        let e = bad("band_hz = \"auto\"", "band_hz = \"kurtogram\"");
        assert!(e.contains("\"auto\""), "{e}");
        let e = bad("band_hz = \"auto\"", "band_hz = [2500, 1700]");
        assert!(e.contains("lo < hi"), "{e}");
        let e = bad("spectrum_max_hz = 1000", "residual = true");
        assert!(e.contains("compare_healthy"), "{e}");
        // A playhead the run reaches; one past its stop time is never reached.
        let at = |t: &str| {
            MINIMAL.replace(
                "spectrum_max_hz = 1000",
                &format!("spectrum_max_hz = 1000\nplayhead_s = {t}"),
            )
        };
        let stopped = |t: &str| at(t).replace("band_hz = \"auto\"", "duration_s = 1.0");
        assert!(Lesson::parse(&at("2.0"), "m").is_ok());
        assert!(Lesson::parse(&stopped("0.9"), "m").is_ok());
        let e = Lesson::parse(&stopped("2.0"), "m").unwrap_err().to_string();
        assert!(
            e.contains("playhead_s = 2") && e.contains("duration_s"),
            "{e}"
        );
        let e = bad("[[step]]\ntitle = \"one\"", "[[step]]\nname = \"one\"");
        assert!(e.contains("lesson `m`") && e.contains("name"), "{e}");
        let e = Lesson::load("no-such").unwrap_err().to_string();
        assert!(
            e.contains("no-such") && e.contains("stiffness, broken-tooth"),
            "{e}"
        );
    }

    #[test]
    fn every_built_in_lesson_loads() {
        for (name, _) in BUILTIN {
            let l = Lesson::load(name).unwrap_or_else(|e| panic!("{e}"));
            assert!(l.steps.len() >= 2, "{name}: {} steps", l.steps.len());
        }
    }
}
