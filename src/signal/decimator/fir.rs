//! One FIR stage of the decimator: the last N inputs and the folded, vectorised sum of the
//! symmetric taps over them, evaluated only when an output is due.

/// A streaming FIR with symmetric taps: push every input sample, read the filtered value
/// at the last input whenever an output sample is due.
#[derive(Debug, Clone)]
pub(super) struct FirStage {
    taps: Vec<f64>,
    /// The last N inputs, stored twice so that the newest N are always contiguous,
    /// oldest first from `head`.
    history: Vec<f64>,
    head: usize,
    /// The same inputs newest first from `reversed_head`: the folded sum then reads both
    /// halves of the window in ascending order, which the compiler vectorises (reading
    /// one half backwards, it did not: 2.5× the instructions per output).
    reversed: Vec<f64>,
    reversed_head: usize,
}

impl FirStage {
    /// A stage with the (symmetric) `taps`.
    pub(super) fn new(taps: Vec<f64>) -> Self {
        let n = taps.len();
        Self {
            taps,
            history: vec![0.0; 2 * n],
            head: 0,
            reversed: vec![0.0; 2 * n],
            reversed_head: 0,
        }
    }

    /// The filter's coefficients.
    pub(super) fn taps(&self) -> &[f64] {
        &self.taps
    }

    /// Takes one input sample.
    #[inline(always)]
    pub(super) fn push(&mut self, x: f64) {
        let n = self.taps.len();
        self.history[self.head] = x;
        self.history[self.head + n] = x;
        self.head += 1;
        if self.head == n {
            self.head = 0;
        }
        self.reversed_head = if self.reversed_head == 0 {
            n - 1
        } else {
            self.reversed_head - 1
        };
        self.reversed[self.reversed_head] = x;
        self.reversed[self.reversed_head + n] = x;
    }

