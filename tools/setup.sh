#!/usr/bin/env bash
# Sets up whatever is missing on a Debian 12 machine and builds otaform.
#   tools/setup.sh            install missing packages (as root), configure, build all into build/
#   tools/setup.sh TARGET...  the same, building only these CMake targets (and what they need),
#                             e.g. otaform_programs: otaform and the processes it launches
#   tools/setup.sh --main TARGET...
#                             only what the main job needs (tools/paper.sh): the packages of the
#                             build and of otaform itself, none of the tests'; a new build folder
#                             is configured without tests and benchmarks (a later tools/setup.sh
#                             without --main turns them on and builds just the rest)
#   OTAFORM_BUILD_DIR=dir     build somewhere else
#   OTAFORM_BUILD_TYPE=Debug  another CMake build type (default Release)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${OTAFORM_BUILD_DIR:-$root/build}"
build_type="${OTAFORM_BUILD_TYPE:-Release}"
main_only=false
if [[ "${1:-}" == "--main" ]]; then
  main_only=true
  shift
fi

# The Debian packages of the build and of otaform at run time: the compiler and build tools,
# Fast DDS with its IDL compiler, the libraries, gnuplot (the figures) and openssl (otaform
# security init).
packages=(
  build-essential cmake ninja-build pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen
  libeigen3-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libvalijson-dev libcli11-dev
  zlib1g-dev libzstd-dev libwebsocketpp-dev libasio-dev
  gnuplot-nox procps openssl
)
# And those of the tests, benchmarks and tools (clang, libclang-rt-14-dev and llvm: the libFuzzer
# build of tools/fuzz.sh, run by tools/test.sh; clang-format: tests/format; fastdds-tools: the
# discovery-server tests' own `fastdds discovery` server; iproute2 and iptables: the multi-host tests' network namespaces and
# their packet loss and partitions; podman and the rest of its line: tools/image.sh and the
# container tests, ctest -L containers, which write their own containers.conf (runc, ulimits) and
# pass it in CONTAINERS_CONF, leaving /etc/containers alone; busybox-static is the image's shell;
# python3-yaml and docker-compose, whose `config` needs no engine, check the compose and
# Kubernetes files; cyclonedds-dev and cyclonedds-tools (idlc): Eclipse Cyclone DDS, the second
# DDS vendor the ROS 2 topics of --ros2 are tested against, tests/system/ros2_peer.c,
# docs/ros2.md).
test_packages=(
  libgtest-dev libgmock-dev libbenchmark-dev fastdds-tools
  iproute2 iptables
  clang libclang-rt-14-dev llvm clang-format
  podman podman-compose runc netavark aardvark-dns slirp4netns uidmap busybox-static python3-yaml
  docker-compose
  # The container tests' docker case: dockerd (no systemd needed: the test starts its own daemon,
  # with its own socket and roots, and stops it) and Debian's docker client; nftables (nft): the
  # discovery-server case drops multicast on its podman network's bridge.
  docker.io nftables
  # The ROS 2 topics' test peer (tests/system/ros2_peer.c): Eclipse Cyclone DDS and its idlc.
  cyclonedds-dev cyclonedds-tools
  # gdb: the system test that kills an agent while it holds a lock of Fast DDS's shared-memory
  # transport (it stops the agent at that instant; tests/system/runtime_test.cc).
  gdb
  # The Python module (python/, docs/python.md; the full build makes it, tools/paper.sh does
  # not): pybind11, Python's headers and numpy; its tests: pytest, scipy (sparse H_k),
  # matplotlib (the example's figure), venv, setuptools and wheel (pip install from the checkout
  # without downloading a build backend).
  pybind11-dev python3-dev python3-numpy python3-pytest python3-scipy python3-matplotlib
  python3-venv python3-setuptools python3-wheel
)
if ! $main_only; then packages+=("${test_packages[@]}"); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# node and npm: the test-side readers from the npm registry (tests/mcap: the official MCAP
# library; tests/live: Foxglove's WebSocket protocol client). Debian's, unless a node with its
# npm is already there (e.g. from NodeSource).
if ! $main_only && { ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; }; then
  missing+=(nodejs npm)
fi
if ((${#missing[@]})); then
  echo "otaform setup: installing ${missing[*]}"
  if [[ $(id -u) -ne 0 ]]; then
    echo "otaform setup: missing packages and not root; run as root or install: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

jobs="$(nproc 2>/dev/null || echo 2)"
# Ninja (ninja-build) for a new build folder: it keeps both cores busy across target boundaries,
# where make's recursive build waits for each library. CMake reads CMAKE_GENERATOR only when the
# folder has no cache yet, so a folder configured before keeps its generator.
if command -v ninja >/dev/null 2>&1; then export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Ninja}"; fi
# The tests and benchmarks: on, unless this is the main job's set-up of a new folder (an existing
# folder keeps its configuration then, so tools/paper.sh after tools/test.sh builds nothing new).
options=()
if ! $main_only; then
  options=(-DOTAFORM_BUILD_TESTS=ON -DOTAFORM_BUILD_BENCH=ON)
elif [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
  options=(-DOTAFORM_BUILD_TESTS=OFF -DOTAFORM_BUILD_BENCH=OFF)
fi
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" ${options[@]+"${options[@]}"} \
  >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$build_dir" -j "$jobs" ${targets[@]+"${targets[@]}"}
