//! `susplab`: see `susplab --help`, and the README.
fn main() -> std::process::ExitCode {
    restore_sigpipe();
    susplab::cli::main_with(std::env::args())
}

/// Rust ignores SIGPIPE, which turns `susplab plan | head` into a panic on
/// the next write; a command-line tool should instead end quietly, as the
/// default disposition does.
fn restore_sigpipe() {
    #[cfg(unix)]
    {
        unsafe extern "C" {
            fn signal(signum: i32, handler: usize) -> usize;
        }
        const SIGPIPE: i32 = 13;
        const SIG_DFL: usize = 0;
        // SAFETY: resetting a signal to its default disposition at start-up,
        // before any thread exists, has no preconditions.
        unsafe {
            signal(SIGPIPE, SIG_DFL);
        }
    }
}
