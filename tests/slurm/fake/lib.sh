# Shared by the fake Slurm client tools in this folder (sourced, not run).
#
# State lives in $FAKE_SLURM_DIR:
#   next_id            the next job id (starts at 100)
#   jobs/<id>.job      the job as submitted (shell assignments: name, out,
#                      dep_type, deps, kill_dep)
#   jobs/<id>.sh       its batch script
#   jobs/<id>.state    "<JobState> <ExitCode> <Reason>"
#   sbatch_calls       how many times sbatch was called
# and these files, written by a test, steer it:
#   sbatch_fail_at     N: the N-th sbatch call fails (exit 1, a Slurm error)
#   hold               present: no job starts (they stay PENDING)
#   forget             present: ended jobs are forgotten, as after MinJobAge
#                      (squeue omits them, scontrol: Invalid job id)
#   answers_left       N: squeue answers N more calls, then squeue, scontrol
#                      and scancel (and sbatch) fail as if the controller
#                      were down
set -euo pipefail
: "${FAKE_SLURM_DIR:?must name the state folder of the fake scheduler}"
D="$FAKE_SLURM_DIR"
J="$D/jobs"
mkdir -p "$J"

# Fails like a client whose controller does not answer (its message after
# the prefix $1), once the answers are used up; with $2 = count, this call
# uses up one answer.
controller_or_die() {
  [ -f "$D/answers_left" ] || return 0
  local n
  n="$(cat "$D/answers_left")"
  if [ "$n" -le 0 ]; then
    echo "$1Unable to contact slurm controller (connect failure)" >&2
    exit 1
  fi
  if [ "${2:-}" = count ]; then echo $((n - 1)) >"$D/answers_left"; fi
}

state_of() { cut -d' ' -f1 "$J/$1.state"; }

ended() { case "$(state_of "$1")" in PENDING | RUNNING) return 1 ;; esac; }

# Whether the scheduler still knows job $1 (exists, and not forgotten).
known() {
  [ -f "$J/$1.state" ] || return 1
  ! { [ -f "$D/forget" ] && ended "$1"; }
}

# One scheduling pass: every pending job whose dependencies have ended runs
# to its end, in id order (a job depends only on smaller ids, so one pass
# runs a whole chain). Jobs run here, synchronously, in the caller's process.
tick() {
  [ -f "$D/hold" ] && return 0
  local id f dep ok
  for id in $(cd "$J" && ls | sed -n 's/\.state$//p' | sort -n); do
    f="$J/$id.state"
    [ "$(state_of "$id")" = PENDING ] || continue
    name='' out=/dev/null dep_type='' deps='' kill_dep=''
    source "$J/$id.job"
    ok=yes
    for dep in $deps; do
      ended "$dep" || continue 2
      [ "$dep_type" = afterok ] && [ "$(state_of "$dep")" != COMPLETED ] && ok=no
    done
    if [ "$ok" = no ]; then
      # Without --kill-on-invalid-dep a real job would stay PENDING forever.
      [ "$kill_dep" = yes ] && echo "CANCELLED 0:0 DependencyNeverSatisfied" >"$f"
      continue
    fi
    echo "RUNNING 0:0 None" >"$f"
    if SLURM_JOB_ID="$id" sh "$J/$id.sh" >"$out" 2>&1 </dev/null; then
      echo "COMPLETED 0:0 None" >"$f"
    else
      echo "FAILED $?:0 NonZeroExitCode" >"$f"
    fi
  done
}
