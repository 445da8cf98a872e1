//! `susplab`: see `susplab --help`, and the README.
fn main() -> std::process::ExitCode {
    restore_sigpipe();
    keep_freed_memory();
    susplab::cli::main_with(std::env::args())
}

/// Rust ignores SIGPIPE, which turns `susplab plan | head` into a panic on
/// the next write; a command-line tool should instead end quietly, as the
/// default disposition does.
fn restore_sigpipe() {
    #[cfg(unix)]
    {
        // SAFETY: resetting a signal to its default disposition at start-up,
        // before any thread exists, has no preconditions.
        unsafe {
            libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        }
    }
}

/// A run allocates and frees arrays of a few megabytes per node (histories,
/// road profiles). glibc serves those with fresh `mmap`s and returns them on
/// free, so every node pays its page faults again — a quarter of the CPU
/// time of `evaluate` went to the kernel. Raising the mmap threshold to its
/// maximum (32 MiB) and never trimming the heap keeps freed memory for
/// reuse. Only the allocator's policy changes, never a computed value.
fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // SAFETY: mallopt only sets allocator tunables; called before any
        // thread exists.
        unsafe {
            libc::mallopt(libc::M_MMAP_THRESHOLD, 32 * 1024 * 1024);
            libc::mallopt(libc::M_TRIM_THRESHOLD, i32::MAX);
        }
    }
}
