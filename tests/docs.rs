//! The documentation checked as a user would read it (issue 43): every relative link of
//! the README, ARCHITECTURE.md, docs/performance.md and the guide (`docs/guide/src/`)
//! names a file of the repository (and, with `#anchor`, a heading of it); the documents and
//! the sources refer to nothing outside the repository; and every fenced block opened
//! with ```` ```sh test ```` runs as written, the blocks of one page in order in one
//! scratch folder, with this build's `gearscope` first on `PATH`.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The Markdown documents the checks read: the three top-level ones and the guide's pages.
fn documents() -> Vec<PathBuf> {
    let mut docs = vec![
        root().join("README.md"),
        root().join("ARCHITECTURE.md"),
        root().join("docs/performance.md"),
    ];
    let mut pages: Vec<PathBuf> = std::fs::read_dir(root().join("docs/guide/src"))
        .expect("docs/guide/src exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    pages.sort();
    docs.extend(pages);
    docs
}

/// The lines of `text` outside fenced code blocks (links inside code are not links).
fn prose_lines(text: &str) -> Vec<(usize, &str)> {
    let mut fenced = false;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if !fenced {
            out.push((i + 1, line));
        }
    }
    out
}

/// The targets of the inline links `[text](target)` and images `![alt](target)` of a line,
/// code spans (between backticks) left out.
fn link_targets(line: &str) -> Vec<String> {
    let mut plain = String::new();
    let mut in_code = false;
    for c in line.chars() {
        if c == '`' {
            in_code = !in_code;
        } else if !in_code {
            plain.push(c);
        }
    }
    let mut targets = Vec::new();
    let mut rest = plain.as_str();
    while let Some(i) = rest.find("](") {
        let after = &rest[i + 2..];
        let Some(end) = after.find(')') else { break };
        // A title after the target (`(file.md "title")`) is not part of it.
        let target = after[..end].split_whitespace().next().unwrap_or("");
        targets.push(target.to_string());
        rest = &after[end..];
    }
    targets
}

/// A heading's anchor as mdBook and GitHub write it: lower case, letters, digits, `-` and
/// `_` kept, spaces to `-`, everything else dropped.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a Markdown file's headings (outside code blocks).
fn anchors(text: &str) -> BTreeSet<String> {
    prose_lines(text)
        .into_iter()
        .filter_map(|(_, l)| {
            let t = l.trim_start();
            t.starts_with('#')
                .then(|| slug(t.trim_start_matches('#').replace('`', "").as_str()))
        })
        .collect()
}

#[test]
fn the_slug_is_the_one_mdbook_writes() {
    // mdBook's `normalize_id`: "Model validity" → model-validity, punctuation dropped.
    assert_eq!(slug("Model validity"), "model-validity");
    assert_eq!(
        slug("Sensors, sampling and speed profiles"),
        "sensors-sampling-and-speed-profiles"
    );
    assert_eq!(slug("§ 15. Discrete scheme"), "-15-discrete-scheme");
    assert_eq!(
        link_targets("see [a](a.md#x) and `[b](no.md)` and ![p](p.png \"t\")"),
        ["a.md#x", "p.png"]
    );
}

#[test]
fn every_relative_link_names_a_file_and_heading_of_the_repository() {
    let mut broken = Vec::new();
    let mut checked = 0;
    // Each linked Markdown file's headings, read once.
    let mut headings = std::collections::BTreeMap::<PathBuf, BTreeSet<String>>::new();
    for doc in documents() {
        let text = std::fs::read_to_string(&doc).unwrap();
        let dir = doc.parent().unwrap();
        for (n, line) in prose_lines(&text) {
            for target in link_targets(line) {
                if target.is_empty()
                    || target.starts_with("http://")
                    || target.starts_with("https://")
                    || target.starts_with("mailto:")
                {
                    continue;
                }
                checked += 1;
                let (file, anchor) = match target.split_once('#') {
                    Some((f, a)) => (f, Some(a)),
                    None => (target.as_str(), None),
                };
                let path = if file.is_empty() {
                    doc.clone()
                } else {
                    dir.join(file)
                };
                let place = format!("{}:{n}: {target}", doc.display());
                if !path.exists() {
                    broken.push(format!("{place} (no file {})", path.display()));
                    continue;
                }
                if let Some(a) = anchor
                    && path.extension().is_some_and(|x| x == "md")
                {
                    let known = headings
                        .entry(path.clone())
                        .or_insert_with(|| anchors(&std::fs::read_to_string(&path).unwrap()));
                    if !known.contains(a) {
                        broken.push(format!("{place} (no heading #{a})"));
                    }
                }
            }
        }
    }
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
    // The guide links its chapters to each other: hundreds of links, not a handful.
    assert!(checked > 100, "only {checked} links checked");
}

