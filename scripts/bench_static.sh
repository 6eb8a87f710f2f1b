#!/usr/bin/env bash
# Static-file speed of the bridge against a plain static server (Python's http.server), side by side on
# loopback: one 20 MB file (a model-sized file under --models), 20 downloads each with curl, median MB/s
# and the ratio bridge/plain (issue goal: the bridge >= 200 MB/s). Also the embedded worker wasm (from
# the binary, identity and brotli) when the binary carries the app.
#
# Usage: scripts/bench_static.sh        (builds the release bridge with the app: scripts/build-bridge.sh)
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

RUNS=20
bin="$(scripts/build-bridge.sh)"
work="$(mktemp -d "${TMPDIR:-/tmp}/cobotsense-bench-static.XXXXXX")"
pids=()
cleanup() { for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done; rm -rf "$work"; }
trap cleanup EXIT
mkdir -p "$work/models"
head -c 20000000 /dev/urandom >"$work/models/big.bin"

"$bin" bridge --simulate --listen 127.0.0.1:0 --models "$work/models" >"$work/bridge.out" 2>/dev/null &
pids+=($!)
python3 -m http.server --bind 127.0.0.1 0 --directory "$work" >"$work/plain.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  grep -q 'open http' "$work/bridge.out" 2>/dev/null && grep -q 'Serving HTTP' "$work/plain.out" 2>/dev/null && break
  sleep 0.1
done
bridge="$(sed -n 's#^cobotsense: open \(http://[^/]*\)/$#\1#p' "$work/bridge.out")"
plain="http://127.0.0.1:$(sed -n 's#.*port \([0-9]*\).*#\1#p' "$work/plain.out" | head -n1)"
[ -n "$bridge" ] && [ "$plain" != "http://127.0.0.1:" ] || { echo "a server did not start" >&2; exit 1; }

# median MB/s of $RUNS downloads of URL (extra curl arguments after it)
speed() {
  local url=$1; shift
  for _ in $(seq "$RUNS"); do curl -s -o /dev/null -w '%{speed_download}\n' "$@" "$url"; done |
    sort -n | awk '{v[NR] = $1} END {printf "%.0f", (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) / 1e6}'
}
ours="$(speed "$bridge/models/big.bin")"
theirs="$(speed "$plain/models/big.bin")"
printf 'one 20 MB file, median of %d downloads on loopback:\n' "$RUNS"
printf '  cobotsense bridge (--models)  %6s MB/s\n' "$ours"
printf '  python3 -m http.server        %6s MB/s\n' "$theirs"
awk -v a="$ours" -v b="$theirs" 'BEGIN {printf "  ratio bridge/plain            %6.2f\n", a / b}'
wasm="$bridge/pkg/cobotsense_worker_bg.wasm"
if [ "$(curl -s -o /dev/null -w '%{http_code}' "$wasm")" = 200 ]; then
  printf '  embedded worker wasm          %6s MB/s (identity, %s bytes)\n' "$(speed "$wasm")" \
    "$(curl -s -o /dev/null -w '%{size_download}' "$wasm")"
  printf '  embedded worker wasm, br      %6s MB/s (%s bytes on the wire)\n' \
    "$(speed "$wasm" -H 'Accept-Encoding: br')" "$(curl -s -o /dev/null -w '%{size_download}' -H 'Accept-Encoding: br' "$wasm")"
fi
