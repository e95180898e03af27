//! An `.rrd` recording read into a [`Table`] with Rerun's dataframe API
//! (`rerun::dataframe::QueryEngine`): one series per entity and component, its rows on
//! the entity's timeline (`sim_time` first; the wall-clock `log_time` and `log_tick`, which
//! Rerun's own comparison ignores, only when nothing else carries the entity), and its
//! static data as one more row.
//!
//! Every value of a component is compared: its Arrow array is flattened to numbers
//! (floats, integers, booleans, bytes, colours) and texts (strings), element by element,
//! fields in order. The recording's properties (`/__properties`: the start time, the wall
//! clock) are left out, as `rerun rrd compare` leaves their start time out.

use std::collections::BTreeMap;
use std::path::Path;

use rerun::dataframe::external::re_chunk_store::{ColumnDescriptor, StaticColumnSelection};
use rerun::dataframe::external::re_log_types::TimeType;
use rerun::dataframe::{
    ChunkStoreConfig, EntityPathFilter, QueryEngine, QueryExpression, StorageEngine, TimelineName,
    ViewContentsSelector,
};
use rerun::external::arrow::array::{Array, AsArray};
use rerun::external::arrow::datatypes::{self as dt, DataType};

use super::{CompareError, Series, Table};

type Engine = QueryEngine<StorageEngine>;

/// Timelines whose values are the wall clock or a log counter: used only when an entity
/// has no other, and then not compared.
const CLOCK_TIMELINES: [&str; 2] = ["log_tick", "log_time"];

/// The Rerun version that wrote `path`, from the stream header (`RRF2` and the version
/// bytes major, minor, patch).
pub fn rerun_version(path: &Path) -> Result<String, CompareError> {
    use std::io::Read;
    let unreadable = |reason: String| CompareError::Unreadable {
        path: path.display().to_string(),
        reason,
    };
    let mut head = [0u8; 8];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .map_err(|e| unreadable(e.to_string()))?;
    if &head[..4] != b"RRF2" {
        return Err(unreadable(format!(
            "not a Rerun recording of a supported format (starts with {:?}, expected \"RRF2\")",
            String::from_utf8_lossy(&head[..4])
        )));
    }
    Ok(format!("Rerun {}.{}.{}", head[4], head[5], head[6]))
}

/// Reads the one data recording of `path`.
pub fn read(path: &Path) -> Result<Table, CompareError> {
    let format = rerun_version(path)?;
    let unreadable = |reason: String| CompareError::Unreadable {
        path: path.display().to_string(),
        reason,
    };
    let engines = QueryEngine::from_rrd_filepath(&ChunkStoreConfig::ALL_DISABLED, path)
        .map_err(|e| unreadable(format!("{e:#}")))?;
    let mut recordings: Vec<Engine> = engines
        .into_iter()
        .filter(|(id, _)| id.is_recording())
        .map(|(_, e)| e)
        .collect();
    let engine = match recordings.len() {
        1 => recordings.remove(0),
        n => return Err(unreadable(format!("{n} data recordings, expected 1"))),
    };
    let mut table = Table::new(&path.display().to_string(), &format);
    let timelines = ordered_timelines(&engine);
    let all = EntityPathFilter::parse_strict("/**").map_err(|e| unreadable(e.to_string()))?;
    let entities: Vec<_> = engine.iter_entity_paths_sorted(&all).collect();
    for entity in entities {
        if entity.is_reserved() {
            continue; // `/__properties`: the wall-clock start time
        }
        let name = entity.to_string();
        let contents = || {
            let mut c = BTreeMap::new();
            c.insert(entity.clone(), None);
            Some(ViewContentsSelector(c))
        };
        // Temporal rows, on the first timeline that has any.
        for (timeline, typ) in &timelines {
            let query = QueryExpression {
                view_contents: contents(),
                filtered_index: Some(*timeline),
                include_static_columns: StaticColumnSelection::NonStaticOnly,
                ..Default::default()
            };
            let found = read_query(&engine, query, Some((timeline, *typ)), &name, &mut table);
            if found > 0 {
                break;
            }
        }
        // Static data: one row, key 0.
        let query = QueryExpression {
            view_contents: contents(),
            filtered_index: None,
            include_static_columns: StaticColumnSelection::StaticOnly,
            ..Default::default()
        };
        read_query(&engine, query, None, &name, &mut table);
    }
    // A column with no logged row at all is not a series.
    table.series.retain(|_, s| s.rows() > 0);
    read_run_documents(&mut table);
    Ok(table)
}

/// The recording's timelines: `sim_time` first, then the others by name, the clock
/// timelines last.
fn ordered_timelines(engine: &Engine) -> Vec<(TimelineName, TimeType)> {
    let mut t: Vec<(TimelineName, TimeType)> = engine
        .schema()
        .indices
        .iter()
        .map(|i| (i.timeline_name(), i.timeline().typ()))
        .collect();
    let rank = |n: &TimelineName| -> (u8, String) {
        let s = n.as_str();
        let r = if s == crate::record::TIMELINE {
            0
        } else if CLOCK_TIMELINES.contains(&s) {
            2
        } else {
            1
        };
        (r, s.to_string())
    };
    t.sort_by_key(|(n, _)| rank(n));
    t.dedup_by_key(|(n, _)| *n);
    t
}

