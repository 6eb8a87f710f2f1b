#!/usr/bin/env bash
# Installs what the demo (`scripts/setup.sh demo`) or the whole test suite (`scripts/setup.sh test`,
# the default) needs on a Debian machine. Idempotent: each step checks first and prints nothing when its
# tool is already there.
set -euo pipefail
cd "$(dirname "$0")/.."
PURPOSE="${1:-test}"
case "$PURPOSE" in demo|test) ;; *) echo "usage: scripts/setup.sh [demo|test]" >&2; exit 2 ;; esac

WASM_BINDGEN_VERSION=0.2.130
# brotli precompresses the app at build time (scripts/build-web.sh).
APT_PACKAGES=(pkg-config libudev-dev ffmpeg brotli)
# Tests: the browser, virtual serial ports, and the Arduino toolchain the firmware is compiled with.
[ "$PURPOSE" = test ] && APT_PACKAGES+=(chromium chromium-driver socat g++ arduino-mk arduino-core-avr gcc-avr avr-libc)
# npm installs the pinned wasm-opt (and, for the tests, playwright-core): Debian's Node.js where none is there.
command -v npm >/dev/null || APT_PACKAGES+=(nodejs npm)
# The ROS 2 readers' venv (below) needs Python's venv module: Debian ships it apart.
[ "$PURPOSE" = test ] && ! python3 -c 'import venv, ensurepip' 2>/dev/null && APT_PACKAGES+=(python3-venv)

SCRIPT_PREFIX=setup
# shellcheck source=scripts/lib.sh
source scripts/lib.sh

missing_apt=()
for pkg in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' || missing_apt+=("$pkg")
done
if [ ${#missing_apt[@]} -gt 0 ]; then
  say "apt install ${missing_apt[*]}"
  apt_log=$(mktemp)
  if ! { as_root apt-get update -qq && as_root env DEBIAN_FRONTEND=noninteractive \
      apt-get install -y -qq --no-install-recommends "${missing_apt[@]}"; } >"$apt_log" 2>&1; then
    cat "$apt_log" >&2; say "apt install failed"; exit 1
  fi
  rm -f "$apt_log"
fi

# Debian's binaryen (wasm-opt 108) miscompiles Rust 1.95 wasm; the build uses npm's binaryen by path,
# but a stray one on PATH would be picked up by wasm-pack, so refuse to run beside it.
if command -v wasm-opt >/dev/null && wasm-opt --version 2>/dev/null | grep -q 'version 108'; then
  say "Debian's binaryen (wasm-opt 108) is on PATH and produces broken wasm: remove it (apt-get remove binaryen)"
  exit 1
fi

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "rustup target add wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown >/dev/null
fi

if ! wasm-bindgen --version 2>/dev/null | grep -q " $WASM_BINDGEN_VERSION"; then
  say "cargo install wasm-bindgen-cli $WASM_BINDGEN_VERSION (3-10 minutes on 2 cores)"
  cargo install --quiet wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
fi

# The wasm tests run through wasm-bindgen-test-runner, cargo's runner for wasm32 (.cargo/config.toml):
# no wasm-pack needed.

# playwright-core (drives Debian's Chromium) and a working wasm-opt, pinned by tests/package-lock.json.
if [ ! -x tests/node_modules/.bin/wasm-opt ] || [ ! -d tests/node_modules/playwright-core ] ||
   ! cmp -s tests/package-lock.json tests/node_modules/.package-lock.json.installed; then
  say "npm ci (playwright-core, binaryen)"
  (cd tests && npm ci --silent --no-audit --no-fund >/dev/null &&
    cp package-lock.json node_modules/.package-lock.json.installed)
fi

# The ROS 2 readers the ROS 2 recordings are checked with (bridge/tests/ros2.rs runs tests/ros2/decode.py):
# PyPI's mcap-ros2-support and rosbags, pinned by tests/ros2/requirements.txt, in a venv of their own.
# Reinstalled only when the requirements change.
ROS2_VENV="$HOME/.cache/cobotsense/ros2-venv"
if [ "$PURPOSE" = test ] && ! cmp -s tests/ros2/requirements.txt "$ROS2_VENV/requirements.installed"; then
  say "python venv $ROS2_VENV (mcap-ros2-support 0.6.0, rosbags 0.11.9)"
  [ -x "$ROS2_VENV/bin/python" ] || python3 -m venv "$ROS2_VENV"
  "$ROS2_VENV/bin/pip" install --quiet --disable-pip-version-check -r tests/ros2/requirements.txt ||
    die "pip install -r tests/ros2/requirements.txt failed"
  cp tests/ros2/requirements.txt "$ROS2_VENV/requirements.installed"
fi
