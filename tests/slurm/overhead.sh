#!/usr/bin/env bash
# Measures what the Slurm path costs per node on the running cluster
# (`make slurm-up`), separately: the sbatch call, a trivial job's turnaround
# (scheduling, start, teardown), a chain of dependent trivial jobs, the
# throughput of separate jobs against one job array, the
# start-up of `run --node` on a cached node, and `quick` (and with
# `--thesis` also `thesis`) run locally and through Slurm. The README's
# "Overhead per node" table comes from this script.
set -euo pipefail
cd "$(dirname "$0")/../.."
SUSPLAB="${SUSPLAB:-${CARGO_TARGET_DIR:-$HOME/.cache/susplab-target}/release/susplab}"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
now() { echo "${EPOCHREALTIME/./}"; }            # microseconds
gone() { [ -z "$(squeue -h -j "$1" -o %i 2>/dev/null)" ]; }
stats() { # label, then values in microseconds
  local label="$1"; shift
  printf '%s\n' "$@" | awk -v l="$label" '{s+=$1; if(NR==1||$1<mn)mn=$1; if($1>mx)mx=$1}
    END{printf "%-44s mean %7.3f s  min %7.3f s  max %7.3f s  (n=%d)\n", l, s/NR/1e6, mn/1e6, mx/1e6, NR}'
}

sb() { sbatch --parsable -o /dev/null --job-name=susplab:overhead "$@" --wrap=true; }

lat=(); ids=()
for _ in $(seq 20); do
  t=$(now); ids+=("$(sb)"); lat+=($(( $(now) - t )))
done
stats "sbatch call (submission only)" "${lat[@]}"
for id in "${ids[@]}"; do until gone "$id"; do sleep 0.05; done; done

turn=()
for _ in $(seq 10); do
  t=$(now); id="$(sb)"
  until gone "$id"; do sleep 0.02; done
  turn+=($(( $(now) - t )))
done
stats "trivial job, submit to end" "${turn[@]}"

t=$(now); prev="$(sb)"
for _ in $(seq 6); do prev="$(sb --dependency=afterok:"$prev")"; done
until gone "$prev"; do sleep 0.02; done
chain=$(( $(now) - t ))
awk -v c="$chain" 'BEGIN{printf "%-44s %7.3f s, %5.3f s per level\n", "chain of 7 afterok trivial jobs", c/1e6, c/7e6}'

# Throughput: 60 separate trivial jobs against one array of 60 tasks.
t=$(now); ids=()
for _ in $(seq 60); do ids+=("$(sb)"); done
for id in "${ids[@]}"; do until gone "$id"; do sleep 0.05; done; done
jobs=$(( $(now) - t ))
t=$(now); arr="$(sb --array=0-59)"
while [ -n "$(squeue -h -r -j "$arr" -o %i 2>/dev/null)" ]; do sleep 0.05; done
array=$(( $(now) - t ))
awk -v j="$jobs" -v a="$array" 'BEGIN{printf "%-44s %7.2f s jobs, %7.2f s array (%5.3f / %5.3f s per task)\n",
  "60 trivial jobs against an array of 60", j/1e6, a/1e6, j/60e6, a/60e6}'

run_local() { # experiment file -> wall seconds of a cold local run
  local d; d="$(mktemp -d -p "$WORK")"
  local t; t=$(now)
  "$SUSPLAB" --data "$d" -q run "$1" 2>/dev/null
  echo $(( $(now) - t ))
}
run_slurm() {
  local d; d="$(mktemp -d -p "$WORK")"
  local t; t=$(now)
  "$SUSPLAB" --data "$d" -q run --executor slurm "$1" 2>/dev/null
  echo $(( $(now) - t ))
}

quick=experiments/quick.yaml
d="$WORK/cached"; "$SUSPLAB" --data "$d" -q run "$quick" 2>/dev/null
key="$("$SUSPLAB" --data "$d" plan --json "$quick" 2>/dev/null |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["nodes"][-1]["key"])')"
cached=()
for _ in $(seq 10); do
  t=$(now); "$SUSPLAB" --data "$d" -q run "$quick" --node "$key" 2>/dev/null
  cached+=($(( $(now) - t )))
done
stats "run --node of a cached node" "${cached[@]}"

exps=("$quick")
[ "${1:-}" = --thesis ] && exps+=(experiments/thesis.yaml)
for e in "${exps[@]}"; do
  n="$("$SUSPLAB" --data "$WORK/plan" plan --json "$e" 2>/dev/null |
    python3 -c 'import json,sys; print(len(json.load(sys.stdin)["nodes"]))')"
  l=$(run_local "$e"); s=$(run_slurm "$e")
  awk -v e="$e" -v n="$n" -v l="$l" -v s="$s" 'BEGIN{
    printf "%-44s local %7.2f s  slurm %7.2f s  (+%5.3f s per node)\n",
      e " (" n " nodes)", l/1e6, s/1e6, (s-l)/n/1e6}'
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) CPUs"
