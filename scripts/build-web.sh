#!/usr/bin/env bash
# Builds the browser app into dist/: wasm32 release build, wasm-bindgen --target web, npm's wasm-opt
# (never Debian's), then index.html and public/ beside it. Usage: scripts/build-web.sh [--no-opt]
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

# The page (leptos UI) and its inference worker (tract models), two wasm modules: the page stays small
# and starts fast, the worker loads tract on its own thread. Two cargo runs: built together, cargo would
# unify core's features and link tract into the page too.
cargo build --quiet -p cobotsense-web --target wasm32-unknown-unknown --release
cargo build --quiet -p cobotsense-worker --target wasm32-unknown-unknown --release
dist="$ROOT/dist"
rm -rf "$dist/pkg"
mkdir -p "$dist/pkg"
for crate in cobotsense_web cobotsense_worker; do
  wasm-bindgen --target web --no-typescript --out-dir "$dist/pkg" \
    "$CARGO_TARGET_DIR/wasm32-unknown-unknown/release/$crate.wasm"
  # wasm-opt (npm's binaryen, itself wasm) needs minutes on the 19 MB worker and gains little on
  # rustc's opt-level 3 output: only the page is optimised.
  if [ "${1:-}" != "--no-opt" ] && [ "$crate" = cobotsense_web ]; then
    tests/node_modules/.bin/wasm-opt -O2 --enable-simd --enable-bulk-memory --enable-nontrapping-float-to-int \
      --enable-sign-ext --enable-mutable-globals --enable-reference-types --enable-multivalue \
      "$dist/pkg/${crate}_bg.wasm" -o "$dist/pkg/${crate}_bg.wasm"
  fi
done
cp index.html "$dist/"
cp -r public/. "$dist/"
size_kib() { echo $(( $(stat -c %s "$dist/pkg/$1_bg.wasm") / 1024 )); }
printf 'web: built %s (page %s KiB, worker %s KiB wasm)\n' "$dist" "$(size_kib cobotsense_web)" \
  "$(size_kib cobotsense_worker)" >&2
