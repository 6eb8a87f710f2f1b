#!/usr/bin/env bash
# Builds the `cobotsense` binary with the web app inside (from dist/, built by scripts/build-web.sh), so
# the binary alone serves the page: copy it next to the hardware with a `models/` folder beside it (and
# `media/` for the demo video), or point it at them with --models / --media. Usage:
# scripts/build-bridge.sh [--debug]     (release by default; prints the binary's path)
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

profile=release
case "${1:-}" in
  "") ;;
  --debug) profile=debug ;;
  *) echo "usage: scripts/build-bridge.sh [--debug]" >&2; exit 2 ;;
esac
[ -f dist/index.html ] || { echo "bridge: no dist/index.html: run scripts/build-web.sh first" >&2; exit 1; }
flags=(--quiet -p cobotsense-bridge)
[ "$profile" = release ] && flags+=(--release)
COBOTSENSE_WEB_DIST="$ROOT/dist" cargo build "${flags[@]}"
echo "$CARGO_TARGET_DIR/$profile/cobotsense"
