#!/usr/bin/env bash
# The main job: installs what it needs, builds the web app and the bridge, and runs the bridge serving
# the app at a printed http://127.0.0.1 URL, with the simulated sensors and the demo video. Extra
# arguments go to `cobotsense bridge` (e.g. `scripts/demo.sh --listen 127.0.0.1:9000`).
#
# The web app (wasm32, release) and the bridge (native, the `demo` profile: dependencies at opt-level 1,
# and without the cargo features `models` and `zenoh`: serving the app and simulating the boards need
# neither tract nor Zenoh) build at the same time, so both cores stay busy; the bridge serves dist/ as a
# folder. Step times go to stderr. The binary to copy next to the hardware, with the app, the offline
# model tools and Zenoh inside, is scripts/build-bridge.sh's.
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

started=$SECONDS
timed() { # timed NAME COMMAND...: runs it, then says how long it took
  local name=$1 t0=$SECONDS; shift
  "$@"
  printf 'demo: %s took %d s\n' "$name" "$((SECONDS - t0))" >&2
}
timed setup scripts/setup.sh demo
timed models scripts/models.sh
# The demo video (one ffmpeg thread, a few seconds the first time) and the two builds run side by side:
# the builds hold different cargo locks (target/demo vs target/release and target/wasm32-...).
# (Building the page and the worker side by side too, the page in its own target folder, was slower:
# 1264 s against 1172 s to the URL on the same machine; BENCHMARKS.md.)
timed media scripts/media.sh &
media=$!
timed bridge cargo build --quiet --profile demo -p cobotsense-bridge --no-default-features &
bridge_build=$!
if ! timed web scripts/build-web.sh --no-opt; then
  kill "$bridge_build" "$media" 2>/dev/null || true
  exit 1
fi
wait "$bridge_build"
wait "$media"
# build-web.sh copied public/ while the video may still have been encoding: dist/media afresh.
rm -rf "$ROOT/dist/media"
cp -r "$ROOT/public/media" "$ROOT/dist/media"
printf 'demo: ready in %d s\n' "$((SECONDS - started))" >&2
exec "$CARGO_TARGET_DIR/demo/cobotsense" bridge --static "$ROOT/dist" "$@"
