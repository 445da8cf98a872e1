#!/usr/bin/env bash
# `make test`: the whole suite (`cargo test` with the arguments given),
# then what did not run and why. A test that needs something a plain
# machine lacks is `#[ignore = "<reason>"]`; libtest prints the reason
# beside its name, and this script gathers those lines at the end, with one
# closing count over every test binary. The exit status is cargo's.
set -uo pipefail
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
"$@" 2>&1 | tee "$log"
status="${PIPESTATUS[0]}"
passed=0 failed=0 ignored=0
while read -r p f i; do
  passed=$((passed + p)) failed=$((failed + f)) ignored=$((ignored + i))
done < <(sed -nE 's/^test result: [a-zA-Z]+\. ([0-9]+) passed; ([0-9]+) failed; ([0-9]+) ignored;.*/\1 \2 \3/p' "$log")
echo
if [ "$ignored" -gt 0 ]; then
  echo "not run ($ignored), each with the reason and the command that runs it:"
  sed -nE 's/^test (.*) \.\.\. ignored, (.*)$/  \1: \2/p' "$log" | sort
  sed -nE 's/^test (.*) \.\.\. ignored$/  \1: (no reason given)/p' "$log" | sort
fi
echo "suite: $passed passed, $failed failed, $ignored skipped"
exit "$status"
