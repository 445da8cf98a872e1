//! The commit a build records and what its build script watches
//! (`pipeline/build/git.rs`), on scratch repositories: a watched path that
//! does not exist makes cargo rebuild the engine on every build.
//! `tests/build/rebuild.sh` checks the same with cargo itself.

#[path = "../pipeline/build/git.rs"]
mod git;

use std::path::Path;
use std::process::Command;

fn git_in(dir: &Path, args: &[&str]) -> String {
    let o = Command::new("git")
        .args(args)
        .current_dir(dir)
        .env("GIT_AUTHOR_NAME", "t")
        .env("GIT_AUTHOR_EMAIL", "t@example.invalid")
        .env("GIT_COMMITTER_NAME", "t")
        .env("GIT_COMMITTER_EMAIL", "t@example.invalid")
        .env("GIT_CONFIG_GLOBAL", "/dev/null")
        .env("GIT_CONFIG_NOSYSTEM", "1")
        .output()
        .expect("git runs");
    assert!(
        o.status.success(),
        "git {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).trim().to_string()
}

/// A workspace-shaped tree: the sources the `-dirty` mark looks at, and a
/// file outside them.
fn tree(dir: &Path) {
    for d in ["stages/src", "pipeline/src"] {
        std::fs::create_dir_all(dir.join(d)).unwrap();
    }
    std::fs::write(dir.join("stages/src/lib.rs"), "// stages\n").unwrap();
    std::fs::write(dir.join("pipeline/src/lib.rs"), "// pipeline\n").unwrap();
    std::fs::write(dir.join("Cargo.toml"), "[workspace]\n").unwrap();
    std::fs::write(dir.join("Cargo.lock"), "version = 4\n").unwrap();
    std::fs::write(dir.join("README.md"), "readme\n").unwrap();
}

fn committed_repo() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    tree(d.path());
    git_in(d.path(), &["init", "-q", "-b", "main"]);
    git_in(d.path(), &["add", "-A"]);
    git_in(d.path(), &["commit", "-q", "-m", "one"]);
    d
}

fn assert_all_exist(found: &git::Found) {
    for p in &found.watch {
        assert!(p.exists(), "watched path does not exist: {}", p.display());
    }
}

fn watches(found: &git::Found, tail: &str) -> bool {
    found.watch.iter().any(|p| p.ends_with(tail))
}

/// `git init` and one commit: no `packed-refs`. Only existing paths are
/// watched, among them the loose ref a commit rewrites.
#[test]
fn fresh_repository_without_packed_refs_watches_only_what_exists() {
    let d = committed_repo();
    assert!(!d.path().join(".git/packed-refs").exists());
    let f = git::commit(d.path());
    assert_all_exist(&f);
    assert_eq!(f.commit, git_in(d.path(), &["rev-parse", "HEAD"]));
    assert!(watches(&f, ".git/HEAD"));
    assert!(watches(&f, "refs/heads/main"));
    assert!(!watches(&f, "packed-refs"));
    for s in git::SOURCES {
        assert!(watches(&f, s), "{s} is not watched");
    }

    // A new commit moves the answer; the ref it rewrote is still watched.
    git_in(d.path(), &["commit", "-q", "--allow-empty", "-m", "two"]);
    let g = git::commit(d.path());
    assert_all_exist(&g);
    assert_ne!(g.commit, f.commit);
    assert_eq!(g.commit, git_in(d.path(), &["rev-parse", "HEAD"]));
}

/// After `git pack-refs` the loose ref is gone: `packed-refs` is watched
/// instead, and the commit is the same.
#[test]
fn packed_refs_are_watched_when_the_loose_ref_is_gone() {
    let d = committed_repo();
    let before = git::commit(d.path()).commit;
    git_in(d.path(), &["pack-refs", "--all", "--prune"]);
    assert!(!d.path().join(".git/refs/heads/main").exists());
    let f = git::commit(d.path());
    assert_all_exist(&f);
    assert!(watches(&f, "packed-refs"));
    assert!(!watches(&f, "refs/heads/main"));
    assert_eq!(f.commit, before);
}

/// Before the first commit there is no ref file at all: `refs/heads`, which
/// the first commit writes into, is watched, and no commit is recorded.
#[test]
fn an_unborn_branch_watches_the_heads_directory() {
    let d = tempfile::tempdir().unwrap();
    tree(d.path());
    git_in(d.path(), &["init", "-q", "-b", "main"]);
    let f = git::commit(d.path());
    assert_all_exist(&f);
    assert_eq!(f.commit, "");
    assert!(watches(&f, "refs/heads"));
}

/// An edit to a tracked source marks the commit `-dirty`; an untracked
/// file, or an edit outside the binary's sources, does not.
#[test]
fn edited_sources_mark_the_commit_dirty() {
    let d = committed_repo();
    let sha = git_in(d.path(), &["rev-parse", "HEAD"]);
    std::fs::write(d.path().join("README.md"), "edited\n").unwrap();
    std::fs::write(d.path().join("stages/src/new.rs"), "// untracked\n").unwrap();
    assert_eq!(git::commit(d.path()).commit, sha);
    std::fs::write(d.path().join("stages/src/lib.rs"), "// edited\n").unwrap();
    assert_eq!(git::commit(d.path()).commit, format!("{sha}-dirty"));
    git_in(d.path(), &["checkout", "--", "stages/src/lib.rs"]);
    assert_eq!(git::commit(d.path()).commit, sha);
}

/// A source tarball: no commit, and no git path watched.
#[test]
fn outside_a_checkout_no_commit_is_recorded() {
    let d = tempfile::tempdir().unwrap();
    tree(d.path());
    let f = git::commit(d.path());
    assert_all_exist(&f);
    assert_eq!(f.commit, "");
    assert!(
        f.watch
            .iter()
            .all(|p| !p.to_string_lossy().contains(".git"))
    );
}

/// A linked worktree: its own `HEAD`, the refs of the common directory.
#[test]
fn a_linked_worktree_reads_its_own_head() {
    let d = committed_repo();
    let wt = d.path().join("wt");
    git_in(
        d.path(),
        &["worktree", "add", "-q", "-b", "side", wt.to_str().unwrap()],
    );
    git_in(&wt, &["commit", "-q", "--allow-empty", "-m", "side"]);
    let f = git::commit(&wt);
    assert_all_exist(&f);
    assert_eq!(f.commit, git_in(&wt, &["rev-parse", "HEAD"]));
    assert_ne!(f.commit, git_in(d.path(), &["rev-parse", "HEAD"]));
    assert!(watches(&f, "refs/heads/side"));
}
