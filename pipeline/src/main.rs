//! `susplab`: see `susplab --help`, and the README.
fn main() -> std::process::ExitCode {
    susplab::cli::main_with(std::env::args())
}
