//! The explorer's modules import in one direction (issue 40 item 5): read from the
//! sources, `src/app/`'s modules form no import cycle, only the window (the eframe shell)
//! imports the explorer that owns the state, and no view (`panes/`, the toolbar, the
//! panels) imports a thread or the explorer.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module name of a file under `src/app/` (`panes/gear.rs` → `panes.gear`).
fn module_of(rel: &str) -> String {
    let rel = rel.trim_end_matches(".rs");
    match rel {
        "mod" => "app".into(),
        "panes/mod" => "panes".into(),
        r => r.replace('/', "."),
    }
}

/// The modules of `app` that `code` (a file's text, tests and comments cut) imports by
/// `super::…` or `crate::app::…`, resolved from module `me`.
fn imports(me: &str, code: &str, modules: &BTreeSet<String>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    // Each `super::` steps up from the module's own path (`panes.gear` → `panes` → app).
    let own: Vec<&str> = if me == "app" {
        vec![]
    } else {
        me.split('.').collect()
    };
    for (i, _) in code
        .match_indices("super::")
        .chain(code.match_indices("crate::app::"))
    {
        // Only the start of a path: `super::super::x` is read once, from its first.
        if code[..i].ends_with("super::") || code[..i].ends_with("crate::app::") {
            continue;
        }
        let mut rest = &code[i..];
        let base: Vec<&str> = if let Some(r) = rest.strip_prefix("crate::app::") {
            rest = r;
            vec![]
        } else {
            let mut b = own.clone();
            while let Some(r) = rest.strip_prefix("super::") {
                rest = r;
                b.pop();
            }
            b
        };
        let names: Vec<&str> = if let Some(r) = rest.strip_prefix('{') {
            let end = r.find('}').unwrap_or(r.len());
            r[..end]
                .split([',', ' ', '\n'])
                .filter(|s| !s.is_empty())
                .collect()
        } else {
            let end = rest
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            vec![&rest[..end]]
        };
        for n in names {
            let n = n.split("::").next().unwrap_or(n);
            let mut path = base.clone();
            path.push(n);
            let full = path.join(".");
            if modules.contains(&full) && full != me {
                out.insert(full);
            } else if n == "Explorer" {
                out.insert("explorer".into());
            }
        }
    }
    out
}

fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/app");
    let mut files = Vec::new();
    for dir in [root.clone(), root.join("panes")] {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "rs") {
                let rel = p
                    .strip_prefix(&root)
                    .unwrap()
                    .to_string_lossy()
                    .into_owned();
                files.push((rel, std::fs::read_to_string(&p).unwrap()));
            }
        }
    }
    let modules: BTreeSet<String> = files.iter().map(|(r, _)| module_of(r)).collect();
    files
        .iter()
        .map(|(rel, text)| {
            let me = module_of(rel);
            let code: String = text
                .split("#[cfg(test)]")
                .next()
                .unwrap()
                .lines()
                .map(|l| l.split("//").next().unwrap_or(""))
                .collect::<Vec<_>>()
                .join("\n");
            let deps = if me == "app" {
                // The folder's index declares and re-exports: it owns, it does not import.
                BTreeSet::new()
            } else {
                imports(&me, &code, &modules)
            };
            (me, deps)
        })
        .collect()
}

/// A cycle through `start`, if one exists (depth-first).
fn cycle_from(g: &BTreeMap<String, BTreeSet<String>>, start: &str) -> Option<Vec<String>> {
    fn walk(
        g: &BTreeMap<String, BTreeSet<String>>,
        at: &str,
        start: &str,
        path: &mut Vec<String>,
        seen: &mut BTreeSet<String>,
    ) -> bool {
        for next in g.get(at).into_iter().flatten() {
            if next == start {
                return true;
            }
            if seen.insert(next.clone()) {
                path.push(next.clone());
                if walk(g, next, start, path, seen) {
                    return true;
                }
                path.pop();
            }
        }
        false
    }
    let mut path = vec![start.to_string()];
    walk(g, start, start, &mut path, &mut BTreeSet::new()).then_some(path)
}

#[test]
fn the_app_modules_import_in_one_direction() {
    let g = graph();
    // The reader sees the imports it should (it can fail): the window imports the
    // explorer, a pane the state, the explorer the threads.
    assert!(g["window"].contains("explorer"), "{:?}", g["window"]);
    assert!(g["panes.gear"].contains("state"), "{:?}", g["panes.gear"]);
    assert!(g["explorer"].contains("threads"), "{:?}", g["explorer"]);
    assert!(
        g["control_panel"].contains("facts"),
        "{:?}",
        g["control_panel"]
    );
    for m in g.keys() {
        if let Some(c) = cycle_from(&g, m) {
            panic!("an import cycle: {}", c.join(" → "));
        }
    }
    let importers: Vec<&String> = g
        .iter()
        .filter(|(m, d)| d.contains("explorer") && m.as_str() != "window")
        .map(|(m, _)| m)
        .collect();
    assert!(importers.is_empty(), "import the explorer: {importers:?}");
    let views = g.keys().filter(|m| {
        m.starts_with("panes")
            || ["toolbar", "control_panel", "lesson_panel", "layout"].contains(&m.as_str())
    });
    for v in views {
        // The threads' messages (a batch's halt, a check's status) are data a view may
        // name; the threads themselves are the explorer's.
        assert!(
            !g[v].contains("threads"),
            "the view {v} imports the threads"
        );
    }
}
