#!/usr/bin/env bash
# The benchmark-only npm packages (tests/bench/package.json: onnxruntime-web, three), installed from the
# lock file when it changed since the last install; nothing the tests need.
#
# Usage: scripts/bench_npm.sh
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT/tests/bench"

if ! cmp -s package-lock.json node_modules/.package-lock.json.installed; then
  npm ci --silent --no-audit --no-fund --ignore-scripts >/dev/null
  cp package-lock.json node_modules/.package-lock.json.installed
fi
