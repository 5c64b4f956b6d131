#!/usr/bin/env bash
# One command on a fresh Debian machine: install what is missing, build Release, and
# run the main jobs on bundled data: the zero/zero case (its event table), the joint
# fit of the three bundled sled records (its parameter table and report), and a rerun
# of the bundled validated cases (their checks).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
source scripts/configure.sh
configure build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/bin/icarus sim configs/cases/zero-zero.yaml -o out/zero-zero
./build/bin/icarus fit configs/fits/sled-joint.yaml -o out/fit-sled-joint
./build/bin/icarus rerun
echo "setup: the fit report is out/fit-sled-joint/report.html (open it in a browser; report.md beside it),"
echo "       the validated cases' rerun report out/rerun/rerun.html"
