//! The commit a build records, and the files whose change can move it.
//!
//! Shared by `pipeline/build.rs` (which prints the `rerun-if-changed` lines)
//! and the integration tests (which check the rules below on scratch
//! repositories without running cargo).

use std::path::{Path, PathBuf};
use std::process::Command;

/// What the build script records and watches.
#[derive(Debug)]
pub struct Found {
    /// `<sha>`, `<sha>-dirty` when a tracked file of the binary's sources
    /// differs from `HEAD`, or empty outside a git checkout (a source
    /// tarball) or before the first commit: the engine then records no
    /// commit.
    pub commit: String,
    /// Paths to give cargo as `rerun-if-changed`; each exists when returned.
    pub watch: Vec<PathBuf>,
}

/// The sources that go into the binary, relative to the workspace root:
/// what the `-dirty` mark looks at.
pub const SOURCES: [&str; 4] = ["stages", "pipeline", "Cargo.toml", "Cargo.lock"];

/// The commit of the checkout at `root` and what to watch for it.
///
/// Cargo treats a watched path that does not exist as changed on *every*
/// build, so a missing file is never watched: a checkout without
/// `packed-refs` (one made by `git init` and committed to, or after a
/// `git gc` that left only loose refs) would otherwise recompile the engine
/// on every `cargo build`. What is watched:
///
/// * `HEAD` of the checkout's git directory (a checkout or a detached HEAD
///   moves it; it exists in every git directory);
/// * the loose ref `HEAD` names (`refs/heads/main`), when that file exists:
///   a commit rewrites it;
/// * `packed-refs`, when it exists: the ref may live there instead;
/// * when neither ref file exists (an unborn branch, before the first
///   commit), the `refs/heads` directory: the first commit adds a file to
///   it, and cargo sees a new newest file in a watched directory; should
///   even that be missing, `HEAD` alone;
/// * the binary's sources ([`SOURCES`]), for the `-dirty` mark: an edit
///   there recompiles the engine anyway, so watching them costs nothing
///   when nothing changed.
///
/// A ref file that disappears later (`git pack-refs`) counts as a change:
/// the script runs once more and from then on watches `packed-refs`.
pub fn commit(root: &Path) -> Found {
    let mut watch = vec![];
    let Some(git) = git_dirs(root) else {
        // Outside a checkout: nothing git-related can appear that would
        // change the answer without the sources changing too.
        watch.extend(sources(root));
        return Found {
            commit: String::new(),
            watch,
        };
    };
    watch.push(git.head_dir.join("HEAD"));
    let mut watched_ref = false;
    if let Ok(head) = std::fs::read_to_string(git.head_dir.join("HEAD"))
        && let Some(r) = head.trim().strip_prefix("ref: ")
    {
        for dir in [&git.head_dir, &git.common_dir] {
            let loose = dir.join(r);
            if loose.is_file() {
                watch.push(loose);
                watched_ref = true;
                break;
            }
        }
    }
    let packed = git.common_dir.join("packed-refs");
    if packed.is_file() {
        watch.push(packed);
        watched_ref = true;
    }
    let heads = git.common_dir.join("refs").join("heads");
    if !watched_ref && heads.is_dir() {
        watch.push(heads);
    }
    watch.extend(sources(root));

    let git_out = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .current_dir(root)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let Some(sha) =
        git_out(&["rev-parse", "--verify", "--quiet", "HEAD"]).filter(|s| s.len() == 40)
    else {
        return Found {
            commit: String::new(),
            watch,
        };
    };
    // Tracked files of the binary's sources that differ from HEAD. No
    // optional locks: a build must not take `index.lock` from a git command
    // running beside it.
    let mut args = vec![
        "--no-optional-locks",
        "status",
        "--porcelain",
        "--untracked-files=no",
        "--",
    ];
    args.extend(SOURCES);
    let dirty = git_out(&args).is_some_and(|s| !s.is_empty());
    Found {
        commit: if dirty { format!("{sha}-dirty") } else { sha },
        watch,
    }
}

fn sources(root: &Path) -> Vec<PathBuf> {
    SOURCES
        .iter()
        .map(|p| root.join(p))
        .filter(|p| p.exists())
        .collect()
}

/// The two git directories of a checkout: where `HEAD` lives, and where the
/// refs live (the same directory, except in a linked worktree, whose `.git`
/// is a file naming its own directory, which names the common one).
struct GitDirs {
    head_dir: PathBuf,
    common_dir: PathBuf,
}

fn git_dirs(root: &Path) -> Option<GitDirs> {
    let dot_git = root.join(".git");
    let head_dir = if dot_git.is_dir() {
        dot_git
    } else {
        let text = std::fs::read_to_string(&dot_git).ok()?;
        let p = PathBuf::from(text.trim().strip_prefix("gitdir: ")?);
        if p.is_absolute() { p } else { root.join(p) }
    };
    if !head_dir.join("HEAD").is_file() {
        return None;
    }
    let common_dir = match std::fs::read_to_string(head_dir.join("commondir")) {
        Ok(c) => {
            let p = PathBuf::from(c.trim());
            if p.is_absolute() { p } else { head_dir.join(p) }
        }
        Err(_) => head_dir.clone(),
    };
    Some(GitDirs {
        head_dir,
        common_dir,
    })
}
