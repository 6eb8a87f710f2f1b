#!/usr/bin/env bash
# The page's inference workers (issue 21): one worker for all three models (`?workers=1`) against the
# person detector in its own worker (`?workers=2`), alternating, on the fake webcam. Prints runs per
# second, the person detector's latency and delay, and the page thread's ms per frame per layout; the raw
# figures go to tests/artifacts/workers_bench.json. BENCH_ROUNDS (3) and BENCH_WINDOW_S (20) set the size.
#
# Usage: [BENCH_ROUNDS=3] [BENCH_WINDOW_S=20] [BENCH_BEFORE_DIST=an older build's dist/] scripts/bench_workers.sh
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

bash scripts/setup.sh test
bash scripts/testdata.sh
bash scripts/models.sh
bash scripts/build-web.sh
cargo build --quiet -p cobotsense-bridge
COBOTSENSE_BIN="$CARGO_TARGET_DIR/debug/cobotsense" COBOTSENSE_DIST="$ROOT/dist" node tests/bench/workers.mjs
