#!/usr/bin/env bash
# Builds the browser app into dist/: wasm32 release build, wasm-bindgen --target web, npm's wasm-opt
# (never Debian's), then index.html and public/ beside it. Usage: scripts/build-web.sh [--no-opt]
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

cargo build --quiet -p cobotsense-web --target wasm32-unknown-unknown --release
dist="$ROOT/dist"
rm -rf "$dist/pkg"
mkdir -p "$dist/pkg"
wasm-bindgen --target web --no-typescript --out-dir "$dist/pkg" \
  "$CARGO_TARGET_DIR/wasm32-unknown-unknown/release/cobotsense_web.wasm"
if [ "${1:-}" != "--no-opt" ]; then
  tests/node_modules/.bin/wasm-opt -O2 --enable-simd --enable-bulk-memory --enable-nontrapping-float-to-int \
    --enable-sign-ext --enable-mutable-globals --enable-reference-types --enable-multivalue \
    "$dist/pkg/cobotsense_web_bg.wasm" -o "$dist/pkg/cobotsense_web_bg.wasm"
fi
cp index.html "$dist/"
cp -r public/. "$dist/"
printf 'web: built %s (%s KiB wasm)\n' "$dist" "$(( $(stat -c %s "$dist/pkg/cobotsense_web_bg.wasm") / 1024 ))" >&2
