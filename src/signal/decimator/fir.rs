//! One FIR stage of the decimator: the last N inputs of C channels and the folded,
//! vectorised sum of the symmetric taps over them, evaluated only when an output is due.

/// A streaming FIR with symmetric taps over C channels in lockstep: push every input
/// sample (one value a channel), read the filtered values at the last input whenever an
/// output sample is due. The channels share the bookkeeping (one head, one push) and the
/// sum's loop; channel c's arithmetic is the same, operation for operation, as a
/// one-channel stage's on its values alone (tested below), so its output has the same
/// bits.
#[derive(Debug, Clone)]
pub(super) struct FirStage<const C: usize> {
    taps: Vec<f64>,
    /// The first half of the taps, each repeated C times: the folded sum then multiplies
    /// flat, equally laid out arrays element by element.
    taps_c: Vec<f64>,
    /// The last N inputs, stored twice so that the newest N are always contiguous,
    /// oldest first from `head` (C values a slot, channel by channel).
    history: Vec<[f64; C]>,
    head: usize,
    /// The same inputs newest first from `reversed_head`: the folded sum then reads both
    /// halves of the window in ascending order, which the compiler vectorises (reading
    /// one half backwards, it did not: 2.5× the instructions per output).
    reversed: Vec<[f64; C]>,
    reversed_head: usize,
}

impl<const C: usize> FirStage<C> {
    /// A stage with the (symmetric) `taps`.
    pub(super) fn new(taps: Vec<f64>) -> Self {
        let n = taps.len();
        let taps_c = taps[..n / 2].iter().flat_map(|&t| [t; C]).collect();
        Self {
            taps,
            taps_c,
            history: vec![[0.0; C]; 2 * n],
            head: 0,
            reversed: vec![[0.0; C]; 2 * n],
            reversed_head: 0,
        }
    }

    /// The filter's coefficients.
    pub(super) fn taps(&self) -> &[f64] {
        &self.taps
    }

    /// Takes one input sample of every channel.
    #[inline(always)]
    pub(super) fn push(&mut self, x: [f64; C]) {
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

    /// The filtered values at the newest input: Σ h_k x[n − k] for each channel. The taps
    /// are symmetric (h_k = h_{N−1−k}, linear phase), so the sum is folded: Σ h_k (x_k +
    /// x_{N−1−k}) over the first half, half the multiplications. Runs the AVX2 build of
    /// the sum where the CPU has it (same lanes, same order: the same bits as the
    /// baseline build).
    pub(super) fn output(&self) -> [f64; C] {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU reports AVX2.
            return unsafe { self.output_avx2() };
        }
        self.folded_sum()
    }

