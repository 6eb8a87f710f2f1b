# shellcheck shell=bash
# Sourced by the scripts: one build cache outside the clone (reused when it exists, rebuilt when not),
# and the project's own tools first on PATH.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/cobotsense/target}"
export PATH="$HOME/.cargo/bin:$PATH"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export ROOT
