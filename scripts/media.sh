#!/usr/bin/env bash
# Produces demo.webm, the clip the browser app plays when no camera is available: OpenCV's vtest.avi
# (people walking past a static outdoor camera, 768x576, 10 fps, 795 frames) as VP9 WebM, 640x480, 10 fps,
# the whole 79.5 s, no audio, ~2 MB.
#
# Usage: scripts/media.sh [--from-registries] [--force] [OUT_DIR]      (OUT_DIR defaults to public/media)
#
# Source: the test-data copy ($COBOTSENSE_SHARED_TESTDATA, default ROOT/../shared/testdata, file
# video/vtest.avi checked against its SHA256SUMS) when that folder exists; else the repository's own copy,
# tests/data/video/vtest.avi (sha256-checked); otherwise (or with --from-registries) Debian's
# opencv-doc 4.6.0+dfsg-12 (apt-get download into
# ${XDG_CACHE_HOME:-~/.cache}/cobotsense/downloads, ~96 MB once, sha256 checked, vtest.avi taken out with
# dpkg-deb). Needs ffmpeg (scripts/setup.sh installs it). Rebuilds demo.webm only when it is missing or older
# than this script (--force: always); prints nothing when it is up to date. Single-threaded, bit-exact
# encoder flags, so the same ffmpeg build gives the same bytes.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CACHE="${XDG_CACHE_HOME:-$HOME/.cache}/cobotsense"
DL="$CACHE/downloads/apt"
SHARED="${COBOTSENSE_SHARED_TESTDATA:-$ROOT/../shared/testdata}"

DEB_PACKAGE=opencv-doc
DEB_VERSION=4.6.0+dfsg-12
DEB_FILE=opencv-doc_4.6.0+dfsg-12_all.deb
DEB_SHA256=4b12681df35878207ac7097dc66184b2ae552e4bf4ddd2af04a0f03ed0b8682a
VTEST_PATH=./usr/share/doc/opencv-doc/examples/data/vtest.avi
VTEST_SHA256=45cddc9490be69345cbdab64ca583be65987e864ca408038e648db99e10516cf
# Expected result (checked with ffprobe after encoding).
WIDTH=640 HEIGHT=480 FPS=10/1 FRAMES=795

SCRIPT_PREFIX=media
# shellcheck source=scripts/lib.sh
source "$ROOT/scripts/lib.sh"
parse_asset_args "$@"
OUT="${out:-$ROOT/public/media}"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
dest="$OUT/demo.webm"

if [ "$force" -eq 0 ] && [ -f "$dest" ] && [ ! "${BASH_SOURCE[0]}" -nt "$dest" ]; then
  exit 0
fi

for tool in ffmpeg ffprobe dpkg-deb; do
  command -v "$tool" >/dev/null || die "$tool not found (ffmpeg: run scripts/setup.sh)"
done

work="$(mktemp -d "${TMPDIR:-/tmp}/cobotsense-media.XXXXXX")"
tmp="$OUT/.demo.webm.tmp.$$"
trap 'rm -rf "$work"; rm -f "$tmp"' EXIT
trap 'exit 130' INT TERM HUP

sha_of() { sha256sum "$1" | cut -d' ' -f1; }
check_file() { [ -f "$1" ] && printf '%s  %s\n' "$2" "$1" | sha256sum -c --status; }

# --- source clip: the shared copy, else the repository's own (tests/data, sha256-checked), else the deb
COMMITTED="$ROOT/tests/data/video/vtest.avi"
if [ "$from_registries" -eq 0 ] && [ ! -d "$SHARED" ] && [ -f "$COMMITTED" ]; then
  check_file "$COMMITTED" "$VTEST_SHA256" || die "$COMMITTED does not match its sha256 $VTEST_SHA256"
  src="$COMMITTED"
elif [ "$from_registries" -eq 0 ] && [ -d "$SHARED" ]; then
  SHARED="$(cd "$SHARED" && pwd)"
  src="$SHARED/video/vtest.avi"
  [ -f "$src" ] || die "$src is missing (set COBOTSENSE_SHARED_TESTDATA or use --from-registries)"
  want="$(awk '$2 == "./video/vtest.avi" || $2 == "video/vtest.avi" {print $1; exit}' "$SHARED/SHA256SUMS" 2>/dev/null || true)"
  [ -n "$want" ] || die "$SHARED/SHA256SUMS lists no video/vtest.avi"
  [ "$want" = "$VTEST_SHA256" ] || die "$SHARED/SHA256SUMS says vtest.avi is $want, this script expects $VTEST_SHA256"
  check_file "$src" "$want" || die "$src does not match its SHA256SUMS ($(sha_of "$src"))"
