#!/usr/bin/env bash
# Builds an otaform container image from a build folder, without a registry: FROM scratch, with a
# root filesystem of the otaform executables, the shared libraries they load, the dynamic loader,
# busybox (a shell for `sh -c` entries, and for gnuplot's look-up) and a few /etc files. No
# compiler, no package manager, no gnuplot (plots are skipped with a note: make them on the host).
#   tools/image.sh [--build-dir DIR] [--engine podman|docker|PATH] [--name NAME]
#   --build-dir DIR   the CMake build folder to take the executables from (default build/, or
#                     $OTAFORM_BUILD_DIR)
#   --engine E        podman or docker, or the path of either, e.g. /usr/bin/docker where another
#                     docker comes first in PATH (default $OTAFORM_ENGINE, else podman if it is
#                     installed, else docker). docker builds into the daemon $DOCKER_HOST names
#                     (default its own socket), as every docker command does
#   --name NAME       the image's name (default otaform)
# Tags NAME:VERSION-gCOMMIT (the CMake project version and the source tree's commit, "-dirty"
# with uncommitted changes) and NAME:latest; prints the first tag as the last line of stdout.
# The image's entry point is otaform: `podman run --rm otaform:latest sim /s/scenario.json ...`.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${OTAFORM_BUILD_DIR:-$root/build}"
engine="${OTAFORM_ENGINE:-}"
name="otaform"

usage() {
  sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 64
}
fail() {
  echo "otaform image: $*" >&2
  exit 1
}

while (($#)); do
  case "$1" in
    --build-dir) [[ $# -ge 2 ]] || usage; build_dir="$2"; shift 2 ;;
    --engine) [[ $# -ge 2 ]] || usage; engine="$2"; shift 2 ;;
    --name) [[ $# -ge 2 ]] || usage; name="$2"; shift 2 ;;
    -h | --help) usage ;;
    *) echo "otaform image: '$1' is not an option, expected --build-dir, --engine or --name" >&2
       exit 64 ;;
  esac
done

if [[ -z "$engine" ]]; then
  if command -v podman >/dev/null; then engine=podman
  elif command -v docker >/dev/null; then engine=docker
  else fail "no container engine: neither podman nor docker is installed (tools/setup.sh installs podman)"
  fi
fi
case "$(basename "$engine")" in
  podman | docker) command -v "$engine" >/dev/null || fail "--engine $engine: not installed" ;;
  *) echo "otaform image: --engine = '$engine', expected podman or docker (or the path of either)" >&2
     exit 64 ;;
esac
# A docker without a daemon to talk to fails only at the build, with a less telling message.
if [[ "$(basename "$engine")" == docker ]] && ! answer="$("$engine" version --format '{{.Server.Version}}' 2>&1)"; then
  fail "--engine $engine: no docker daemon answers at ${DOCKER_HOST:-its default socket}: $(tail -n 1 <<<"$answer")"
fi
if ! [[ "$name" =~ ^[a-z0-9]+([._-][a-z0-9]+)*(/[a-z0-9]+([._-][a-z0-9]+)*)*$ ]]; then
  echo "otaform image: --name = '$name', expected lower-case letters, digits and . _ - /" >&2
  exit 64
fi

cache="$build_dir/CMakeCache.txt"
[[ -f "$cache" ]] || fail "--build-dir $build_dir: no CMakeCache.txt, expected a CMake build folder of otaform"
cache_value() { sed -n "s/^$1:[A-Z]*=//p" "$cache" | head -n 1; }
version="$(cache_value CMAKE_PROJECT_VERSION)"
source_dir="$(cache_value otaform_SOURCE_DIR)"
[[ -n "$version" && -n "$source_dir" ]] || fail "$cache: no CMAKE_PROJECT_VERSION or otaform_SOURCE_DIR, expected otaform's build folder"
commit="$(git -C "$source_dir" rev-parse --short=12 HEAD 2>/dev/null || echo unknown)"
if [[ "$commit" != unknown ]] && [[ -n "$(git -C "$source_dir" status --porcelain --untracked-files=no 2>/dev/null)" ]]; then
  commit="$commit-dirty"
fi
tag="$name:$version-g$commit"

programs=(otaform otaform-agent otaform-channel otaform-orchestrator)
for p in "${programs[@]}"; do
  [[ -x "$build_dir/bin/$p" ]] || fail "$build_dir/bin/$p: not built (ninja -C $build_dir otaform_programs)"
done
busybox="$(command -v busybox || true)"
[[ -n "$busybox" ]] && ! ldd "$busybox" >/dev/null 2>&1 ||
  fail "no static busybox (apt-get install busybox-static): the image's shell"

context="$(mktemp -d "${TMPDIR:-/tmp}/otaform-image.XXXXXX")"
trap 'rm -rf "$context"' EXIT
rootfs="$context/rootfs"
mkdir -p "$rootfs/usr/bin" "$rootfs/bin" "$rootfs/etc" "$rootfs/tmp" "$rootfs/out" "$rootfs/scenario"
chmod 1777 "$rootfs/tmp"

# The executables, and every library ldd resolves for them (the loader included), at their paths.
libs=()
for p in "${programs[@]}"; do
  install -m 0755 "$build_dir/bin/$p" "$rootfs/usr/bin/$p"
  while read -r lib; do libs+=("$lib"); done < <(ldd "$build_dir/bin/$p" |
    awk '/=> not found/ { print "MISSING:" $1; next } /=> \// { print $3; next } /^[ \t]*\// { print $1 }')
done
for lib in $(printf '%s\n' "${libs[@]}" | sort -u); do
  [[ "$lib" == MISSING:* ]] && fail "${lib#MISSING:}: a library of the otaform executables that ldd does not find"
  mkdir -p "$rootfs$(dirname "$lib")"
  cp -L "$lib" "$rootfs$lib"
done

install -m 0755 "$busybox" "$rootfs/bin/busybox"
for applet in $("$busybox" --list); do
  [[ -e "$rootfs/bin/$applet" ]] || ln -s busybox "$rootfs/bin/$applet"
done
printf 'root:x:0:0:root:/root:/bin/sh\nnobody:x:65534:65534:nobody:/nonexistent:/bin/false\n' >"$rootfs/etc/passwd"
printf 'root:x:0:\nnogroup:x:65534:\n' >"$rootfs/etc/group"
printf 'hosts: files dns\n' >"$rootfs/etc/nsswitch.conf"

cat >"$context/Containerfile" <<EOF
FROM scratch
COPY rootfs/ /
ENV PATH=/usr/bin:/bin
LABEL org.opencontainers.image.title="otaform" \\
      org.opencontainers.image.version="$version" \\
      org.opencontainers.image.revision="$commit"
WORKDIR /out
ENTRYPOINT ["/usr/bin/otaform"]
CMD ["--help"]
EOF

echo "otaform image: building $tag with $engine from $build_dir" >&2
"$engine" build --quiet -f "$context/Containerfile" -t "$tag" -t "$name:latest" "$context" >&2 ||
  fail "$engine build failed (see above)"
size="$("$engine" image inspect --format '{{.Size}}' "$tag" 2>/dev/null || echo '?')"
echo "otaform image: $tag and $name:latest, $size bytes" >&2
echo "$tag"
