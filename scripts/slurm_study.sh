#!/usr/bin/env bash
# Submits a study to Slurm: a job array of `workbench study --shard i/n`
# (one shard per array task, each into OUT/shards/i) and a merge job,
# dependent on the whole array finishing successfully, that joins the
# shards into OUT/study.csv and OUT/cases (`workbench study merge`).
#
#   scripts/slurm_study.sh STUDY OUT [--array-size n] [--workbench PATH]
#                          [-- SBATCH_OPTION...]
#
# --array-size n   shards, one array task each (default 4)
# --workbench PATH the workbench binary, on a path every node sees
#                  (default: $WORKBENCH, else build/workbench/cli/workbench
#                  of this checkout)
# Options after "--" go to both sbatch calls (e.g. --partition=short
# --time=01:00:00); sbatch's SBATCH_* environment variables work as usual.
# Each array task runs its shard with -j $SLURM_CPUS_PER_TASK (default 1).
# Prints "array job ID" and "merge job ID"; logs go to OUT/slurm/.
set -euo pipefail

usage() {
  echo "usage: $0 STUDY OUT [--array-size n] [--workbench PATH] [-- SBATCH_OPTION...]" >&2
  exit 2
}

root="$(cd "$(dirname "$0")/.." && pwd)"
[ $# -ge 2 ] || usage
study="$1"
out="$2"
shift 2
array_size=4
workbench="${WORKBENCH:-$root/build/workbench/cli/workbench}"
sbatch_options=()
while [ $# -gt 0 ]; do
  case "$1" in
    --array-size)
      [ $# -ge 2 ] || usage
      array_size="$2"
      shift 2
      ;;
    --workbench)
      [ $# -ge 2 ] || usage
      workbench="$2"
      shift 2
      ;;
    --)
      shift
      sbatch_options=("$@")
      break
      ;;
    *) usage ;;
  esac
done

if ! [[ "$array_size" =~ ^[1-9][0-9]*$ ]]; then
  echo "error: $0: --array-size: expected an integer >= 1, got '$array_size'" >&2
  exit 2
fi
if [ ! -f "$study" ]; then
  echo "error: $study: expected a study file (no such file)" >&2
  exit 2
fi
if [ ! -x "$workbench" ]; then
  echo "error: $workbench: expected the workbench binary (--workbench or \$WORKBENCH)" >&2
  exit 2
fi
if ! command -v sbatch >/dev/null; then
  echo "error: sbatch: expected Slurm's sbatch on PATH" >&2
  exit 2
fi
if [ -e "$out/study.csv" ]; then
  echo "error: $out: expected a new study directory (it holds study.csv)" >&2
  exit 2
fi

# Absolute paths: the jobs start in their own working directory.
study="$(cd "$(dirname "$study")" && pwd)/$(basename "$study")"
workbench="$(cd "$(dirname "$workbench")" && pwd)/$(basename "$workbench")"
mkdir -p "$out/shards" "$out/slurm"
out="$(cd "$out" && pwd)"
q() { printf '%q' "$1"; }
shard_command="$(q "$workbench") study $(q "$study") --no-progress"
shard_command+=" --shard \${SLURM_ARRAY_TASK_ID}/$array_size"
shard_command+=" -j \${SLURM_CPUS_PER_TASK:-1}"
shard_command+=" --out $(q "$out")/shards/\${SLURM_ARRAY_TASK_ID}"
array_job="$(sbatch --parsable --job-name=workbench-study \
  --array="1-$array_size" --output="$out/slurm/shard-%a.log" \
  --chdir="$out" "${sbatch_options[@]}" --wrap="$shard_command")"
array_job="${array_job%%;*}"

merge_command="$(q "$workbench") study merge"
for i in $(seq 1 "$array_size"); do
  merge_command+=" $(q "$out/shards/$i")"
done
merge_command+=" --out $(q "$out")"
merge_job="$(sbatch --parsable --job-name=workbench-study-merge \
  --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
  --output="$out/slurm/merge.log" --chdir="$out" "${sbatch_options[@]}" \
  --wrap="$merge_command")"
merge_job="${merge_job%%;*}"

echo "array job $array_job"
echo "merge job $merge_job"
