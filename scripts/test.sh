#!/usr/bin/env bash
# Builds with warnings as errors and runs the whole test suite, then builds and runs
# it again under AddressSanitizer + UndefinedBehaviorSanitizer, then runs each libFuzzer
# harness for 10 s (clang, ASan + UBSan, built at -O0 to keep CI short; scripts/fuzz.sh).
# Used by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"
bash scripts/install-deps.sh
echo "== Release build, -Werror =="
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DICARUS_WERROR=ON
cmake --build build -j"$jobs"
(cd build && ctest --output-on-failure -j"$jobs")
echo "== ${SECONDS} s: AddressSanitizer + UndefinedBehaviorSanitizer build =="
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DICARUS_WERROR=ON -DICARUS_SANITIZE=ON \
  -DICARUS_BUILD_BENCH=OFF
cmake --build build-asan -j"$jobs"
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j"$jobs")
echo "== ${SECONDS} s: libFuzzer harnesses, 10 s each (a longer run: bash scripts/fuzz.sh 3600) =="
FUZZ_OPT=-O0 bash scripts/fuzz.sh 10
echo "== ${SECONDS} s: done"
