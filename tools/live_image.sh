#!/usr/bin/env bash
# The recorded image of docs/watching.md: `otaform run scenarios/static.json --live 0` at three
# times real time, watched by Foxglove's own client (tests/live/live_client.cjs:
# @foxglove/ws-protocol over ws) while two commands are injected, and what that client received
# drawn with gnuplot (tools/live_image.cjs). A picture of the stream, not a Foxglove screenshot.
#   tools/live_image.sh [OUT.png]       default docs/images/live_view.png; after a build
#   OTAFORM_BUILD_DIR=dir               the build folder (default build/)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${OTAFORM_BUILD_DIR:-$root/build}"
out="${1:-$root/docs/images/live_view.png}"
otaform="$build/bin/otaform"
[[ -x $otaform ]] || { echo "live_image: no $otaform; build first (tools/setup.sh)" >&2; exit 1; }

# The client, pinned by tests/live/package-lock.json, where the system test installs it.
client="$build/live_client"
mkdir -p "$client"
cp "$root"/tests/live/{package.json,package-lock.json,live_client.cjs} "$client/"
if [[ ! -f $client/node_modules/@foxglove/ws-protocol/package.json ]]; then
  npm ci --prefix "$client" --no-audit --no-fund >/dev/null
fi

work="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

"$otaform" run "$root/scenarios/static.json" --out "$work/run" --no-plots --live 0 \
  --real-time-factor 3 >"$work/run.log" 2>&1 &
pids+=($!)
run_pid=$!
port=""
for _ in $(seq 400); do
  port="$(grep -o 'Foxglove WebSocket protocol on port [0-9]*' "$work/run.log" | grep -o '[0-9]*$' || true)"
  [[ -n $port ]] && break
  sleep 0.05
done
[[ -n $port ]] || { cat "$work/run.log" >&2; echo "live_image: no live view port" >&2; exit 1; }
node "$client/live_client.cjs" "ws://127.0.0.1:$port" "$work/live.json" >"$work/client.log" 2>&1 &
pids+=($!)
client_pid=$!
until grep -q "live view: 127.0.0.1:" "$work/run.log"; do sleep 0.05; done
# Two changes of the channel, for later rounds of the 300 (the run is at about round 10 here).
"$otaform" inject --deployment "$work/run" '{"round": 120, "coefficients": {"kind": "rayleigh"}}' \
  >/dev/null
"$otaform" inject --deployment "$work/run" '{"round": 200, "leave": [3]}' >/dev/null
wait "$run_pid"
wait "$client_pid"
mkdir -p "$(dirname "$out")"
node "$root/tools/live_image.cjs" "$work/live.json" "$out"
