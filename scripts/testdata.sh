#!/usr/bin/env bash
# Makes the test data complete: checks every committed file of tests/data against tests/data/SHA256SUMS and
# derives the large inputs that are not committed: the Y4M clip the CamShift tests, the bench and the camera
# end-to-end test read (tests/data/video/vtest_f030-129_640x480.y4m: frames 30..129 of the committed
# vtest.avi, 640x480 I420, made with Debian's ffmpeg and checked by sha256, so the pixels are the ones the
# cv2 reference track was computed on).
#
# Usage: scripts/testdata.sh        (no arguments; idempotent: prints nothing when all is in place)
#
# Needs ffmpeg (scripts/setup.sh installs it). Run by `make test` before any build. Where the data came
# from, its licences and the tools that made each reference output: tests/data/README.md.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DATA="$ROOT/tests/data"
SCRIPT_PREFIX=testdata
# shellcheck source=scripts/lib.sh
source "$ROOT/scripts/lib.sh"
case "${1:-}" in
  "") ;;
  -h | --help) usage; exit 0 ;;
  *) die "takes no arguments (see --help)" ;;
esac

# Derived files: name, sha256, and the ffmpeg arguments that make it from video/vtest.avi.
Y4M=video/vtest_f030-129_640x480.y4m
Y4M_SHA256=76b16b0d8902ac8f6a1c4dc87a1df0f750d33c677f02d0d3a0efd095c57a7616

cd "$DATA"
[ -r SHA256SUMS ] || die "$DATA/SHA256SUMS is missing: this checkout is incomplete"
# Committed files: a mismatch is an edited or truncated file (git lfs, a bad checkout), never fixed here.
if ! bad="$(sha256sum --quiet -c SHA256SUMS 2>&1)"; then
  die "files in tests/data do not match tests/data/SHA256SUMS (references are never edited to pass a test):
$bad"
fi

sha_of() { sha256sum "$1" | cut -d' ' -f1; }
if [ ! -f "$Y4M" ] || [ "$(sha_of "$Y4M")" != "$Y4M_SHA256" ]; then
  command -v ffmpeg >/dev/null || die "ffmpeg not found (run scripts/setup.sh, or apt-get install ffmpeg)"
  tmp="$Y4M.tmp.$$"
  trap 'rm -f "$DATA/$tmp"' EXIT
  say "making tests/data/$Y4M from video/vtest.avi (frames 30..129, 640x480 I420, ~46 MB)"
  ffmpeg -nostdin -v error -y -i video/vtest.avi \
    -vf "select=gte(n\,30),scale=640:480:flags=bicubic" -fps_mode passthrough \
    -pix_fmt yuv420p -frames:v 100 -f yuv4mpegpipe "$tmp" || die "ffmpeg failed"
  got="$(sha_of "$tmp")"
  [ "$got" = "$Y4M_SHA256" ] || die "$Y4M came out with sha256 $got, expected $Y4M_SHA256
(this ffmpeg, $(ffmpeg -version | head -n1 | cut -d' ' -f1-3), scales differently from Debian 12's 5.1:
the CamShift reference would not apply to its pixels)"
  mv -f "$tmp" "$Y4M"
fi