/// Runs `query` and appends its component columns to `table` as series named
/// `(entity, component)` (a static column as `component (static)`); returns the rows read.
fn read_query(
    engine: &Engine,
    query: QueryExpression,
    timeline: Option<(&TimelineName, TimeType)>,
    entity: &str,
    table: &mut Table,
) -> usize {
    let mut handle = engine.query(query);
    let contents: Vec<(usize, ColumnDescriptor)> = handle.selected_contents().to_vec();
    // The filtered timeline's column (the others are there too).
    let time_col = timeline.and_then(|(name, _)| {
        contents
            .iter()
            .position(|(_, c)| matches!(c, ColumnDescriptor::Time(t) if t.timeline_name() == *name))
    });
    let components: Vec<(usize, String)> = contents
        .iter()
        .enumerate()
        .filter_map(|(i, (_, c))| match c {
            ColumnDescriptor::Component(c) => Some((i, c.component.to_string())),
            _ => None,
        })
        .collect();
    if components.is_empty() {
        return 0;
    }
    let (key_name, key_scale, key_compared) = match timeline {
        Some((name, typ)) => (
            name.as_str().to_string(),
            if typ == TimeType::DurationNs {
                1e-9
            } else {
                1.0
            },
            !CLOCK_TIMELINES.contains(&name.as_str()),
        ),
        None => ("static".to_string(), 1.0, false),
    };
    let mut rows = 0;
    loop {
        // Rows in bulk (the row-batch iterator yields one row at a time: 10× slower).
        let out = handle.next_n_rows(1 << 16, 1 << 28);
        if out.num_rows == 0 {
            break;
        }
        let columns = out.columns;
        let keys: Vec<f64> = match time_col {
            Some(t) => time_values(columns[t].as_ref(), key_scale),
            None => vec![0.0; out.num_rows],
        };
        for (col, component) in &components {
            let name = if timeline.is_some() {
                component.clone()
            } else {
                format!("{component} (static)")
            };
            let series = table
                .series
                .entry((entity.to_string(), name))
                .or_insert_with(|| Series::new(&key_name, key_compared));
            let array = &columns[*col];
            let Some(list) = array.as_list_opt::<i32>() else {
                continue;
            };
            // Scalars and other lists of f64: read the values buffer directly (the
            // general path below slices an array per row: 10× slower on long series).
            if let Some(values) = list.values().as_primitive_opt::<dt::Float64Type>() {
                let offsets = list.value_offsets();
                for (row, &key) in keys.iter().enumerate() {
                    if list.is_null(row) {
                        continue;
                    }
                    let (a, b) = (offsets[row] as usize, offsets[row + 1] as usize);
                    series.values.extend((a..b).map(|i| {
                        if values.is_null(i) {
                            f64::NAN
                        } else {
                            values.value(i)
                        }
                    }));
                    series.end_row(key);
                }
                continue;
            }
            for (row, &key) in keys.iter().enumerate() {
                if list.is_null(row) {
                    continue; // this component not logged at this index value
                }
                let cell = list.value(row);
                let r = series.rows();
                flatten(cell.as_ref(), &mut series.values, &mut series.texts, r);
                series.end_row(key);
            }
        }
        rows += out.num_rows;
    }
    rows
}

/// A time column's values as f64, times `scale` (1e-9 for durations in ns).
fn time_values(a: &dyn Array, scale: f64) -> Vec<f64> {
    let ints = rerun::external::arrow::compute::cast(a, &DataType::Int64)
        .ok()
        .map(|c| {
            let p = c.as_primitive::<dt::Int64Type>();
            (0..p.len())
                .map(|i| {
                    if p.is_null(i) {
                        f64::NAN
                    } else {
                        p.value(i) as f64 * scale
                    }
                })
                .collect()
        });
    ints.unwrap_or_else(|| vec![f64::NAN; a.len()])
}

