//! Build-time facts the engine records:
//!
//! * `SUSPLAB_NUMERIC_CRATES`: the locked versions of the crates whose
//!   arithmetic reaches stage outputs (from `Cargo.lock`), folded into every
//!   node key's salt so that an upgrade that changes bits cannot reuse old
//!   results;
//! * `SUSPLAB_GIT_COMMIT`: the commit the binary was built from (provenance
//!   in every lake file), `<sha>-dirty` when the binary's sources differ
//!   from it, empty outside a git checkout; read here rather than from the
//!   directory a run happens to start in.

use std::path::Path;

#[path = "build/git.rs"]
mod git;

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

    // The commit: see `git::commit` for what is watched and why.
    let found = git::commit(&root);
    for p in &found.watch {
        println!("cargo:rerun-if-changed={}", p.display());
    }
    let commit = found.commit;
    println!("cargo:rustc-env=SUSPLAB_GIT_COMMIT={commit}");
    let version = std::env::var("CARGO_PKG_VERSION").expect("cargo sets CARGO_PKG_VERSION");
    let line = if commit.is_empty() {
        format!("{version} (no commit: built outside a git checkout)")
    } else {
        format!("{version} (commit {commit})")
    };
    println!("cargo:rustc-env=SUSPLAB_VERSION_LINE={line}");
}
