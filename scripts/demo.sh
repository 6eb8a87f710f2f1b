#!/usr/bin/env bash
# The main job: installs what it needs, builds the web app and the bridge, and runs the bridge serving
# the app at a printed http://127.0.0.1 URL. Extra arguments go to `cobotsense bridge`
# (e.g. `scripts/demo.sh --listen 127.0.0.1:9000`).
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

scripts/setup.sh demo
scripts/models.sh
scripts/media.sh
scripts/build-web.sh
bin="$(scripts/build-bridge.sh)"
# The app is inside the binary; the models and the demo video are files (public/).
exec "$bin" bridge --models "$ROOT/public/models" --media "$ROOT/public/media" "$@"
