# shellcheck shell=bash
# Sourced by the asset and setup scripts: messages with the script's prefix, root commands, and the
# shared command line (`[--from-registries] [--force] [OUT_DIR]`). Set SCRIPT_PREFIX before sourcing.

say() { printf '%s: %s\n' "${SCRIPT_PREFIX:?}" "$*" >&2; }
die() { say "error: $*"; exit 1; }

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@"; else
    say "need root for: $*"; exit 1
  fi
}

# The script's header comment (from line 2 to `set -euo`) as its --help.
usage() { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0" >&2; }

# Parses `[--from-registries] [--force] [OUT_DIR]` into from_registries, force, out.
# shellcheck disable=SC2034 # the variables are the result, read by the sourcing script
parse_asset_args() {
  from_registries=0 force=0 out=""
  while [ $# -gt 0 ]; do
    case "$1" in
      --from-registries) from_registries=1 ;;
      --force) force=1 ;;
      -h | --help) usage; exit 0 ;;
      -*) die "unknown option $1 (see --help)" ;;
      *) [ -z "$out" ] || die "only one OUT_DIR, got '$out' and '$1'"; out="$1" ;;
    esac
    shift
  done
}
