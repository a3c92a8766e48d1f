//! The C allocator's settings for training: freed memory stays in the process.
//!
//! A training step allocates and frees the same large buffers every step (the convolutions'
//! columns, activations, gradients). glibc's malloc serves large ones with fresh `mmap`s and
//! hands freed memory at the top of its heap back to the system, so every step page-faults its
//! buffers in again, zeroed by the kernel (docs/benchmarks.md measures what that costs). With
//! both thresholds raised, freed buffers are reused.

/// Buffers from this size on get an `mmap` of their own (glibc's default starts at 128 KiB).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const MMAP_THRESHOLD: i32 = 1 << 30;

/// Freed memory kept at the top of the heap before any goes back to the system.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const TRIM_THRESHOLD: i32 = 1 << 30;

/// Keeps freed memory for reuse (glibc on Linux): true where the allocator took the settings.
/// Call it before training.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
pub fn keep_freed_memory() -> bool {
    // SAFETY: `mallopt` only sets the allocator's parameters; it is thread-safe.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD) == 1
            && libc::mallopt(libc::M_TRIM_THRESHOLD, TRIM_THRESHOLD) == 1
    }
}

/// Other C libraries: nothing to set (false).
#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
pub fn keep_freed_memory() -> bool {
    false
}
