#!/usr/bin/env bash
# The 3D view against three.js (issue 21): the same 19 200 / 307 200 / 2 000 000 points drawn by the app's
# renderer (WebGPU and WebGL2) and by three.js `THREE.Points` in one headless Chromium (SwiftShader where the
# machine has no GPU). Prints frame time median and p95 and ours/three.js per N; the raw times go to
# tests/artifacts/cloud_view_bench.json. three.js is a benchmark-only package (tests/bench/package.json),
# installed here on first use.
#
# Usage: scripts/bench_cloud_view.sh
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

bash scripts/setup.sh test
bash scripts/build-web.sh
cargo build --quiet -p cobotsense-bridge
bash scripts/bench_npm.sh
COBOTSENSE_BIN="$CARGO_TARGET_DIR/debug/cobotsense" COBOTSENSE_DIST="$ROOT/dist" node tests/bench/cloud_view.mjs
