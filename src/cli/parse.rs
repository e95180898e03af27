//! Parsers of list and band options shared by several commands: the library's parsers
//! (`gearscope::signal::options`), their errors named with the option as usage errors.

use gearscope::signal::BandChoice;
use gearscope::signal::options::{parse_band, parse_list, parse_span};

use super::args::usage;

/// A comma-separated list of numbers for --`option`.
pub fn float_list(s: &str, option: &str) -> anyhow::Result<Vec<f64>> {
    parse_list(s).map_err(|e| usage(format!("invalid value `{s}` in --{option}: {e}")))
}

/// `LO:HI` (Hz) or `auto` for --band.
pub fn band_choice(s: &str) -> anyhow::Result<BandChoice> {
    parse_band(s).map_err(|e| usage(format!("invalid value `{s}` for --band: {e}")))
}

/// `START:END` (either may be empty) for --`option`.
pub fn span(s: &str, option: &str) -> anyhow::Result<(Option<f64>, Option<f64>)> {
    parse_span(s).map_err(|e| usage(format!("invalid value `{s}` for --{option}: {e}")))
}
