#!/usr/bin/env bash
# CAMShift step time, ours against OpenCV's, on the same 640x480 frames in the same run: OpenCV is
# tests/data/camshift/bench_camshift.py (cv2 4.14, opencv-python-headless 4.14.0.94 in a venv under
# ~/.cache/cobotsense/bench-venv, made on first use from PyPI), ours `cargo bench --bench camshift`. Prints
# both and the ratio ours/OpenCV (issue target: <= 1.0 for the full step).
#
# Usage: scripts/bench_camshift.sh [CLIP.y4m]    (default: the reference clip vtest_f030-129_640x480.y4m)
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

TESTDATA="$ROOT/tests/data"
scripts/testdata.sh
CLIP="$(realpath "${1:-$TESTDATA/video/vtest_f030-129_640x480.y4m}")"
VENV="$HOME/.cache/cobotsense/bench-venv"
OPENCV=opencv-python-headless==4.14.0.94

[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
if ! "$VENV/bin/python" -c 'import cv2, sys; sys.exit(cv2.__version__ != "4.14.0")' 2>/dev/null; then
  "$VENV/bin/pip" install --quiet "$OPENCV"
fi

# Build first, so the compiler does not share the cores with either timing.
cargo bench -p cobotsense-bridge --bench camshift --no-run --quiet
OURS="$(cargo bench -p cobotsense-bridge --bench camshift --quiet -- "$CLIP")"
THEIRS="$("$VENV/bin/python" "$TESTDATA/camshift/bench_camshift.py" "$CLIP")"
echo "$OURS" | grep -v '^{'
"$VENV/bin/python" - "$(echo "$OURS" | grep '^{')" "$THEIRS" <<'PY'
import json, sys
ours, cv = json.loads(sys.argv[1]), json.loads(sys.argv[2])
cv1 = cv["threads=1"]
rows = [
    ("full step (HSV+mask+backproject+CAMShift), ms", ours["full_step_ms"], cv1["bgr2hsv+inRange+backproject+camshift_ms"]),
    ("CAMShift alone, us", ours["camshift_only_us"], cv1["camshift_only_us"]),
    # The same answer; we back-project only around the search, cv2's recipe the whole frame.
    ("tracker step (around the search), ms", ours["around_step_ms"], cv1["bgr2hsv+inRange+backproject+camshift_ms"]),
]
print(f"OpenCV {cv['opencv']}, 1 thread; {cv['nproc']} cores; medians (p95)")
print(f"{'':48} {'ours':>16} {'OpenCV':>16} {'ours/OpenCV':>12}")
for name, a, b in rows:
    print(f"{name:48} {a['median']:8.3f} ({a['p95']:6.3f}) {b['median']:8.3f} ({b['p95']:6.3f}) {a['median'] / b['median']:12.2f}")
print(f"{'tracker step from I420 (around the search), ms':48} {ours['i420_step_ms']['median']:8.3f} ({ours['i420_step_ms']['p95']:6.3f})")
PY