    /// The filtered value at the newest input: Σ h_k x[n − k]. The taps are symmetric
    /// (h_k = h_{N−1−k}, linear phase), so the sum is folded: Σ h_k (x_k + x_{N−1−k}) over
    /// the first half, half the multiplications. Runs the AVX2 build of the sum where the
    /// CPU has it (same lanes, same order: the same bits as the baseline build).
    pub(super) fn output(&self) -> f64 {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU reports AVX2.
            return unsafe { self.output_avx2() };
        }
        self.folded_sum()
    }

    /// [`Self::folded_sum`] for AVX2: the eight lanes in two 4-wide registers, written
    /// with `core::arch` intrinsics because left to itself the compiler vectorised the
    /// chunk loop across chunks (shuffling the lanes back each iteration), and portable
    /// SIMD (`std::simd`) is not stable. Lane l still sums the taps i ≡ l mod 8 in
    /// ascending order with separate multiply and add (no FMA), and the lanes are
    /// combined as in the baseline: the same bits (tested below).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn output_avx2(&self) -> f64 {
        use std::arch::x86_64::{
            _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_setzero_pd, _mm256_storeu_pd,
        };
        let (taps, front, back) = self.halves();
        let half = taps.len();
        let chunks = half / LANES;
        let (mut lo, mut hi) = (_mm256_setzero_pd(), _mm256_setzero_pd());
        for c in 0..chunks {
            let i = c * LANES;
            // SAFETY: i + 8 ≤ half, and each slice has `half` elements.
            unsafe {
                let t = taps.as_ptr().add(i);
                let f = front.as_ptr().add(i);
                let b = back.as_ptr().add(i);
                let sum_lo = _mm256_add_pd(_mm256_loadu_pd(f), _mm256_loadu_pd(b));
                let sum_hi = _mm256_add_pd(_mm256_loadu_pd(f.add(4)), _mm256_loadu_pd(b.add(4)));
                lo = _mm256_add_pd(lo, _mm256_mul_pd(_mm256_loadu_pd(t), sum_lo));
                hi = _mm256_add_pd(hi, _mm256_mul_pd(_mm256_loadu_pd(t.add(4)), sum_hi));
            }
        }
        let mut acc = [0.0; LANES];
        // SAFETY: `acc` has eight elements.
        unsafe {
            _mm256_storeu_pd(acc.as_mut_ptr(), lo);
            _mm256_storeu_pd(acc.as_mut_ptr().add(4), hi);
        }
        self.finish(acc, chunks * LANES)
    }

    /// The folded sum in eight independent lanes (lane l sums the taps i ≡ l mod 8 in
    /// ascending order, so the additions of one lane do not wait on the others'), the
    /// lanes added pairwise at the end ([`Self::finish`]), then the tail.
    #[inline(always)]
    fn folded_sum(&self) -> f64 {
        let (taps, front, back) = self.halves();
        let half = taps.len();
        let mut acc = [0.0; LANES];
        for ((t, f), b) in taps
            .chunks_exact(LANES)
            .zip(front.chunks_exact(LANES))
            .zip(back.chunks_exact(LANES))
        {
            for (a, ((t, f), b)) in acc.iter_mut().zip(t.iter().zip(f).zip(b)) {
                *a += t * (f + b);
            }
        }
        self.finish(acc, half / LANES * LANES)
    }

    /// The folded sum's operands: the first half of the taps, the oldest half of the
    /// window (oldest first) and the newest half (newest first), so that front[k] +
    /// back[k] = x[n − k] + x[n − N + 1 + k] pairs the inputs that share tap h_k.
    #[inline(always)]
    fn halves(&self) -> (&[f64], &[f64], &[f64]) {
        let half = self.taps.len() / 2;
        // history[head..head + n] holds x[n − N + 1] .. x[n], oldest first; reversed
        // [reversed_head..] the same newest first, so newest[k] = window[N − 1 − k].
        (
            &self.taps[..half],
            &self.history[self.head..self.head + half],
            &self.reversed[self.reversed_head..self.reversed_head + half],
        )
    }

    /// The lanes' sum, then the taps from `from` to the middle one one by one.
    #[inline(always)]
    fn finish(&self, acc: [f64; LANES], from: usize) -> f64 {
        let (taps, front, back) = self.halves();
        let half = taps.len();
        let mut s =
            ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
        for i in from..half {
            s += taps[i] * (front[i] + back[i]);
        }
        if self.taps.len() % 2 == 1 {
            s += self.taps[half] * self.history[self.head + half];
        }
        s
    }
}

/// Lanes of the folded sum.
const LANES: usize = 8;

#[cfg(test)]
mod tests {
    use super::super::design::kaiser_lowpass;
    use super::*;

    #[test]
    fn streaming_output_is_the_convolution() {
        let mut d = FirStage::new(kaiser_lowpass(0.08, 0.1));
        let n = d.taps().len();
        let x: Vec<f64> = (0..500).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
        for (i, &v) in x.iter().enumerate() {
            d.push(v);
            if i >= n {
                let direct: f64 = (0..n).map(|k| d.taps()[k] * x[i - k]).sum();
                assert!((d.output() - direct).abs() < 1e-12, "{i}");
            }
        }
        assert_eq!(FirStage::new(vec![1.0]).output(), 0.0);
    }

    #[test]
    fn the_avx2_sum_is_bit_identical_to_the_baseline() {
        // A 1429-tap filter (89 chunks of 8 and a tail of 2, then the middle tap) on a
        // signal with a wide dynamic range, compared bit for bit at every one of 3000
        // outputs, so that a recording does not depend on the CPU it was made on.
        let mut d = FirStage::new(kaiser_lowpass(0.016, 0.02));
        assert_eq!(d.taps().len(), 1429);
        assert_eq!((d.taps().len() / 2) % LANES, 2, "the tail is exercised");
        for i in 0..3000_u32 {
            let x = f64::from(i).sin() * 10f64.powi((i % 13) as i32 - 6);
            d.push(x);
            assert_eq!(d.output().to_bits(), d.folded_sum().to_bits(), "{i}");
        }
        assert!(
            d.output().abs() > 1e-9,
            "not a trivial pass: {}",
            d.output()
        );
    }
}
