#!/usr/bin/env bash
# README command 1: install, build, and run the main job on the shipped
# default model.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=results/walker_fall
./build/workbench/cli/workbench model info walker
./build/workbench/cli/workbench simulate walker --init "standing, v:x=-1, v:theta=2" \
  --time 2 --out "$out"
echo "main job: results in $(pwd)/$out"
