//! Seeded white Gaussian noise.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Independent normal values of RMS `rms`, from ChaCha8 seeded with `seed`: the same
/// seed gives the same stream on every machine (rand_chacha's documented portability).
#[derive(Debug, Clone)]
pub struct Noise {
    rms: f64,
    rng: ChaCha8Rng,
}

impl Noise {
    /// Noise of RMS `rms` (in the signal's unit) from `seed`.
    pub fn new(rms: f64, seed: u64) -> Self {
        Self {
            rms,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// The next value.
    pub fn draw(&mut self) -> f64 {
        let z: f64 = StandardNormal.sample(&mut self.rng);
        self.rms * z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_second_at_40_khz_has_the_rms_and_the_seed_decides_the_bits() {
        let draw = |seed| {
            let mut n = Noise::new(1.5, seed);
            (0..40_000).map(|_| n.draw()).collect::<Vec<f64>>()
        };
        let x = draw(7);
        let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
        // The RMS of 40 000 normal values scatters by 1/√(2 · 40 000) = 0.35 %; the
        // issue's bound is 2 %.
        assert!((rms / 1.5 - 1.0).abs() < 0.02, "{rms}");
        assert_eq!(x, draw(7));
        assert_ne!(x, draw(8));
    }
}
