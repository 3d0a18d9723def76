#!/usr/bin/env bash
# Installs the dependencies, checks the formatting (clang-format), builds everything, and runs every test:
# the release build (CPU, GPU on a headless EGL context - Mesa llvmpipe without a GPU - the command line,
# golden images, the install test), then an ASan + UBSan build of the CPU modules and their tests, then the
# loaders' fuzz targets (clang, libFuzzer): every seed and past finding replayed, and 20000 fixed-seed
# mutations each, bounded by count rather than time (docs/limits.md; scripts/fuzz.sh SECONDS for a
# long run).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/check-format.sh
jobs=$(nproc)
cmake --preset release
cmake --build --preset release -j "$jobs"
ctest --preset release
cmake --preset asan
cmake --build --preset asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --preset asan
scripts/fuzz.sh --runs 20000
echo "arlight: all tests passed"
