#!/usr/bin/env bash
# Configures and builds the workbench (Release) in ./build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_dependencies.sh
# Ninja for a new build folder: it compiles a target's objects while the
# libraries it links are still being built, which keeps both cores busy.
generator=()
if [ ! -f build/CMakeCache.txt ]; then generator=(-G Ninja); fi
cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
