#!/usr/bin/env bash
# Runs the libFuzzer targets of fuzz/ (built by scripts/sanitize.sh in
# ./build-asan) for SECONDS each, PARALLEL at a time, from seed corpora of
# the shipped files (models, tasks, studies), fuzz/seeds/TARGET/ (result
# files and pi expressions) and tests/fuzz/TARGET/ (inputs that once
# failed). An input that crashes, trips a sanitizer, takes over a second or
# over 2 GB (-rss_limit_mb) is written to build-asan/fuzz/artifacts/TARGET/ and fails the
# run; make each one a fix and a regression input in tests/fuzz/TARGET/.
#
#   scripts/fuzz.sh [--time SECONDS] [--timeout SECONDS] [--parallel N]
#                   [--cpu-time SECONDS] [--build DIR] [TARGET...]
#
# --cpu-time gives each target about SECONDS of CPU instead: all targets run
# at once for SECONDS x targets / nproc of wall time (no core left idle by a
# last round with fewer targets than cores).
#
# --timeout is the wall time an input may take (libFuzzer -timeout); raise
# it only on a machine so loaded that a fast input can wait for a core.
# Defaults: 30 s, a 1 s timeout, nproc at a time, every target (model_toml task_toml
# study_toml trajectory_csv multipliers_csv summary_json pi_expression).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"

seconds=30
timeout=1
parallel="$(nproc)"
cpu_time=""
build_dir=build-asan
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --time) seconds="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    --parallel) parallel="$2"; shift 2 ;;
    --cpu-time) cpu_time="$2"; shift 2 ;;
    --build) build_dir="$2"; shift 2 ;;
    -*) echo "error: $0: unknown option '$1'" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if [ ${#targets[@]} -eq 0 ]; then
  targets=(model_toml task_toml study_toml trajectory_csv multipliers_csv
           summary_json pi_expression)
fi
if [ -n "$cpu_time" ]; then
  if ! [[ "$cpu_time" =~ ^[1-9][0-9]*$ ]]; then
    echo "error: $0: --cpu-time: expected a whole number of seconds > 0," \
      "got '$cpu_time'" >&2
    exit 2
  fi
  parallel=${#targets[@]}
  seconds=$(( (cpu_time * ${#targets[@]} + $(nproc) - 1) / $(nproc) ))
fi

work="$root/$build_dir/fuzz"
mkdir -p "$work"

# seed_corpus TARGET: the directory of its seeds (rebuilt each run; the
# corpus libFuzzer grows is kept beside it in corpus/TARGET).
seed_corpus() {
  local target="$1" seeds="$work/seeds/$1"
  rm -rf "$seeds"
  mkdir -p "$seeds" "$work/corpus/$target" "$work/artifacts/$target"
  case "$target" in
    model_toml) cp workbench/models/*.toml tests/reliability/data/*cart*.toml \
                   tests/reliability/data/overflowing_pendulum.toml "$seeds/" ;;
    task_toml) cp workbench/tasks/*.toml "$seeds/" ;;
    study_toml) cp studies/*.toml "$seeds/" ;;
  esac
  if [ -d "fuzz/seeds/$target" ]; then cp "fuzz/seeds/$target"/* "$seeds/"; fi
  if [ -d "tests/fuzz/$target" ]; then
    cp "tests/fuzz/$target"/* "$seeds/" 2>/dev/null || true
  fi
  echo "$seeds"
}

# run_target TARGET: fuzzes it; its log is $work/TARGET.log.
run_target() {
  local target="$1" binary="$root/$build_dir/fuzz/${1}_fuzzer"
  if [ ! -x "$binary" ]; then
    echo "error: $binary: expected a fuzz target (run scripts/sanitize.sh)" >&2
    return 2
  fi
  local seeds
  seeds="$(seed_corpus "$target")"
  # Data files are found from the source tree, as the tests find them.
  if nice -n 19 "$binary" "$work/corpus/$target" "$seeds" \
      -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2048 \
      -max_len=16384 -print_final_stats=1 \
      -artifact_prefix="$work/artifacts/$target/" \
      >"$work/$target.log" 2>&1; then
    local runs
    runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' \
      "$work/$target.log" | grep -o '[0-9]*$' || echo '?')"
    echo "fuzz $target: ok, $runs runs in $seconds s"
  else
    echo "fuzz $target: FAILED (log $work/$target.log, input in" \
      "$work/artifacts/$target/)"
    grep -m 5 -E 'ERROR|SUMMARY|Test unit written' "$work/$target.log" || true
    return 1
  fi
}
export -f run_target seed_corpus
export root build_dir work seconds timeout

printf '%s\n' "${targets[@]}" |
  xargs -P "$parallel" -I{} bash -c 'run_target "$@"' _ {}