else
  mkdir -p "$DL"
  deb="$DL/$DEB_FILE"
  if ! check_file "$deb" "$DEB_SHA256"; then
    [ ! -e "$deb" ] || mv -f "$deb" "$deb.bad"
    say "apt-get download $DEB_PACKAGE=$DEB_VERSION (~96 MB, once)"
    sandbox=()
    [ "$(id -u)" -ne 0 ] || sandbox=(-o APT::Sandbox::User=root)   # root: no _apt drop into ~/.cache
    if ! (cd "$DL" && apt-get download -qq "${sandbox[@]}" "$DEB_PACKAGE=$DEB_VERSION" 2>/dev/null); then
      say "apt-get update (package lists are missing or old)"
      as_root apt-get update -qq
      (cd "$DL" && apt-get download -qq "${sandbox[@]}" "$DEB_PACKAGE=$DEB_VERSION") ||
        die "apt-get download $DEB_PACKAGE=$DEB_VERSION failed (is Debian 12 bookworm main in the apt sources?)"
    fi
    [ -f "$deb" ] || die "apt-get download did not produce $DEB_FILE"
    if ! check_file "$deb" "$DEB_SHA256"; then
      got="$(sha_of "$deb")"; mv -f "$deb" "$deb.bad"
      die "sha256 mismatch for $DEB_FILE: expected $DEB_SHA256, got $got (kept as $deb.bad)"
    fi
  fi
  src="$work/vtest.avi"
  dpkg-deb --fsys-tarfile "$deb" | tar -xO "$VTEST_PATH" >"$src" || die "no $VTEST_PATH in $DEB_FILE"
  check_file "$src" "$VTEST_SHA256" || die "vtest.avi from $DEB_FILE has sha256 $(sha_of "$src"), expected $VTEST_SHA256"
fi

# --- encode: VP9, constant quality (crf 32: 41.6 dB PSNR against the scaled source), a key frame every
# 10 s, single-threaded and bit-exact (no encoder/date tags) so the output is reproducible. libvpx's
# realtime mode at speed 6: 4.7 s alone on one core, where `-deadline good -cpu-used 4` took 29 s (85 s
# beside `make demo`'s builds) for a file 18 % smaller at the same PSNR (2.5 against 2.1 MB).
say "encoding demo.webm from $(basename "$src") (VP9 ${WIDTH}x${HEIGHT}, a few seconds)"
t0=$SECONDS
ffmpeg -nostdin -hide_banner -loglevel error -y -threads 1 -i "$src" \
  -map 0:v:0 -an -sn -dn -map_metadata -1 -map_chapters -1 \
  -vf "scale=${WIDTH}:${HEIGHT}:flags=bicubic,fps=10" -pix_fmt yuv420p \
  -c:v libvpx-vp9 -crf 32 -b:v 0 -deadline realtime -cpu-used 6 -row-mt 0 -tile-columns 0 -threads 1 -g 100 \
  -fflags +bitexact -flags:v +bitexact -f webm "$tmp" || die "ffmpeg failed"

# --- check with ffprobe before moving it into place
probe="$(ffprobe -v error -count_frames -select_streams v:0 \
  -show_entries stream=codec_name,width,height,r_frame_rate,nb_read_frames:format=duration \
  -of default=noprint_wrappers=1 "$tmp")" || die "ffprobe cannot read the result"
get() { sed -n "s/^$1=//p" <<<"$probe" | head -n1; }
[ "$(ffprobe -v error -show_entries stream=codec_type -of csv=p=0 "$tmp" | tr -d '\n')" = video ] ||
  die "the result has streams other than one video stream"
[ "$(get width)x$(get height)" = "${WIDTH}x${HEIGHT}" ] || die "size is $(get width)x$(get height), expected ${WIDTH}x${HEIGHT}"
[ "$(get r_frame_rate)" = "$FPS" ] || die "frame rate is $(get r_frame_rate), expected $FPS"
[ "$(get nb_read_frames)" = "$FRAMES" ] || die "$(get nb_read_frames) frames, expected $FRAMES"
mv -f "$tmp" "$dest"
say "demo.webm: $(get codec_name) $(get width)x$(get height), $(get r_frame_rate) fps, $(get nb_read_frames) frames," \
  "$(get duration) s, $(( $(stat -c %s "$dest") / 1024 )) KiB, encoded in $((SECONDS - t0)) s -> $dest"
