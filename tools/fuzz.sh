#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (clang, ASan + UBSan, in build-fuzz) and runs each for
# SECONDS (default 20) over a copy of its seed corpus and regressions (docs/fuzzing.md).
#   tools/fuzz.sh [SECONDS] [ctest arguments, e.g. -R fuzz_wire]
#   OTAFORM_FUZZ_SEED=N      libFuzzer's -seed (default 1)
#   OTAFORM_FUZZ_BUILD_DIR   the build folder (default build-fuzz)
# Needs clang, libclang-rt-14-dev (libFuzzer, sanitizer runtimes) and llvm (llvm-symbolizer).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-20}"
shift $(( $# > 0 ? 1 : 0 ))
build_dir="${OTAFORM_FUZZ_BUILD_DIR:-$root/build-fuzz}"
# Ninja for a new build folder, as tools/setup.sh.
if command -v ninja >/dev/null 2>&1; then export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Ninja}"; fi
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# RelWithDebInfo without NDEBUG: assertions (Eigen's index checks among them) stay on.
CXX=clang++ cmake -S "$root" -B "$build_dir" -DOTAFORM_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -gline-tables-only" "${launcher[@]}" >/dev/null
cmake --build "$build_dir" -j "$(nproc 2>/dev/null || echo 2)"
# One target at a time (libFuzzer uses one core per run); ctest's timeout leaves room to start.
OTAFORM_FUZZ_SECONDS="$seconds" ctest --test-dir "$build_dir" -L fuzz --output-on-failure \
  --timeout $((seconds + 300)) "$@"
