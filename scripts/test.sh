#!/usr/bin/env bash
# The whole test suite, from a fresh clone: installs what it needs, then runs formatting and lint checks,
# native tests, wasm tests in headless Chromium, and the end-to-end tests against the real bridge serving
# the real built app. Ends with every runner's own summary lines.
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

LOGS="$CARGO_TARGET_DIR/../test-logs"
rm -rf "$LOGS"
mkdir -p "$LOGS"
STEPS=()
STARTED=$SECONDS

summary() {
  local status=$?
  printf '\n==== summary (%d s) ====\n' "$((SECONDS - STARTED))"
  for step in "${STEPS[@]}"; do
    printf -- '-- %s\n' "$step"
    grep -h -E '^test result:|^# (tests|pass|fail|cancelled|skipped) [0-9]+$' "$LOGS/$step.log" || true
  done
  [ "$status" -eq 0 ] && echo "ALL PASSED" || echo "FAILED (exit $status); logs in $LOGS"
}
trap summary EXIT

# step NAME COMMAND...: runs the command, output to the terminal and to $LOGS/NAME.log.
step() {
  local name=$1; shift
  STEPS+=("$name")
  printf '\n==== %s: %s\n' "$name" "$*"
  local started=$SECONDS
  "$@" 2>&1 | tee "$LOGS/$name.log"
  printf '==== %s: ok (%d s)\n' "$name" "$((SECONDS - started))"
}

# The wasm tests in headless Chromium: cargo's wasm32 runner is wasm-bindgen-test-runner
# (.cargo/config.toml), with Debian's chromedriver and the Chromium flags of webdriver.json (WebGPU/WebGL2
# under SwiftShader, as root). `wasm-pack test --headless --chrome` runs the same tests where it is installed.
export WASM_BINDGEN_TEST_WEBDRIVER_JSON="$ROOT/webdriver.json"
export CHROMEDRIVER=/usr/bin/chromedriver
wasm_test() { local crate=$1 test=$2; cargo test --release -p "$crate" --target wasm32-unknown-unknown --test "$test"; }

step setup scripts/setup.sh test
step testdata scripts/testdata.sh
step models scripts/models.sh
step media scripts/media.sh
step fmt cargo fmt --all -- --check
# The app first: the bridge built by the native steps then carries it inside (bridge/build.rs), as the
# binary a user copies does.
step build-web scripts/build-web.sh
export COBOTSENSE_WEB_DIST="$ROOT/dist"
step clippy cargo clippy --quiet --workspace --all-targets -- -D warnings
step clippy-wasm cargo clippy --quiet -p cobotsense-core -p cobotsense-web -p cobotsense-worker --target wasm32-unknown-unknown \
  --all-targets -- -D warnings
# `make demo`'s bridge leaves out tract and Zenoh (scripts/demo.sh): that build must stay clean too.
step bridge-light cargo clippy --quiet -p cobotsense-bridge --no-default-features --bins -- -D warnings
# The 3D view's point drawing natively on Vulkan (its GPU benchmark, scripts/bench_cloud_native.sh): kept
# building, as no test step compiles it.
step gpu-bench-clippy cargo clippy --quiet -p cobotsense-web --features native-gpu --lib --benches -- -D warnings
step native-tests cargo test --workspace
step firmware scripts/firmware.sh
step wasm-core-tests wasm_test cobotsense-core browser
step wasm-vision-tests wasm_test cobotsense-core vision_browser
step wasm-models-tests wasm_test cobotsense-core models_browser
step wasm-pointwise-tests wasm_test cobotsense-core pointwise
step wasm-web-tests wasm_test cobotsense-web web
step wasm-offscreen-tests wasm_test cobotsense-web offscreen
mkdir -p tests/artifacts
step e2e-tests env COBOTSENSE_BIN="$CARGO_TARGET_DIR/debug/cobotsense" COBOTSENSE_DIST="$ROOT/dist" \
  bash -c 'cd tests && node --test --test-reporter=tap e2e/'
