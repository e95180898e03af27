//! The ADC: uniform quantisation over a full scale, values beyond it clipped.

/// `bits` bits over [−range, range): step q = 2 range / 2^bits, codes rounded to the
/// nearest, clipped to [−2^(bits−1), 2^(bits−1) − 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantizer {
    step: f64,
    lo: f64,
    hi: f64,
}

impl Quantizer {
    /// The ADC of `bits` (2..=32) bits over ±`range`.
    pub fn new(bits: u32, range: f64) -> Self {
        let half = f64::from(2u32.pow(bits - 1));
        Self {
            step: range / half,
            lo: -half,
            hi: half - 1.0,
        }
    }

    /// The converted value of `x` and whether it was clipped (a NaN converts to NaN,
    /// unclipped).
    pub fn convert(&self, x: f64) -> (f64, bool) {
        let code = (x / self.step).round();
        let clipped = code < self.lo || code > self.hi;
        (code.clamp(self.lo, self.hi) * self.step, clipped)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_rounded_and_the_ends_clip() {
        let q = Quantizer::new(3, 4.0); // step 1, codes −4..=3
        assert_eq!(q.convert(1.4), (1.0, false));
        assert_eq!(q.convert(-2.6), (-3.0, false));
        assert_eq!(q.convert(3.4), (3.0, false));
        assert_eq!(q.convert(3.6), (3.0, true));
        assert_eq!(q.convert(-9.0), (-4.0, true));
        assert!(q.convert(f64::NAN).0.is_nan());
    }
}