/// Appends every number of `a` to `values` and every string to `texts` (with `row`),
/// element by element; nulls become NaN.
fn flatten(a: &dyn Array, values: &mut Vec<f64>, texts: &mut Vec<(usize, String)>, row: usize) {
    macro_rules! numbers {
        ($t:ty) => {{
            let p = a.as_primitive::<$t>();
            for i in 0..p.len() {
                values.push(if p.is_null(i) {
                    f64::NAN
                } else {
                    p.value(i) as f64
                });
            }
        }};
    }
    match a.data_type() {
        DataType::Float64 => numbers!(dt::Float64Type),
        DataType::Float32 => numbers!(dt::Float32Type),
        DataType::Float16 => {
            let p = a.as_primitive::<dt::Float16Type>();
            values.extend((0..p.len()).map(|i| f64::from(p.value(i).to_f32())));
        }
        DataType::Int8 => numbers!(dt::Int8Type),
        DataType::Int16 => numbers!(dt::Int16Type),
        DataType::Int32 => numbers!(dt::Int32Type),
        DataType::Int64 => numbers!(dt::Int64Type),
        DataType::UInt8 => numbers!(dt::UInt8Type),
        DataType::UInt16 => numbers!(dt::UInt16Type),
        DataType::UInt32 => numbers!(dt::UInt32Type),
        DataType::UInt64 => numbers!(dt::UInt64Type),
        DataType::Boolean => {
            let b = a.as_boolean();
            values.extend((0..b.len()).map(|i| f64::from(u8::from(b.value(i)))));
        }
        DataType::Utf8 => {
            let s = a.as_string::<i32>();
            texts.extend((0..s.len()).map(|i| (row, s.value(i).to_string())));
        }
        DataType::LargeUtf8 => {
            let s = a.as_string::<i64>();
            texts.extend((0..s.len()).map(|i| (row, s.value(i).to_string())));
        }
        DataType::Binary => {
            let b = a.as_binary::<i32>();
            for i in 0..b.len() {
                values.extend(b.value(i).iter().map(|&x| f64::from(x)));
            }
        }
        DataType::LargeBinary => {
            let b = a.as_binary::<i64>();
            for i in 0..b.len() {
                values.extend(b.value(i).iter().map(|&x| f64::from(x)));
            }
        }
        DataType::List(_) => {
            let l = a.as_list::<i32>();
            for i in 0..l.len() {
                if !l.is_null(i) {
                    flatten(l.value(i).as_ref(), values, texts, row);
                }
            }
        }
        DataType::LargeList(_) => {
            let l = a.as_list::<i64>();
            for i in 0..l.len() {
                if !l.is_null(i) {
                    flatten(l.value(i).as_ref(), values, texts, row);
                }
            }
        }
        DataType::FixedSizeList(_, _) => {
            flatten(a.as_fixed_size_list().values().as_ref(), values, texts, row);
        }
        DataType::Struct(_) => {
            let s = a.as_struct();
            for i in 0..s.len() {
                for c in s.columns() {
                    flatten(c.slice(i, 1).as_ref(), values, texts, row);
                }
            }
        }
        DataType::Union(_, _) => {
            let u = a.as_union();
            for i in 0..u.len() {
                values.push(f64::from(u.type_id(i)));
                flatten(u.value(i).as_ref(), values, texts, row);
            }
        }
        DataType::Null => values.extend(std::iter::repeat_n(f64::NAN, a.len())),
        other => texts.push((row, format!("(a value of type {other} not compared)"))),
    }
}

/// The run parameters (`run/parameters`: the two-column rows of its table) and the
/// validity verdict (`run/validity`'s heading, or `run/status`) of a gearscope recording.
fn read_run_documents(table: &mut Table) {
    let text = |entity: &str| {
        table
            .series
            .iter()
            .find(|((e, c), _)| e == entity && c.starts_with("TextDocument:text"))
            .and_then(|(_, s)| s.texts.first())
            .map(|t| t.1.clone())
    };
    if let Some(md) = text("/run/parameters") {
        table.parameters = markdown_settings(&md);
    }
    table.validity = text("/run/validity")
        .and_then(|md| {
            let rest = md.split("## Validity: **").nth(1)?;
            Some(rest.split("**").next()?.to_string())
        })
        .or_else(|| {
            let md = text("/run/status")?;
            let rest = md.split("validity: ").nth(1)?;
            Some(rest.trim_end_matches('*').trim().to_string())
        });
}

/// The `| name | value |` rows of a Markdown document (header and rule rows skipped).
pub fn markdown_settings(md: &str) -> BTreeMap<String, String> {
    md.lines()
        .filter_map(|l| {
            let cells: Vec<&str> = l
                .trim()
                .strip_prefix('|')?
                .strip_suffix('|')?
                .split('|')
                .collect();
            let [name, value] = cells[..] else {
                return None;
            };
            let (name, value) = (name.trim(), value.trim());
            (name != "setting" && !name.starts_with("---"))
                .then(|| (name.to_string(), value.to_string()))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_are_the_two_column_rows() {
        let md = "# run\n\n| setting | value |\n|---|---|\n| set speed | 237 rpm |\n| faults | p = 1 |\n\n| field | printed | used | reason |\n|---|---|---|---|\n| a | b | c | d |\n";
        let s = markdown_settings(md);
        assert_eq!(s.len(), 2, "{s:?}");
        assert_eq!(s["set speed"], "237 rpm");
    }

    #[test]
    fn a_file_that_is_not_a_recording_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.rrd");
        std::fs::write(&p, b"time_s,x\n0,1\n").unwrap();
        let e = read(&p).unwrap_err().to_string();
        assert!(e.contains("x.rrd") && e.contains("RRF2"), "{e}");
    }
}
