#!/usr/bin/env bash
# Submit a tractive mobility map to Slurm: a TASKS-task job array of deploy/slurm/map.sbatch
# (one shard per task), then a `tractive map-check OUT_DIR` job that starts only once every
# task of the array has succeeded.
#
#   deploy/slurm/submit.sh [--wait] MAP.toml OUT_DIR TASKS [extra sbatch args...]
#
# Extra arguments go to both sbatch calls (e.g. --partition=..., --account=..., --time=...,
# --cpus-per-task=8); `--wait` may stand anywhere among them. Environment:
#   TRACTIVE  the binary the jobs run (default: `tractive` on the compute nodes' PATH; a path
#             with a slash is made absolute here)
#   LOG_DIR   if set, job logs go to LOG_DIR/map-<array>_<task>.out and LOG_DIR/map-check-<id>.out
#             (created here); otherwise sbatch's default, slurm-<id>.out in the current folder
#   POLL_SECONDS  how often --wait polls the queue (default 1)
#
# OUT_DIR must be on a filesystem shared by all compute nodes. Submitting again with the
# same MAP, OUT_DIR and TASKS resumes: shards that completed before are skipped.
#
# Prints the two job ids ("array job ID", "check job ID"). Without --wait it exits once both
# are queued. With --wait it blocks until both have left the queue and exits 0 only if every
# array task COMPLETED and the check job COMPLETED with exit code 0; otherwise 1, with the
# failed jobs' states, exit codes and log paths on stderr. (It does not rely on
# `sbatch --wait` of the check job alone: when an array task fails, the check job is
# cancelled for its never-satisfied dependency, and `sbatch --wait` of a cancelled job that
# never ran exits 0 on Slurm 22.05. So both jobs are polled with squeue and their final
# states read with scontrol, or sacct where accounting is set up.)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)"

usage() {
  echo "usage: submit.sh [--wait] MAP.toml OUT_DIR TASKS [extra sbatch args...]" >&2
  exit 2
}

wait_for=0
args=()
for a in "$@"; do
  if [[ "$a" == "--wait" || "$a" == "-W" ]]; then
    wait_for=1
  else
    args+=("$a")
  fi
done
((${#args[@]} >= 3)) || usage
map="${args[0]}"
out="${args[1]}"
tasks="${args[2]}"
extra=("${args[@]:3}")

[[ "$tasks" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: TASKS must be a positive integer, not '$tasks'" >&2; exit 2; }
[[ -f "$map" ]] || { echo "submit.sh: no such map file: $map" >&2; exit 2; }

# Absolute paths: the jobs may start in another folder (and on another node).
map="$(cd "$(dirname "$map")" && pwd -P)/$(basename "$map")"
# (OUT_DIR itself is left for `tractive map` to create.)
[[ "$out" == /* ]] || out="$PWD/$out"
tractive="${TRACTIVE:-tractive}"
if [[ "$tractive" == */* ]]; then
  [[ -x "$tractive" ]] || { echo "submit.sh: not an executable: $tractive" >&2; exit 2; }
  tractive="$(cd "$(dirname "$tractive")" && pwd -P)/$(basename "$tractive")"
fi

array_log=()
check_log=()
if [[ -n "${LOG_DIR:-}" ]]; then
  mkdir -p "$LOG_DIR"
  log_dir="$(cd "$LOG_DIR" && pwd -P)"
  array_log=(--output="$log_dir/map-%A_%a.out")
  check_log=(--output="$log_dir/map-check-%j.out")
fi

# The jobs get MAP, OUT and TRACTIVE through sbatch's own environment and a plain
# --export=ALL. (Not --export=ALL,MAP=...: with a variable list, Slurm 22.05 also loads the
# user's login environment on the node, running `su - USER` before each job starts, which
# is slower and depends on the login profile; and a list cannot hold a value with a comma.)
# `--parsable` prints "id" or "id;cluster".
array_id=$(MAP="$map" OUT="$out" TRACTIVE="$tractive" sbatch --parsable --export=ALL \
  --array="0-$((tasks - 1))" "${array_log[@]}" "${extra[@]}" "$here/map.sbatch")
array_id="${array_id%%;*}"
echo "array job $array_id"

# The check job reads OUT and TRACTIVE from its environment, so --wrap needs no quoting.
# shellcheck disable=SC2016 # expanded by the job's shell, not here
# --kill-on-invalid-dep=yes: if a task fails, the check job is cancelled instead of pending
# forever with reason DependencyNeverSatisfied.
check_id=$(OUT="$out" TRACTIVE="$tractive" sbatch --parsable --export=ALL \
  --job-name=tractive-map-check \
  --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
  "${check_log[@]}" "${extra[@]}" \
  --wrap='exec "$TRACTIVE" map-check "$OUT"')
check_id="${check_id%%;*}"
echo "check job $check_id"

((wait_for)) || exit 0

poll="${POLL_SECONDS:-1}"
errors=0
# squeue lists a job while it is pending, running or completing; finished jobs drop out of
# its default view. A job whose record the controller already purged gives "Invalid job id".
while :; do
  if queued=$(squeue -h -o '%i' -j "$array_id,$check_id" 2>&1); then
    errors=0
    [[ -z "$queued" ]] && break
  elif [[ "$queued" == *"Invalid job id"* ]]; then
    break
  else
    errors=$((errors + 1))
    if ((errors >= 30)); then
      echo "submit.sh: squeue keeps failing: $queued" >&2
      exit 1
    fi
  fi
  sleep "$poll"
done

# Final state of every job record of ID (one line per array task): "jobid state exitcode log".
final_states() {
  local id="$1" lines
  if lines=$(scontrol -o show job "$id" 2>/dev/null) && [[ -n "$lines" ]]; then
    awk '{
      jid = ""; task = ""; st = ""; ec = ""; path = ""
      for (i = 1; i <= NF; i++) {
        split($i, kv, "=")
        if (kv[1] == "JobId") jid = kv[2]
        else if (kv[1] == "ArrayJobId") jid = kv[2]
        else if (kv[1] == "ArrayTaskId") task = kv[2]
        else if (kv[1] == "JobState") st = kv[2]
        else if (kv[1] == "ExitCode") ec = kv[2]
        else if (kv[1] == "StdOut") path = substr($i, 8)
      }
      if (task != "") jid = jid "_" task
      print jid, st, ec, path
    }' <<<"$lines"
    return 0
  fi
  # The controller forgot the job (MinJobAge passed): ask the accounting database, if any.
  if lines=$(sacct -n -X -P -j "$id" -o JobID,State,ExitCode 2>/dev/null) && [[ -n "$lines" ]]; then
    awk -F'|' '{ split($2, s, " "); print $1, s[1], $3, "-" }' <<<"$lines"
    return 0
  fi
  return 1
}

status=0
for id in "$array_id" "$check_id"; do
  if ! states=$(final_states "$id"); then
    echo "submit.sh: job $id: final state unknown (no record in scontrol or sacct)" >&2
    status=1
    continue
  fi
  while read -r jid st ec log; do
    if [[ "$st" != COMPLETED || "$ec" != 0:0 ]]; then
      echo "submit.sh: job $jid $st (exit code $ec), log: $log" >&2
      status=1
    fi
  done <<<"$states"
done
if ((status == 0)); then
  echo "submit.sh: array job $array_id ($tasks tasks) and check job $check_id completed"
fi
exit "$status"
