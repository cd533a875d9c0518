#!/usr/bin/env bash
# Integration test of scripts/slurm_study.sh on a real Slurm: starts a
# single-node cluster on localhost (tests/slurm/slurm_cluster.sh), submits
# studies/tiny.toml as a job array of 2 shards and its merge job, waits for
# both, and checks the merged study.csv equals a local -j 2 run of the same
# study apart from the time columns (solve_time, case_time). Stops the
# cluster on exit.
#
#   tests/slurm/slurm_study_test.sh [WORKBENCH_BINARY]
#       (default build/workbench/cli/workbench)
#
# Exit 0 on success, 1 on a failure, 77 when Slurm or munge is not
# installed (scripts/install_dependencies.sh installs them).
set -euo pipefail
cd "$(dirname "$0")/../.."
root="$(pwd)"
workbench="${1:-build/workbench/cli/workbench}"
workbench="$(cd "$(dirname "$workbench")" && pwd)/$(basename "$workbench")"
for command in munged slurmctld slurmd sbatch squeue sinfo; do
  if ! command -v "$command" >/dev/null; then
    echo "slurm test: skipped ($command not installed)"
    exit 77
  fi
done
if [ ! -x "$workbench" ]; then
  echo "error: $workbench: expected the workbench binary (scripts/build.sh)" >&2
  exit 1
fi

# shellcheck source=tests/slurm/slurm_cluster.sh
source tests/slurm/slurm_cluster.sh
# Ports of our own, so that concurrent runs on one machine do not meet.
export SLURM_TEST_PORT="${SLURM_TEST_PORT:-$((20000 + ($$ % 10000) * 2))}"
tmp="$(mktemp -d /tmp/workbench_slurm_test.XXXXXX)"
cleanup() {
  slurm_cluster_stop
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "slurm test: FAILED: $*" >&2
  for log in "$tmp"/slurm/slurm/*.log "$tmp"/cluster/log/slurm*.log; do
    [ -f "$log" ] && { echo "--- $log" >&2; tail -n 20 "$log" >&2; }
  done
  exit 1
}

start=$(date +%s)
slurm_cluster_start "$tmp/cluster" || fail "the cluster did not start"
submitted="$(bash scripts/slurm_study.sh studies/tiny.toml "$tmp/slurm" \
  --array-size 2 --workbench "$workbench")" || fail "submission"
array_job="$(echo "$submitted" | awk '/^array job/ {print $3}')"
merge_job="$(echo "$submitted" | awk '/^merge job/ {print $3}')"
[ -n "$array_job" ] && [ -n "$merge_job" ] || fail "no job ids in '$submitted'"

# Both jobs leave the queue when done (or when the merge is cancelled
# because a shard failed).
for _ in $(seq 1 600); do
  if [ -z "$(squeue -h -j "$array_job,$merge_job" 2>/dev/null)" ]; then break; fi
  sleep 0.5
done
[ -z "$(squeue -h -j "$array_job,$merge_job" 2>/dev/null)" ] ||
  fail "jobs still queued after 300 s"
slurm_seconds=$(($(date +%s) - start))
for shard in 1 2; do
  [ -f "$tmp/slurm/shards/$shard/study.csv" ] ||
    fail "shard $shard (array task ${array_job}_$shard) wrote no study.csv"
done
[ -f "$tmp/slurm/study.csv" ] || fail "merge job $merge_job wrote no study.csv"

"$workbench" study studies/tiny.toml -j 2 --no-progress --out "$tmp/local" \
  >/dev/null || fail "the local -j 2 run"

# study.csv without its *_time [s] columns.
without_times() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) drop[i] = ($i ~ /_time \[s\]$/) }
           { line = ""; for (i = 1; i <= NF; ++i) if (!drop[i])
               line = line (line == "" ? "" : ",") $i; print line }' "$1"
}
if ! diff <(without_times "$tmp/local/study.csv") \
    <(without_times "$tmp/slurm/study.csv") >"$tmp/diff.txt"; then
  cat "$tmp/diff.txt" >&2
  fail "merged study.csv differs from the local -j 2 run"
fi
rows=$(($(wc -l <"$tmp/slurm/study.csv") - 1))
echo "slurm test: ok: array job $array_job (2 shards), merge job $merge_job," \
  "$rows cases in ${slurm_seconds} s; merged study.csv equals the local" \
  "-j 2 run apart from the time columns"
