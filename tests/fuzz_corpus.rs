//! The fuzz targets (`gearscope::fuzz`) on the committed seed corpus and on every input
//! that crashed a target so far (`fuzz/corpus/TARGET/`, `fuzz/crashes/TARGET/`): each
//! must return, not panic. The fuzzing itself is scripts/fuzz.sh.

use std::path::Path;

fn inputs(dir: &Path) -> Vec<std::path::PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<_> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

#[test]
fn every_target_survives_its_corpus_and_past_crashes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    for (name, body) in gearscope::fuzz::TARGETS {
        let seeds = inputs(&root.join("corpus").join(name));
        // Every target has seeds: a fuzzer without them starts from nothing.
        assert!(seeds.len() >= 2, "{name}: {} seeds", seeds.len());
        for input in seeds
            .iter()
            .chain(&inputs(&root.join("crashes").join(name)))
        {
            let data = std::fs::read(input).unwrap();
            let outcome = std::panic::catch_unwind(|| body(&data));
            assert!(outcome.is_ok(), "{name} panicked on {}", input.display());
        }
        // The readers that take a path get a scratch file of this process: each must be
        // gone when its target returns (fuzzing runs millions of inputs, in many
        // processes). Checked here, not in a test of its own: tests of one binary run in
        // parallel, in one process.
        let left = scratch_files();
        assert!(
            left.is_empty(),
            "{name} left {left:?} in the temporary folder"
        );
    }
}

/// This process's files in the temporary folder named as `gearscope::fuzz` names them.
fn scratch_files() -> Vec<String> {
    let prefix = format!("gearscope-fuzz-{}-", std::process::id());
    std::fs::read_dir(std::env::temp_dir())
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|f| f.starts_with(&prefix))
        .collect()
}
