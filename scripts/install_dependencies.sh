#!/usr/bin/env bash
# Installs the Debian 12 packages the workbench builds and runs with.
# Idempotent: does nothing when every package is already installed.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libceres-dev coinor-libipopt-dev libsundials-dev
  libsuitesparse-dev libmumps-seq-dev  # AMD and MUMPS of workbench/nlp/sparse_ldl
  libboost-program-options-dev libboost-iostreams-dev libboost-filesystem-dev
  libgnuplot-iostream-dev gnuplot-nox
  libtomlplusplus-dev nlohmann-json3-dev
  libgtest-dev
  libjemalloc-dev                   # the workbench command's malloc
  clang libclang-rt-14-dev          # sanitizer build and libFuzzer targets
  lld                               # its linker (WORKBENCH_FAST_LINKER)
  slurm-wlm munge                   # tests/slurm/slurm_study_test.sh
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "dependencies: all ${#packages[@]} packages installed"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "dependencies: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
