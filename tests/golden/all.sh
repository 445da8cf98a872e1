#!/usr/bin/env bash
# `make golden-all [BASE=<commit>]`: runs every experiments/*.yaml with a
# build of BASE and with this checkout's build, and compares their published
# tables (tests/golden/compare_tables.py: rows may be added, none may change
# or disappear). BASE defaults to 6494af3, the commit before the scenario
# refactor. Results stay in data/golden-all/<sha>/ and data/golden-all/current/
# (the lake makes a second call cheap); the BASE binary is built once from
# `git archive` of the commit into data/golden-all/bin/<sha>/, sharing the
# dependency build of $CARGO_TARGET_DIR.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
base="$(git rev-parse --verify "${BASE:-6494af3}^{commit}")"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/susplab-target}"
out="$root/data/golden-all"
bin="$out/bin/$base/susplab"
if [ ! -x "$bin" ]; then
  src="$out/src/$base"
  rm -rf "$src" && mkdir -p "$src"
  git archive "$base" | tar -x -C "$src"
  # The base's two crates get other package names, so that no compiled unit
  # of theirs is shared with this checkout's: cargo keys a path package's
  # units by name and version, not by path, and judges freshness by mtime,
  # so a shared unit lets one tree's build pass for the other's. The
  # dependency tree is shared (the build directory is make's).
  sed -i '0,/^name = "susplab"$/s//name = "susplab-golden-base"/' "$src/pipeline/Cargo.toml"
  sed -i 's/^name = "susplab-stages"$/name = "susplab-stages-golden-base"/' "$src/stages/Cargo.toml"
  sed -i 's/package = "susplab-stages"/package = "susplab-stages-golden-base"/' "$src/Cargo.toml"
  echo "golden-all: building $base"
  (cd "$src" && CARGO_BUILD_BUILD_DIR="$CARGO_TARGET_DIR" CARGO_TARGET_DIR="$src/target" \
     cargo build --release -p susplab-golden-base --bin susplab)
  mkdir -p "$(dirname "$bin")"
  cp "$src/target/release/susplab" "$bin"
  rm -rf "$src"
fi
if [ ! -d "$out/experiments/$base" ]; then
  mkdir -p "$out/experiments/$base"
  git archive "$base" experiments | tar -x -C "$out/experiments/$base"
fi
current="$CARGO_TARGET_DIR/release/susplab"
for f in "$out/experiments/$base"/experiments/*.yaml; do
  name="$(basename "$f")"
  echo "golden-all: $name at $base"
  "$bin" -q --data "$out/$base" run "$f"
  echo "golden-all: $name here"
  "$current" -q --data "$out/current" run "experiments/$name"
done
python3 tests/golden/compare_tables.py "$out/$base/experiments" "$out/current/experiments"
