//! A `simulate` or `sweep` CSV read into a [`Table`]: one series per column (numbers, or
//! texts where a cell is not a number, e.g. `verdict` and `fault`), rows keyed by `time_s`
//! or `index` when the file has that column, else by row number; the `# name: value`
//! comment lines (a sweep's settings, grid and shard) as run parameters, `# failed:` lines
//! as a series of their own.

use std::path::Path;

use super::{CompareError, Series, Table};

/// Columns that key the rows, in order of preference.
const KEY_COLUMNS: [&str; 2] = ["time_s", "index"];

/// Splits one CSV line into cells (RFC 4180 quoting: `"a,b"` is one cell, `""` a quote).
fn cells(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cell)),
            c => cell.push(c),
        }
    }
    out.push(cell);
    out
}

/// Reads `path`.
pub fn read(path: &Path) -> Result<Table, CompareError> {
    let name = path.display().to_string();
    let unreadable = |reason: String| CompareError::Unreadable {
        path: name.clone(),
        reason,
    };
    let text = std::fs::read_to_string(path).map_err(|e| unreadable(e.to_string()))?;
    let mut table = Table::new(&name, "CSV");
    let mut header: Option<Vec<String>> = None;
    let mut key_col = None;
    let mut failures = Series::new("row", false);
    for (n, line) in text.lines().enumerate() {
        let line = line.trim_end_matches('\r');
        if let Some(comment) = line.strip_prefix('#') {
            comment_parameters(comment.trim(), &mut table, &mut failures);
            continue;
        }
        if line.trim().is_empty() {
            continue;
        }
        let row = cells(line);
        let Some(columns) = &header else {
            key_col = KEY_COLUMNS
                .iter()
                .find_map(|k| row.iter().position(|c| c.trim() == *k));
            header = Some(row.iter().map(|c| c.trim().to_string()).collect());
            continue;
        };
        if row.len() != columns.len() {
            return Err(unreadable(format!(
                "line {}: {} cells, the header has {}",
                n + 1,
                row.len(),
                columns.len()
            )));
        }
        let number = |c: &str| -> Option<f64> {
            let c = c.trim();
            if c.is_empty() {
                Some(f64::NAN)
            } else {
                c.parse().ok()
            }
        };
        let r = table.series.values().next().map_or(0, Series::rows);
        let key = key_col.and_then(|k| number(&row[k])).unwrap_or(r as f64);
        let key_name = key_col.map_or("row", |k| columns[k].as_str());
        for (column, cell) in columns.iter().zip(&row) {
            let s = table
                .series
                .entry(("csv".to_string(), column.clone()))
                .or_insert_with(|| Series::new(key_name, key_col.is_some()));
            match number(cell) {
                Some(v) => s.push_row(key, &[v]),
                None => {
                    s.texts.push((s.rows(), cell.trim().to_string()));
                    s.end_row(key);
                }
            }
        }
    }
    if header.is_none() {
        return Err(unreadable(
            "no header line (a CSV of gearscope simulate or sweep)".into(),
        ));
    }
    if !failures.texts.is_empty() {
        table
            .series
            .insert(("csv".to_string(), "# failed".to_string()), failures);
    }
    table.validity = verdict_counts(&table);
    Ok(table)
}

/// `# name: k=v k=v` gives parameters k; `# name: text` gives parameter name;
/// `# failed: …` goes to `failures`; a line without a colon is a parameter of its own
/// (`# gearscope-sweep v3`: the format).
fn comment_parameters(comment: &str, table: &mut Table, failures: &mut Series) {
    match comment.split_once(':') {
        Some(("failed", rest)) => {
            failures
                .texts
                .push((failures.rows(), rest.trim().to_string()));
            failures.end_row(failures.rows() as f64);
        }
        Some((name, rest)) => {
            let rest = rest.trim();
            let pairs: Vec<(&str, &str)> = rest
                .split_whitespace()
                .filter_map(|t| t.split_once('='))
                .collect();
            if !pairs.is_empty() && pairs.len() == rest.split_whitespace().count() {
                for (k, v) in pairs {
                    table.parameters.insert(k.to_string(), v.to_string());
                }
            } else {
                table
                    .parameters
                    .insert(name.trim().to_string(), rest.to_string());
            }
        }
        None => {
            table
                .parameters
                .insert("format".to_string(), comment.to_string());
        }
    }
}

/// "valid N, warning N, invalid N" from a `verdict` column.
fn verdict_counts(table: &Table) -> Option<String> {
    let s = table
        .series
        .get(&("csv".to_string(), "verdict".to_string()))?;
    let count = |v: &str| s.texts.iter().filter(|t| t.1 == v).count();
    Some(format!(
        "valid {}, warning {}, invalid {}",
        count("valid"),
        count("warning"),
        count("invalid")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_cells_keep_their_commas() {
        assert_eq!(
            cells("1,\"break@planet1#1,size=0\",x"),
            vec!["1", "break@planet1#1,size=0", "x"]
        );
        assert_eq!(cells("\"a \"\"b\"\"\""), vec!["a \"b\""]);
    }

    #[test]
    fn a_sweep_file_reads_into_parameters_and_series() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.csv");
        std::fs::write(
            &p,
            "# gearscope-sweep v3\n# settings: preset=yang2017 contact=linear\n# shard: 0/1\nindex,rms,verdict,fault\n0,1.5,valid,\"a,b\"\n1,NaN,warning,c\n# failed: index=2 breakage=1 speed_rpm=77 error=diverged\n",
        )
        .unwrap();
        let t = read(&p).unwrap();
        assert_eq!(t.parameters["preset"], "yang2017");
        assert_eq!(t.parameters["shard"], "0/1");
        assert_eq!(t.parameters["format"], "gearscope-sweep v3");
        let rms = &t.series[&("csv".to_string(), "rms".to_string())];
        assert_eq!(rms.keys, vec![0.0, 1.0]);
        assert_eq!(rms.values[0], 1.5);
        assert!(rms.values[1].is_nan());
        let fault = &t.series[&("csv".to_string(), "fault".to_string())];
        assert_eq!(fault.texts[0], (0, "a,b".to_string()));
        assert_eq!(t.validity.as_deref(), Some("valid 1, warning 1, invalid 0"));
        assert_eq!(
            t.series[&("csv".to_string(), "# failed".to_string())]
                .texts
                .len(),
            1
        );
    }

    #[test]
    fn a_ragged_row_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.csv");
        std::fs::write(&p, "time_s,x\n0,1\n1\n").unwrap();
        let e = read(&p).unwrap_err().to_string();
        assert!(e.contains("line 3: 1 cells, the header has 2"), "{e}");
    }
}
