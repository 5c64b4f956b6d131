#!/usr/bin/env bash
# One command on a fresh Debian machine: install what is missing, build Release, and
# run the main jobs on bundled data: the zero/zero case (its event table), then the
# joint fit of the three bundled sled records (its parameter table).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
source scripts/configure.sh
configure build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/bin/icarus sim configs/cases/zero-zero.yaml -o out/zero-zero
./build/bin/icarus fit configs/fits/sled-joint.yaml -o out/fit-sled-joint
