#!/usr/bin/env bash
# Sets up whatever is missing on a Debian 12 machine and builds otaform.
#   tools/setup.sh            install missing packages (as root), configure, build all into build/
#   tools/setup.sh TARGET...  the same, building only these CMake targets (and what they need),
#                             e.g. otaform_programs: otaform and the processes it launches
#   OTAFORM_BUILD_DIR=dir     build somewhere else
#   OTAFORM_BUILD_TYPE=Debug  another CMake build type (default Release)
# The configuration is the same whatever is built, so a later full build in the same folder
# builds just the rest.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${OTAFORM_BUILD_DIR:-$root/build}"
build_type="${OTAFORM_BUILD_TYPE:-Release}"

# Every Debian package the build, the tests and the plots use (clang, libclang-rt-14-dev and
# llvm: the libFuzzer build of tools/fuzz.sh, run by tools/test.sh; iproute2 and iptables: the
# multi-host tests' network namespaces and their packet loss and partitions; zlib: the CRC of
# MCAP recordings; libwebsocketpp-dev and libasio-dev, header-only (websocketpp over standalone
# asio): the live view's Foxglove WebSocket server, --live; podman and the rest of its line:
# tools/image.sh and the container tests, ctest -L containers, which write their own
# containers.conf (runc, ulimits) and pass it in CONTAINERS_CONF, leaving /etc/containers alone;
# busybox-static is the image's shell; python3-yaml and docker-compose, whose `config` needs no
# engine, check the compose and Kubernetes files;
# cyclonedds-dev and cyclonedds-tools (idlc): Eclipse Cyclone DDS, the second DDS vendor the ROS 2
# topics of --ros2 are tested against, tests/system/ros2_peer.c, docs/ros2.md).
packages=(
  build-essential cmake ninja-build pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libvalijson-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev zlib1g-dev libwebsocketpp-dev libasio-dev
  gnuplot-nox procps iproute2 iptables openssl
  clang libclang-rt-14-dev llvm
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
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# node and npm: the test-side readers from the npm registry (tests/mcap: the official MCAP
# library; tests/live: Foxglove's WebSocket protocol client). Debian's, unless a node with its
# npm is already there (e.g. from NodeSource).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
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
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$build_dir" -j "$jobs" ${targets[@]+"${targets[@]}"}
