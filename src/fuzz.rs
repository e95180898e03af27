//! The fuzz targets' bodies: each takes arbitrary bytes and runs one of gearscope's input
//! paths on them, returning normally whatever the input (a rejection is an `Err`, never a
//! panic). `fuzz/` runs them under AFL++ (`cargo afl`, stable Rust; the guide's chapter *Fuzzing*, docs/guide/src/fuzzing.md);
//! `tests/fuzz_corpus.rs` replays the committed seed corpus and every crash found so far.

use std::path::{Path, PathBuf};

use crate::gearset::GearSet;
use crate::gearset::errors::ManufacturingError;
use crate::io::{Selection, read_signal};
use crate::mesh::{Fault, MeshModel, faults};
use crate::signal::options::{parse_band, parse_list, parse_span};

/// A target: its name (the corpus folder) and its body.
pub type Target = (&'static str, fn(&[u8]));

/// Every target.
pub const TARGETS: [Target; 6] = [
    ("preset", preset),
    ("wav", wav),
    ("csv", csv),
    ("sweep_file", sweep_file),
    ("fault_spec", fault_spec),
    ("options", options),
];

/// A file of this process for the readers that take a path, removed when dropped: a
/// fuzzer runs millions of inputs in many processes, and the files must not pile up in
/// the temporary folder (`name` tells a target's files apart).
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str, data: &[u8]) -> Self {
        let path =
            std::env::temp_dir().join(format!("gearscope-fuzz-{}-{name}", std::process::id()));
        std::fs::write(&path, data).expect("the temporary folder is writable");
        Self(path)
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        // Nothing to do if it is gone already.
        let _ = std::fs::remove_file(&self.0);
    }
}

/// A preset TOML: parsed and validated ([`GearSet::from_toml`]).
pub fn preset(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = GearSet::from_toml(text, "fuzz");
    }
}

/// A WAV file ([`read_signal`]); the first byte picks the channel (0: the default).
pub fn wav(data: &[u8]) {
    let Some((&ch, rest)) = data.split_first() else {
        return;
    };
    let path = Scratch::new("in.wav", rest);
    let sel = Selection {
        channel: (ch % 4 != 0).then_some(usize::from(ch % 4)),
        column: None,
    };
    let _ = read_signal(&path, &sel);
}

/// A CSV signal file ([`read_signal`]), with the default column and with a named one.
pub fn csv(data: &[u8]) {
    let path = Scratch::new("in.csv", data);
    let _ = read_signal(&path, &Selection::default());
    let named = Selection {
        channel: None,
        column: Some("signal_m_per_s2".into()),
    };
    let _ = read_signal(&path, &named);
}

/// Two sweep files (the input split at its first NUL byte), each read, then merged
/// ([`crate::sweep::read_csv`], [`crate::sweep::merge`]'s checks).
pub fn sweep_file(data: &[u8]) {
    let (a, b) = match data.iter().position(|&x| x == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, data),
    };
    let (pa, pb) = (Scratch::new("a.csv", a), Scratch::new("b.csv", b));
    let (Ok(fa), Ok(fb)) = (crate::sweep::read_csv(&pa), crate::sweep::read_csv(&pb)) else {
        return;
    };
    let _ = crate::sweep::merge(&[("a".into(), fa), ("b".into(), fb)]);
}

/// A fault spec ([`Fault::parse`]), then checked against the paper's gear set and built
/// into its mesh model; and the same text as a manufacturing error's spec
/// ([`ManufacturingError::parse`]), its excitation tabulated, with tooth friction on (the
/// spec parsers share `gearset::spec_keys`, so one target covers both).
pub fn fault_spec(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let gs = paper_gear_set();
    if let Ok(fault) = Fault::parse(text)
        && faults::check_all(std::slice::from_ref(&fault), gs).is_ok()
    {
        let _ = MeshModel::new(gs, &[fault]);
    }
    if let Ok(error) = ManufacturingError::parse(text, gs) {
        let mut gs = gs.clone();
        gs.errors.push(error);
        gs.friction.coeff = 0.06;
        let _ = MeshModel::healthy(&gs);
    }
}

/// The paper's gear set, loaded once per process.
fn paper_gear_set() -> &'static GearSet {
    static GS: std::sync::OnceLock<GearSet> = std::sync::OnceLock::new();
    GS.get_or_init(|| GearSet::load("yang2017").expect("the built-in preset loads"))
}

/// The --band, --window and list parsers ([`crate::signal::options`]), each on the text.
pub fn options(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = parse_band(text);
        let _ = parse_span(text);
        let _ = parse_list(text);
        let _ = crate::dynamics::SpeedProfile::parse(text);
    }
}
