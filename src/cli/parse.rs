//! Parsers of list and band options shared by several commands.

use gearscope::signal::BandChoice;

use super::args::usage;

/// A comma-separated list of numbers for --`option`.
pub fn float_list(s: &str, option: &str) -> anyhow::Result<Vec<f64>> {
    s.split(',')
        .map(str::trim)
        .filter(|x| !x.is_empty())
        .map(|x| {
            x.parse::<f64>()
                .map_err(|_| usage(format!("invalid value `{x}` in --{option}: not a number")))
        })
        .collect()
}

/// `LO:HI` (Hz) or `auto` for --band.
pub fn band_choice(s: &str) -> anyhow::Result<BandChoice> {
    if s.trim() == "auto" {
        return Ok(BandChoice::Auto);
    }
    let bad = || {
        usage(format!(
            "invalid value `{s}` for --band: expected LO:HI in Hz or auto"
        ))
    };
    let (lo, hi) = s.split_once(':').ok_or_else(bad)?;
    let (lo, hi): (f64, f64) = (
        lo.trim().parse().map_err(|_| bad())?,
        hi.trim().parse().map_err(|_| bad())?,
    );
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi) {
        return Err(usage(format!(
            "invalid value `{s}` for --band: allowed 0 < LO < HI"
        )));
    }
    Ok(BandChoice::Fixed(lo, hi))
}