    /// [`Self::folded_sum`] for AVX2: the 8 C lanes in 2 C 4-wide registers, written
    /// with `core::arch` intrinsics because left to itself the compiler vectorised the
    /// chunk loop across chunks (shuffling the lanes back each iteration), and portable
    /// SIMD (`std::simd`) is not stable. Lane l of channel c still sums the taps
    /// i ≡ l mod 8 in ascending order with separate multiply and add (no FMA), and the
    /// lanes are combined as in the baseline: the same bits (tested below).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn output_avx2(&self) -> [f64; C] {
        use std::arch::x86_64::{
            __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_setzero_pd,
            _mm256_storeu_pd,
        };
        let (taps, front, back) = self.halves();
        let chunks = taps.len() / (LANES * C);
        const { assert!(C <= 4, "at most 4 channels: 2 C of 8 registers") };
        let mut acc: [__m256d; 8] = [_mm256_setzero_pd(); 8];
        let registers = 2 * C;
        for chunk in 0..chunks {
            let i = chunk * LANES * C;
            for (r, acc) in acc[..registers].iter_mut().enumerate() {
                let i = i + 4 * r;
                // SAFETY: i + 4 ≤ chunks · 8 C ≤ the slices' length (each has half · C
                // elements).
                unsafe {
                    let sum = _mm256_add_pd(
                        _mm256_loadu_pd(front.as_ptr().add(i)),
                        _mm256_loadu_pd(back.as_ptr().add(i)),
                    );
                    *acc = _mm256_add_pd(
                        *acc,
                        _mm256_mul_pd(_mm256_loadu_pd(taps.as_ptr().add(i)), sum),
                    );
                }
            }
        }
        let mut lanes = [[0.0; C]; LANES];
        for (r, acc) in acc[..registers].iter().enumerate() {
            // SAFETY: `lanes` holds 8 C contiguous f64, register r the 4 from 4 r.
            unsafe { _mm256_storeu_pd(lanes.as_mut_ptr().cast::<f64>().add(4 * r), *acc) };
        }
        self.finish(lanes, chunks * LANES)
    }

    /// The folded sum in eight independent lanes a channel (lane l sums the taps
    /// i ≡ l mod 8 in ascending order, so the additions of one lane do not wait on the
    /// others'), the lanes added pairwise at the end ([`Self::finish`]), then the tail.
    #[inline(always)]
    fn folded_sum(&self) -> [f64; C] {
        let (taps, front, back) = self.halves();
        let mut lanes = [[0.0; C]; LANES];
        let width = LANES * C;
        for ((t, f), b) in taps
            .chunks_exact(width)
            .zip(front.chunks_exact(width))
            .zip(back.chunks_exact(width))
        {
            for (k, lane) in lanes.iter_mut().enumerate() {
                for (c, a) in lane.iter_mut().enumerate() {
                    let i = k * C + c;
                    *a += t[i] * (f[i] + b[i]);
                }
            }
        }
        self.finish(lanes, taps.len() / width * LANES)
    }

    /// The folded sum's operands, flat (C values a tap, channel by channel): the first
    /// half of the taps repeated C times, the oldest half of the window (oldest first) and
    /// the newest half (newest first), so that front[k] + back[k] = x[n − k] +
    /// x[n − N + 1 + k] pairs the inputs that share tap h_k.
    #[inline(always)]
    fn halves(&self) -> (&[f64], &[f64], &[f64]) {
        let half = self.taps.len() / 2;
        // history[head..head + n] holds x[n − N + 1] .. x[n], oldest first; reversed
        // [reversed_head..] the same newest first, so newest[k] = window[N − 1 − k].
        (
            &self.taps_c[..half * C],
            self.history[self.head..self.head + half].as_flattened(),
            self.reversed[self.reversed_head..self.reversed_head + half].as_flattened(),
        )
    }

    /// Each channel's lanes summed, then the taps from `from` to the middle one one by
    /// one.
    #[inline(always)]
    fn finish(&self, lanes: [[f64; C]; LANES], from: usize) -> [f64; C] {
        let (taps, front, back) = self.halves();
        let half = self.taps.len() / 2;
        let a = &lanes;
        // A loop, not `std::array::from_fn`: its closure stayed out of line (a call and
        // ≈ 11 instructions a step, callgrind).
        let mut out = [0.0; C];
        for (c, out) in out.iter_mut().enumerate() {
            let mut s = ((a[0][c] + a[4][c]) + (a[1][c] + a[5][c]))
                + ((a[2][c] + a[6][c]) + (a[3][c] + a[7][c]));
            for i in from..half {
                let i = i * C + c;
                s += taps[i] * (front[i] + back[i]);
            }
            if self.taps.len() % 2 == 1 {
                s += self.taps[half] * self.history[self.head + half][c];
            }
            *out = s;
        }
        out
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
        let mut d = FirStage::<1>::new(kaiser_lowpass(0.08, 0.1));
        let n = d.taps().len();
        let x: Vec<f64> = (0..500).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
        for (i, &v) in x.iter().enumerate() {
            d.push([v]);
            if i >= n {
                let direct: f64 = (0..n).map(|k| d.taps()[k] * x[i - k]).sum();
                assert!((d.output()[0] - direct).abs() < 1e-12, "{i}");
            }
        }
        assert_eq!(FirStage::<1>::new(vec![1.0]).output(), [0.0]);
    }

    #[test]
    fn the_avx2_sum_is_bit_identical_to_the_baseline() {
        // A 1429-tap filter (89 chunks of 8 and a tail of 2, then the middle tap) on a
        // signal with a wide dynamic range, compared bit for bit at every one of 3000
        // outputs, so that a recording does not depend on the CPU it was made on.
        let mut d = FirStage::<1>::new(kaiser_lowpass(0.016, 0.02));
        assert_eq!(d.taps().len(), 1429);
        assert_eq!((d.taps().len() / 2) % LANES, 2, "the tail is exercised");
        for i in 0..3000_u32 {
            let x = f64::from(i).sin() * 10f64.powi((i % 13) as i32 - 6);
            d.push([x]);
            assert_eq!(d.output()[0].to_bits(), d.folded_sum()[0].to_bits(), "{i}");
        }
        assert!(
            d.output()[0].abs() > 1e-9,
            "not a trivial pass: {:?}",
            d.output()
        );
    }

    #[test]
    fn two_channels_are_each_channel_alone_bit_for_bit() {
        // The 287- and 37-tap stages of the 25× design and the 1429-tap one (tails of 7, 2
        // and 2 taps after the chunks of 8), two unrelated signals of wide dynamic range:
        // every output of the two-channel stage, in both builds, has the bits of the
        // one-channel stage on that channel's values alone.
        for (pass, stop) in [(0.08, 0.1), (0.016, 0.18), (0.016, 0.02)] {
            let taps = kaiser_lowpass(pass, stop);
            let mut both = FirStage::<2>::new(taps.clone());
            let mut alone = [FirStage::<1>::new(taps.clone()), FirStage::<1>::new(taps)];
            for i in 0..3000_u32 {
                let x = [
                    f64::from(i).sin() * 10f64.powi((i % 13) as i32 - 6),
                    f64::from(i * 7).cos() * 10f64.powi((i % 5) as i32 - 2),
                ];
                both.push(x);
                for (d, v) in alone.iter_mut().zip(x) {
                    d.push([v]);
                }
                let (wide, base) = (both.output(), both.folded_sum());
                for c in 0..2 {
                    let want = alone[c].folded_sum()[0].to_bits();
                    assert_eq!(
                        wide[c].to_bits(),
                        want,
                        "{} taps, {i}, channel {c}",
                        both.taps().len()
                    );
                    assert_eq!(
                        base[c].to_bits(),
                        want,
                        "{} taps, {i}, channel {c}",
                        both.taps().len()
                    );
                }
            }
            assert!(
                both.output().iter().all(|y| y.abs() > 1e-12),
                "{:?}",
                both.output()
            );
        }
    }
}
