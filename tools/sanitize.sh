#!/usr/bin/env bash
# Builds the unit tests (core, config, output, sim, analysis, deploy, idl, runtime, orchestrator),
# the fuzz replays and otaform (deploy_manifests writes its compose and Kubernetes files) with
# AddressSanitizer + UndefinedBehaviorSanitizer (float-cast-overflow included, every report
# fatal) in build-asan, and runs them (docs/fuzzing.md). The system tests are not part of it.
#   tools/sanitize.sh [ctest arguments, e.g. -R Wmac]
#   CXX=clang++ tools/sanitize.sh     the same with clang (default: the system's c++, g++)
#   OTAFORM_ASAN_BUILD_DIR            the build folder (default build-asan)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${OTAFORM_ASAN_BUILD_DIR:-$root/build-asan}"
# Ninja for a new build folder, as tools/setup.sh.
if command -v ninja >/dev/null 2>&1; then export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Ninja}"; fi
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# RelWithDebInfo without NDEBUG: assertions (Eigen's index checks among them) stay on.
cmake -S "$root" -B "$build_dir" -DOTAFORM_SANITIZE=ON -DOTAFORM_BUILD_BENCH=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" "${launcher[@]}" \
  >/dev/null
targets=(otaform_core_tests otaform_config_tests otaform_output_tests otaform_sim_tests
         otaform_analysis_tests otaform_deploy_tests otaform_idl_tests otaform_runtime_tests
         otaform_orchestrator_tests otaform
         otaform_replay_scenario otaform_replay_trace otaform_replay_channel_command
         otaform_replay_wire)
cmake --build "$build_dir" -j "$(nproc 2>/dev/null || echo 2)" --target "${targets[@]}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" "$@"
