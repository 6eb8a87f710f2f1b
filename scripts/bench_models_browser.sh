#!/usr/bin/env bash
# Model inference in the browser (issue 4): ours (tract-onnx wasm32 + SIMD128 in the app's worker) against
# onnxruntime-web 1.31.1 (npm, wasm backend, one thread, also in a worker) on the same ONNX files in the same
# headless Chromium run. Prints medians, p95 and ours/onnxruntime-web per model; the raw times go to
# tests/artifacts/models_browser.json. onnxruntime-web is a benchmark-only package (tests/bench/package.json),
# installed here on first use.
#
# Usage: [BENCH_PAGES=20] [BENCH_ORDER=each|interleaved|both] scripts/bench_models_browser.sh
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

bash scripts/setup.sh test
bash scripts/models.sh
bash scripts/build-web.sh
cargo build --quiet -p cobotsense-bridge
bash scripts/bench_npm.sh
COBOTSENSE_BIN="$CARGO_TARGET_DIR/debug/cobotsense" COBOTSENSE_DIST="$ROOT/dist" node tests/bench/models_browser.mjs
