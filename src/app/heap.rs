//! Freed heap memory kept for the next frame instead of handed back to the kernel (glibc's
//! `M_TRIM_THRESHOLD`, mallopt(3)).
//!
//! Each frame the renderer allocates and frees the same large buffers (Mesa's lavapipe
//! on a CPU adapter: vertex and bin data for the rasteriser). glibc's default trims the
//! top of the heap once more than 128 KiB of it is free, so the next frame's buffers are
//! fresh pages again: a page fault and a zeroed page each time. `perf` over a 14-s
//! `gearscope app --run` session under Xvfb (lavapipe) put 35 % of the UI thread's time in
//! the kernel, almost all of it that (page faults in the rasteriser's vertex stage,
//! `madvise` from `free`); in three interleaved 20-s sessions the UI thread took 15.2–19.5
//! ms of CPU a frame before, 9.6–12.7 ms with the top of the heap kept (docs/performance.md; "Freed
//! memory kept for the next frame"). The memory kept is what
//! the frames already used at their peak, so the resident size stays flat instead of
//! sawing up and down.
//!
//! No crate sets glibc's tunables, and swapping the global allocator (mimalloc, jemalloc)
//! would change every command's allocator for the explorer's sake and add a C build:
//! one `mallopt` call through `libc` does it.

use serde::Serialize;

/// The trim threshold the explorer sets, bytes: the heap's free top is given back to
/// the kernel only above it (1 GiB: in practice never, within what the frames used).
pub const TRIM_THRESHOLD_BYTES: i32 = 1 << 30;

/// glibc's environment tunable for the same threshold; when it is set the explorer
/// leaves the user's value alone.
pub const TRIM_THRESHOLD_ENV: &str = "MALLOC_TRIM_THRESHOLD_";

/// What [`keep_freed_memory`] did (the `heap` key of `--stats-out`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum HeapPolicy {
    /// The trim threshold is [`TRIM_THRESHOLD_BYTES`].
    Kept,
    /// The environment sets [`TRIM_THRESHOLD_ENV`]: glibc uses that.
    FromEnvironment,
    /// Not glibc (another C library or platform): its allocator's own policy.
    Unsupported,
    /// glibc refused the setting (mallopt returned 0): its default policy.
    Refused,
}

/// Sets glibc's trim threshold to [`TRIM_THRESHOLD_BYTES`] unless the environment sets
/// its own; call once, before the window opens.
pub fn keep_freed_memory() -> HeapPolicy {
    if std::env::var_os(TRIM_THRESHOLD_ENV).is_some() {
        return HeapPolicy::FromEnvironment;
    }
    set_trim_threshold()
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn set_trim_threshold() -> HeapPolicy {
    // SAFETY: mallopt takes two integers and only changes the allocator's parameters
    // (under its own lock); it is safe to call from any thread at any time.
    if unsafe { libc::mallopt(libc::M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES) } == 1 {
        HeapPolicy::Kept
    } else {
        HeapPolicy::Refused
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn set_trim_threshold() -> HeapPolicy {
    HeapPolicy::Unsupported
}

#[cfg(all(test, target_os = "linux", target_env = "gnu"))]
mod tests {
    use super::*;

    /// Free bytes glibc holds in all its arenas (mallinfo2's `fordblks`).
    fn free_in_heap() -> usize {
        // SAFETY: mallinfo2 only reads the allocator's statistics.
        unsafe { libc::mallinfo2() }.fordblks
    }

    /// 16 MiB in 64-KiB blocks (below glibc's 128-KiB mmap threshold, so from the heap),
    /// touched and freed: with the threshold set they stay in the heap as free memory
    /// (≥ 15 MiB of them: a block's header and the other tests' allocations between
    /// the frees may take a little); glibc's default would trim all but 128 KiB of the
    /// freed top at once. (The test binary's other tests allocate too; 15 of 16 MiB
    /// leaves them room.)
    #[test]
    fn freed_blocks_stay_in_the_heap() {
        if std::env::var_os(TRIM_THRESHOLD_ENV).is_some() {
            return;
        }
        assert_eq!(keep_freed_memory(), HeapPolicy::Kept);
        let blocks: Vec<Vec<u8>> = (0..256).map(|i| vec![i as u8; 64 << 10]).collect();
        assert_eq!(
            blocks.iter().map(|b| usize::from(b[1000])).sum::<usize>(),
            255 * 128
        );
        let before = free_in_heap();
        drop(blocks);
        let freed = free_in_heap().saturating_sub(before);
        assert!(
            freed >= 15 << 20,
            "only {freed} bytes of 16 MiB freed stayed in the heap"
        );
    }
}
