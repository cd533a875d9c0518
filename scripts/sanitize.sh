#!/usr/bin/env bash
# The sanitizer build in ./build-asan: clang++ at -O1 without debug info,
# AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer,
# aborting on the first report, and the libFuzzer targets of fuzz/ built
# from the same objects (scripts/fuzz.sh runs them).
#
#   scripts/sanitize.sh          the CTest label "sanitize": file readers,
#                                model, collocation, NLP assembly and the
#                                command line (tests/CMakeLists.txt)
#   scripts/sanitize.sh --all    every test (the long solver tests too)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_dependencies.sh

scope=sanitize
case "${1:-}" in
  "") ;;
  --all) scope=all ;;
  *) echo "error: $0: unknown option '$1', expected --all" >&2; exit 2 ;;
esac

build_dir=build-asan
generator=()  # Ninja for a new build folder, as in scripts/build.sh
if [ ! -f "$build_dir/CMakeCache.txt" ]; then generator=(-G Ninja); fi
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS_RELEASE="-O1" \
  -DWORKBENCH_SANITIZE=ON -DWORKBENCH_FUZZ=ON >/dev/null
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
if [ "$scope" = all ]; then
  cmake --build "$build_dir" -j"$(nproc)"
  ctest --test-dir "$build_dir" -j"$(nproc)" --output-on-failure --timeout 1200
else
  cmake --build "$build_dir" -j"$(nproc)" --target sanitize_tests fuzz_targets
  ctest --test-dir "$build_dir" -j"$(nproc)" -L '^sanitize$' \
    --output-on-failure --timeout 600
fi
