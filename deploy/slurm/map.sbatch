#!/usr/bin/env bash
# One shard of a tractive mobility map per task of a Slurm job array.
#
# Submit it as a contiguous array of N tasks (no step, e.g. --array=0-3 or --array=1-4):
#
#   MAP=/shared/maps/example.toml OUT=/shared/out/example sbatch --array=0-3 \
#     deploy/slurm/map.sbatch
#
# (sbatch passes its whole environment on by default; `--export=ALL,MAP=...,OUT=...` works
# too, but on Slurm 22.05 a variable list also makes the node load the user's login
# environment through `su - USER` before the job starts.)
#
# or let deploy/slurm/submit.sh do it (it also queues `tractive map-check` after the array).
# Task k of the array computes shard I = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of
# N = SLURM_ARRAY_TASK_COUNT, i.e. `tractive map MAP --shard I/N --out OUT`.
#
# Environment (set it for sbatch, or pass it with --export=ALL,NAME=value,...):
#   MAP       the map file (required); absolute, or relative to the submit directory
#   OUT       the output folder (required). It must be on a filesystem that every compute
#             node mounts (NFS, Lustre, GPFS, ...): all tasks write into the same dataset.
#   TRACTIVE  the tractive binary (default: `tractive` on the compute node's PATH)
#
# Resuming: each finished shard leaves OUT/shards/I-of-N.json, and `tractive map` skips a
# shard whose marker verifies against its parts. Re-submitting the same array (same MAP, OUT
# and N, and the same tractive binary on every node: another build is refused) after a
# failure, a timeout or a preemption recomputes only the shards that did not finish.
#
# Threads: each task uses --cpus-per-task CPUs (1 unless overridden on the command line,
# e.g. `sbatch --cpus-per-task=8 ...`), passed on as `tractive map --jobs`.
#
#SBATCH --job-name=tractive-map
#SBATCH --cpus-per-task=1
#SBATCH --ntasks=1
set -euo pipefail

fail() {
  echo "map.sbatch: $*" >&2
  exit 2
}

: "${MAP:?map.sbatch: MAP is not set (MAP=... OUT=... sbatch --array=0-N ...)}"
: "${OUT:?map.sbatch: OUT is not set (MAP=... OUT=... sbatch --array=0-N ...)}"
TRACTIVE="${TRACTIVE:-tractive}"

[[ -n "${SLURM_ARRAY_TASK_ID:-}" && -n "${SLURM_ARRAY_TASK_MIN:-}" \
  && -n "${SLURM_ARRAY_TASK_MAX:-}" && -n "${SLURM_ARRAY_TASK_COUNT:-}" ]] \
  || fail "not a job array task: submit with --array=0-(N-1)"

I=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))
N=$((SLURM_ARRAY_TASK_COUNT))
# An array with a step (0-6:2) or holes would number the shards wrongly; refuse it.
if ((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1 != N)); then
  fail "array ${SLURM_ARRAY_TASK_MIN}-${SLURM_ARRAY_TASK_MAX} has ${N} tasks: use a contiguous range with no step"
fi
((I >= 0 && I < N)) || fail "shard ${I}/${N} out of range"

command -v "$TRACTIVE" >/dev/null || fail "tractive binary not found: $TRACTIVE"

echo "map.sbatch: job ${SLURM_ARRAY_JOB_ID:-?}_${SLURM_ARRAY_TASK_ID} on $(hostname): shard ${I}/${N} of ${MAP} -> ${OUT}"
exec "$TRACTIVE" map "$MAP" --shard "$I/$N" --out "$OUT" --jobs "${SLURM_CPUS_PER_TASK:-1}"
