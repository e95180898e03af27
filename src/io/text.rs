//! Numbers in the text a user reads (stderr, Markdown documents): rounded to what they
//! mean, not the last bits of a computation (a window starting at 0.2 × 1.5 s is
//! "0.3 s", not "0.30000000000000004 s").

/// A time in seconds as text: at most 9 decimals (1 ns), trailing zeros dropped (`0.3`,
/// `1`, `0.05`, `1e-9` as `0.000000001`); a value that `{}` already prints in fewer
/// decimals prints the same. Not finite: as `{}` prints it.
pub fn seconds(t_s: f64) -> String {
    if !t_s.is_finite() {
        return t_s.to_string();
    }
    let fixed = format!("{t_s:.9}");
    let trimmed = fixed.trim_end_matches('0').trim_end_matches('.');
    match trimmed {
        "-0" => "0".to_string(),
        t => t.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::seconds;

    #[test]
    fn times_are_rounded_to_the_nanosecond_and_trimmed() {
        assert_eq!(seconds(0.2 * 1.5), "0.3");
        assert_eq!(seconds(0.2 * 0.05), "0.01");
        assert_eq!(seconds(1.0), "1");
        assert_eq!(seconds(0.05), "0.05");
        assert_eq!(seconds(12.5), "12.5");
        assert_eq!(seconds(1e-9), "0.000000001");
        assert_eq!(seconds(-1e-12), "0");
        assert_eq!(seconds(f64::NAN), "NaN");
        // Values `{}` prints in at most 9 decimals print the same (the baselines' text).
        for t in [0.0, 0.05, 0.1, 0.25, 1.0, 2.0, 5.0, 0.123456789] {
            assert_eq!(seconds(t), t.to_string());
        }
    }
}
