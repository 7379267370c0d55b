#!/usr/bin/env bash
# Sets up whatever is missing (tools/setup.sh --main: the packages of the build and of otaform,
# building only otaform and the processes it launches: no tests, no benchmarks), then runs the paper's experiment as a distributed deployment
# (orchestrator, channel service and one process per agent over Fast DDS).
#   tools/paper.sh [extra otaform options]    writes out/paper/
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/setup.sh" --main otaform_programs
build_dir="${OTAFORM_BUILD_DIR:-$root/build}"
cd "$root"
exec "$build_dir/bin/otaform" run scenarios/paper.json --out out/paper "$@"
