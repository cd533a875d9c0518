#!/usr/bin/env bash
# README command 1: install, build, and run the main job: the shipped gait
# task (thesis Table 4.2) solved, measured and drawn.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
workbench=./build/workbench/cli/workbench
out=results/gait
$workbench model info walker
status=0
$workbench solve gait --out "$out" || status=$?
if [ "$status" -ne 0 ] && [ "$status" -ne 3 ]; then exit "$status"; fi
# Exit 3 (the solve did not converge) still leaves the last iterate to study.
$workbench analyze "$out" || [ $? -eq 3 ]
$workbench plot "$out"
echo "main job: gait result in $(pwd)/$out (summary.json, trajectory.csv," \
  "dense.csv, errors.csv, replay.csv, rollout.csv, figures/)"
exit "$status"
