//! Build-time facts the engine records:
//!
//! * `SUSPLAB_NUMERIC_CRATES`: the locked versions of the crates whose
//!   arithmetic reaches stage outputs (from `Cargo.lock`), folded into every
//!   node key's salt so that an upgrade that changes bits cannot reuse old
//!   results;
//! * `SUSPLAB_GIT_COMMIT`: the commit the binary was built from (provenance
//!   in every lake file), read here rather than from the directory a run
//!   happens to start in.

use std::path::Path;
use std::process::Command;

/// Crates whose floating-point results reach the lake.
const NUMERIC: [&str; 6] = [
    "nalgebra", "rustfft", "realfft", "polars", "arrow", "parquet",
];

fn main() {
    // The manifest directory of *this* build, read when the script runs:
    // `env!` would bake in the directory the script was compiled in, and a
    // build cache shared between clones reuses the compiled script.
    let manifest = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let root = Path::new(&manifest).join("..");
    let lock = root.join("Cargo.lock");
    println!("cargo:rerun-if-changed={}", lock.display());
    let text = std::fs::read_to_string(&lock)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", lock.display()));
    let mut found = Vec::new();
    let mut name = String::new();
    for line in text.lines() {
        if let Some(v) = line.strip_prefix("name = ") {
            name = v.trim_matches('"').to_string();
        } else if let Some(v) = line.strip_prefix("version = ")
            && NUMERIC.contains(&name.as_str())
        {
            found.push(format!("{name}={}", v.trim_matches('"')));
        }
    }
    found.sort();
    found.dedup();
    assert!(
        found.len() >= 5,
        "Cargo.lock at {} names too few numeric crates: {found:?}",
        lock.display()
    );
    println!("cargo:rustc-env=SUSPLAB_NUMERIC_CRATES={}", found.join(","));

    // The commit: HEAD, re-read whenever HEAD or a ref moves.
    let git = root.join(".git");
    for f in ["HEAD", "packed-refs"] {
        println!("cargo:rerun-if-changed={}", git.join(f).display());
    }
    if let Ok(head) = std::fs::read_to_string(git.join("HEAD"))
        && let Some(r) = head.trim().strip_prefix("ref: ")
    {
        println!("cargo:rerun-if-changed={}", git.join(r).display());
    }
    let commit = Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(&root)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .filter(|s| s.len() == 40)
        .unwrap_or_default();
    println!("cargo:rustc-env=SUSPLAB_GIT_COMMIT={commit}");
}
