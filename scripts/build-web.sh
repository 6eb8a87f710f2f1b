#!/usr/bin/env bash
# Builds the browser app into dist/: wasm32 release build, wasm-bindgen --target web, npm's wasm-opt
# (never Debian's), then index.html and public/ beside it. Usage: scripts/build-web.sh [--no-opt]
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

# The page (leptos UI) and its inference worker (tract models), two wasm modules: the page stays small
# and starts fast, the worker loads tract on its own thread. Two cargo runs: built together, cargo would
# unify core's features and link tract into the page too. The worker first: its build ends in a chain of
# tract crates that each wait for the one before (tract-nnef, -hir, -onnx, then core), leaving a core idle,
# which `make demo`'s bridge build beside it fills; the page's crates build side by side on both cores.
cargo build --quiet -p cobotsense-worker --target wasm32-unknown-unknown --release
cargo build --quiet -p cobotsense-web --target wasm32-unknown-unknown --release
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
# Precompressed copies for the browsers that ask (the bridge serves X.br / X.gz for X, embedded or from
# the folder; never compressed per request). Brotli quality 9: 1.5 s on the 8 MB page wasm where the
# default 11 takes ~25 s (and ~50 s on the 17 MB worker) for ~12 % smaller files. Models and media are
# left as they are (float weights and VP9 hardly compress).
compress() {
  local file
  while IFS= read -r -d '' file; do
    gzip -9 -n -k -f "$file"
    brotli -q 9 -k -f "$file"
    # Both tools copy the file's time to the copy; the bridge's build embeds a copy only when it is not
    # older than its file (a stale copy would serve old content).
    touch "$file.gz" "$file.br"
  done < <(find "$dist" \( -path "$dist/models" -o -path "$dist/media" \) -prune -o -type f \
    \( -name '*.wasm' -o -name '*.js' -o -name '*.html' -o -name '*.css' -o -name '*.json' -o -name '*.txt' \
    -o -name '*.svg' \) -print0)
}
command -v brotli >/dev/null || { echo "web: brotli not found (run scripts/setup.sh)" >&2; exit 1; }
compress
size_kib() { echo $(( $(stat -c %s "$dist/pkg/$1_bg.wasm") / 1024 )); }
printf 'web: built %s (page %s KiB, worker %s KiB wasm)\n' "$dist" "$(size_kib cobotsense_web)" \
  "$(size_kib cobotsense_worker)" >&2
