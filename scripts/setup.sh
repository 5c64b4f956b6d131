#!/usr/bin/env bash
# One command on a fresh Debian machine: install what is missing, build Release, and
# run the main job on bundled data (the zero/zero case; prints its event table).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/bin/icarus sim configs/cases/zero-zero.yaml -o out/zero-zero
