//! The text forms of analysis and sweep options, parsed without panicking on any input
//! (fuzzed: `fuzz/`): a demodulation band `LO:HI` (Hz) or `auto`, a time span
//! `START:END` (either side may be empty) and a comma-separated list of numbers.

use super::BandChoice;

/// What is wrong with an option's text (the caller names the option and the text).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptionError {
    /// The text is not of the form named.
    #[error("expected {0}")]
    Form(&'static str),
    /// The value is outside the range named.
    #[error("allowed {0}")]
    Range(&'static str),
    /// The text is not a number (the text).
    #[error("`{0}` is not a number")]
    NotANumber(String),
    /// The number is not finite (the text).
    #[error("`{0}` is not finite")]
    NotFinite(String),
}

/// `LO:HI` in Hz with 0 < LO < HI, or `auto` (the kurtogram's band).
pub fn parse_band(s: &str) -> Result<BandChoice, OptionError> {
    if s.trim() == "auto" {
        return Ok(BandChoice::Auto);
    }
    let form = OptionError::Form("LO:HI in Hz or auto");
    let (lo, hi) = s.split_once(':').ok_or(form.clone())?;
    let (Ok(lo), Ok(hi)) = (lo.trim().parse::<f64>(), hi.trim().parse::<f64>()) else {
        return Err(form);
    };
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi) {
        return Err(OptionError::Range("0 < LO < HI"));
    }
    Ok(BandChoice::Fixed(lo, hi))
}

/// `START:END`, each a finite number or empty (open).
pub fn parse_span(s: &str) -> Result<(Option<f64>, Option<f64>), OptionError> {
    let (a, b) = s.split_once(':').ok_or(OptionError::Form("START:END"))?;
    let num = |x: &str| -> Result<Option<f64>, OptionError> {
        let x = x.trim();
        if x.is_empty() {
            return Ok(None);
        }
        let v: f64 = x
            .parse()
            .map_err(|_| OptionError::NotANumber(x.to_string()))?;
        if v.is_finite() {
            Ok(Some(v))
        } else {
            Err(OptionError::NotFinite(x.to_string()))
        }
    };
    Ok((num(a)?, num(b)?))
}

/// Comma-separated numbers; empty items are skipped.
pub fn parse_list(s: &str) -> Result<Vec<f64>, OptionError> {
    s.split(',')
        .map(str::trim)
        .filter(|x| !x.is_empty())
        .map(|x| {
            x.parse::<f64>()
                .map_err(|_| OptionError::NotANumber(x.to_string()))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_spans_and_lists_parse_or_say_why_not() {
        assert_eq!(parse_band(" auto "), Ok(BandChoice::Auto));
        assert_eq!(
            parse_band("1700:2500"),
            Ok(BandChoice::Fixed(1700.0, 2500.0))
        );
        assert_eq!(
            parse_band("2500:1700"),
            Err(OptionError::Range("0 < LO < HI"))
        );
        assert_eq!(
            parse_band("x"),
            Err(OptionError::Form("LO:HI in Hz or auto"))
        );
        assert_eq!(
            parse_band("inf:NaN"),
            Err(OptionError::Range("0 < LO < HI"))
        );
        assert_eq!(parse_span("1:"), Ok((Some(1.0), None)));
        assert_eq!(
            parse_span(":inf"),
            Err(OptionError::NotFinite("inf".into()))
        );
        assert_eq!(parse_list("0, 0.5,,1"), Ok(vec![0.0, 0.5, 1.0]));
        assert_eq!(parse_list("1,x"), Err(OptionError::NotANumber("x".into())));
    }
}
