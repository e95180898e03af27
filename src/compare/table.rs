//! What a file to compare is read into: named series of keyed rows of numbers and texts.

use std::collections::BTreeMap;

/// One series: rows in key order, each with any number of values, and texts.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// What the key is: a timeline's name, a column's, or `row`.
    pub key: String,
    /// Whether keys are compared (not for wall-clock timelines or row numbers).
    pub key_compared: bool,
    /// Per row: the key (a duration timeline in seconds).
    pub keys: Vec<f64>,
    /// Row r's values are `values[starts[r]..starts[r + 1]]`.
    pub starts: Vec<usize>,
    /// Every row's numbers, one after the other.
    pub values: Vec<f64>,
    /// (row, text) in order.
    pub texts: Vec<(usize, String)>,
}

impl Series {
    /// An empty series keyed by `key` (compared when `key_compared`).
    pub fn new(key: &str, key_compared: bool) -> Self {
        Self {
            key: key.to_string(),
            key_compared,
            keys: Vec::new(),
            starts: vec![0],
            values: Vec::new(),
            texts: Vec::new(),
        }
    }

    /// Its number of rows.
    pub fn rows(&self) -> usize {
        self.keys.len()
    }

    /// Row `row`'s numbers.
    pub fn row_values(&self, row: usize) -> &[f64] {
        &self.values[self.starts[row]..self.starts[row + 1]]
    }

    /// Appends a row of numbers (texts go to `texts` with the row's number).
    pub fn push_row(&mut self, key: f64, values: &[f64]) {
        self.keys.push(key);
        self.values.extend_from_slice(values);
        self.starts.push(self.values.len());
    }

    /// Closes a row whose values were pushed onto `values` directly.
    pub fn end_row(&mut self, key: f64) {
        self.keys.push(key);
        self.starts.push(self.values.len());
    }
}

/// A file's content: series by (entity, component), the run parameters it states and its
/// validity verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file read.
    pub path: String,
    /// What wrote it: "Rerun 0.36.3", "CSV".
    pub format: String,
    /// Its series by (entity, component).
    pub series: BTreeMap<(String, String), Series>,
    /// The run parameters it states, by name.
    pub parameters: BTreeMap<String, String>,
    /// Its validity verdict, when it states one.
    pub validity: Option<String>,
}

impl Table {
    /// An empty table of the file at `path`, written by `format`.
    pub fn new(path: &str, format: &str) -> Self {
        Self {
            path: path.to_string(),
            format: format.to_string(),
            series: BTreeMap::new(),
            parameters: BTreeMap::new(),
            validity: None,
        }
    }
}