/// Every page of the guide is in its table of contents (a page left out is never built).
#[test]
fn every_guide_page_is_in_the_summary() {
    let src = root().join("docs/guide/src");
    let summary = std::fs::read_to_string(src.join("SUMMARY.md")).unwrap();
    let listed: BTreeSet<String> = prose_lines(&summary)
        .into_iter()
        .flat_map(|(_, l)| link_targets(l))
        .collect();
    for doc in documents() {
        if doc.parent() != Some(src.as_path()) {
            continue;
        }
        let name = doc.file_name().unwrap().to_str().unwrap().to_string();
        if name != "SUMMARY.md" {
            assert!(listed.contains(&name), "{name} is not in SUMMARY.md");
        }
    }
}

/// What a user who clones the repository does not have: the steering folder beside it.
const OUTSIDE: [&str; 5] = [
    "../shared",
    "model-notes",
    "fault-notes",
    "realism-notes",
    "shared/paper",
];

fn files_below(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files_below(&p, out);
        } else {
            out.push(p);
        }
    }
}

#[test]
fn nothing_refers_outside_the_repository() {
    let mut files = documents();
    for dir in [
        "src",
        "assets/presets",
        "scripts",
        "benches",
        "docs/reproduction",
    ] {
        files_below(&root().join(dir), &mut files);
    }
    files.retain(|p| {
        p.extension().is_some_and(|x| {
            ["rs", "md", "toml", "sh", "sbatch", "py"].contains(&x.to_str().unwrap())
        })
    });
    assert!(files.len() > 100, "only {} files read", files.len());
    let mut found = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for (n, line) in text.lines().enumerate() {
            for word in OUTSIDE {
                if line.contains(word) {
                    found.push(format!("{}:{}: {word}", f.display(), n + 1));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "outside references:\n{}",
        found.join("\n")
    );
}

/// The fenced blocks of `text` opened with ```` ```sh test ````, each as (line, script).
fn runnable_blocks(text: &str) -> Vec<(usize, String)> {
    let mut blocks = Vec::new();
    let mut current: Option<(usize, String)> = None;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        match current.take() {
            None if t == "```sh test" => current = Some((i + 1, String::new())),
            None => {}
            Some(b) if t == "```" => blocks.push(b),
            Some((n, mut s)) => {
                s.push_str(line);
                s.push('\n');
                current = Some((n, s));
            }
        }
    }
    blocks
}

#[test]
fn the_documents_commands_run_as_written() {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_gearscope"));
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut ran = 0;
    for doc in documents() {
        let text = std::fs::read_to_string(&doc).unwrap();
        let blocks = runnable_blocks(&text);
        if blocks.is_empty() {
            continue;
        }
        let dir = tempfile::tempdir().unwrap();
        for (line, script) in blocks {
            let o = Command::new("bash")
                .args(["-euo", "pipefail", "-c", &script])
                .current_dir(dir.path())
                .env("PATH", &path)
                .output()
                .expect("bash runs");
            assert!(
                o.status.success(),
                "{}:{line}: the block exited {:?}\n{script}\nstderr:\n{}",
                doc.display(),
                o.status.code(),
                String::from_utf8_lossy(&o.stderr)
            );
            ran += 1;
        }
    }
    // The tour, the commands chapter and the chapters' examples: a few dozen blocks.
    assert!(ran >= 10, "only {ran} runnable blocks");
}
