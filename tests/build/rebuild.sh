#!/usr/bin/env bash
# A build that recompiles nothing when nothing changed (issue: the build
# script watched `.git/packed-refs`, which a `git init` repository lacks).
#
# In a fresh `git init` repository holding a copy of this checkout's tracked
# files, with one commit and no packed-refs:
#   1. two `cargo build --release` calls: the second compiles nothing and
#      reports every workspace crate Fresh;
#   2. `git commit --allow-empty`: the next build recompiles the engine
#      (`susplab`) once and nothing else, the binary reports the new commit,
#      and a run records it in its provenance (manifest and lake metadata);
#      the build after that is Fresh again.
# Builds with make's $CARGO_TARGET_DIR as cargo's build directory, so the
# dependency tree is shared and the copy's own two crates compile once in
# release (a few minutes), while its binary goes to the copy's own target
# directory and leaves make's untouched.
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
export CARGO_BUILD_BUILD_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/susplab-target}"
export CARGO_TERM_COLOR=never
work="$(mktemp -d /tmp/susplab-rebuild.XXXXXX)"
export CARGO_TARGET_DIR="$work/target"
trap 'rm -rf "$work"' EXIT

fail() { echo "rebuild: FAIL: $*" >&2; exit 1; }
build() { (cd "$work" && cargo build --release --locked -v 2>&1); }
# (`--locked` holds: the lock was brought up to the renamed packages above.)
compiled() { grep -E '^ *Compiling ' <<<"$1" || true; }

# The tracked files as they are in this working tree. The copy's two crates
# get other package names so that none of their compiled units is shared
# with this checkout's (cargo keys a path package's units by name and
# version, not by path); the build script, the sources and the lock's
# dependency versions are the same.
(cd "$src" && git ls-files -z | xargs -0 cp --parents -t "$work")
sed -i '0,/^name = "susplab"$/s//name = "susplab-rebuild-check"/' "$work/pipeline/Cargo.toml"
sed -i 's/^name = "susplab-stages"$/name = "susplab-stages-rebuild-check"/' "$work/stages/Cargo.toml"
sed -i 's/package = "susplab-stages"/package = "susplab-stages-rebuild-check"/' "$work/Cargo.toml"
(cd "$work" && cargo update --workspace --offline -q)
export GIT_AUTHOR_NAME=rebuild GIT_AUTHOR_EMAIL=rebuild@example.invalid
export GIT_COMMITTER_NAME=rebuild GIT_COMMITTER_EMAIL=rebuild@example.invalid
(cd "$work" && git init -q -b main && git add -A && git commit -q -m one)
[ ! -e "$work/.git/packed-refs" ] || fail "the fresh repository has packed-refs"

echo "rebuild: first build of the copy"
build >/dev/null
out="$(build)"
c="$(compiled "$out")"
[ -z "$c" ] || fail "second build compiled: $c"
for crate in susplab-rebuild-check susplab-stages-rebuild-check; do
  grep -qE "^ *Fresh $crate v" <<<"$out" || fail "$crate not reported Fresh"
done
echo "rebuild: second build compiled nothing (both workspace crates Fresh)"

(cd "$work" && git commit -q --allow-empty -m two)
sha="$(cd "$work" && git rev-parse HEAD)"
out="$(build)"
c="$(compiled "$out")"
[ "$(grep -c . <<<"$c")" = 1 ] && grep -qE 'Compiling susplab-rebuild-check v' <<<"$c" \
  || fail "after a commit, expected one rebuild of the engine, got: $c"
bin="$work/target/release/susplab"
"$bin" --version | grep -q "commit $sha" || fail "binary reports $("$bin" --version), not $sha"
out="$(build)"
c="$(compiled "$out")"
[ -z "$c" ] || fail "the build after the commit's rebuild compiled: $c"
echo "rebuild: a commit rebuilt the engine once; the next build compiled nothing"

(cd "$work" && "$bin" -q run experiments/quick.yaml >/dev/null)
grep -q "\"git_commit\": *\"$sha\"" "$work/data/experiments/quick/manifest.json" \
  || fail "manifest.json does not record $sha"
f="$(ls "$work"/data/lake/tables/*.parquet | head -1)"
(cd "$work" && "$bin" show "$f") | grep -q "$sha" || fail "$f does not record $sha"
echo "rebuild: a run records commit $sha (manifest.json, lake metadata)"
echo "rebuild: ok"
