#!/usr/bin/env bash
# Sets up whatever is missing (tools/setup.sh, building everything: after tools/paper.sh in the
# same build folder, just the tests and benchmarks), then runs the whole test suite.
#   tools/test.sh                 unit + system tests (the CI suite)
#   OTAFORM_TEST_ARGS="-L long"   extra ctest arguments, e.g. the long scale tests
#   OTAFORM_FUZZ_SECONDS=N        seconds per libFuzzer target afterwards (default 15; 0: none)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/setup.sh"
build_dir="${OTAFORM_BUILD_DIR:-$root/build}"
# Long scale tests are labelled `long` and skipped unless asked for.
# shellcheck disable=SC2086
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" \
  ${OTAFORM_TEST_ARGS:--LE long}
# Bounded fuzzing: every libFuzzer target of fuzz/ for OTAFORM_FUZZ_SECONDS s, in build-fuzz
# (clang, ASan + UBSan; docs/fuzzing.md).
fuzz_seconds="${OTAFORM_FUZZ_SECONDS:-15}"
if [[ "$fuzz_seconds" != 0 ]]; then
  "$root/tools/fuzz.sh" "$fuzz_seconds"
fi
