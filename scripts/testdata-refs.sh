#!/usr/bin/env bash
# Regenerates the reference outputs in tests/data with the trusted implementations that made them, into
# OUT_DIR (never over tests/data: references are compared, not replaced), and compares them with the
# committed ones:
#   - cv2.CamShift track of the Y4M clip (opencv-python-headless 4.14.0.94): camshift/vtest_f030_camshift_cv4.*
#   - onnxruntime 1.32.0 outputs of the three models on the photos: refs/models/*.json, *.cls_in.npy, *.cls_logits.npy
#   - Open3D 0.20.0 create_from_depth_image on both depth PNGs: refs/open3d_ref.json (with WITH_OPEN3D=1; ~400 MB wheel)
#
# Usage: scripts/testdata-refs.sh OUT_DIR
#
# Needs scripts/testdata.sh (the clip) and scripts/models.sh (the models) first, python3 with venv, and PyPI.
# The venv lives in ${XDG_CACHE_HOME:-~/.cache}/cobotsense/refs-venv. Not part of `make test`. Timing files
# (*timing*.json, *.params.json's timings) differ from run to run; every other file should be identical, or
# equal to the last digit printed (onnxruntime's float32 sums are not bit-stable across CPUs).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DATA="$ROOT/tests/data"
VENV="${XDG_CACHE_HOME:-$HOME/.cache}/cobotsense/refs-venv"
SCRIPT_PREFIX=testdata-refs
# shellcheck source=scripts/lib.sh
source "$ROOT/scripts/lib.sh"
[ $# -eq 1 ] && [ "${1#-}" = "$1" ] || { usage; exit 2; }
OUT="$(realpath -m "$1")"
case "$OUT/" in "$DATA/"*) die "OUT_DIR must be outside tests/data" ;; esac

"$ROOT/scripts/testdata.sh"
for f in efficientnet_lite0.onnx person_ssdlite_mbv2.onnx ssd_mbv2_oidv4.onnx imagenet_labels.txt oidv4_labelmap.txt; do
  [ -f "$ROOT/public/models/$f" ] || die "public/models/$f is missing: run scripts/models.sh"
done

if [ ! -x "$VENV/bin/python" ]; then
  say "python venv $VENV"
  python3 -m venv "$VENV"
fi
"$VENV/bin/pip" install -q opencv-python-headless==4.14.0.94 numpy==2.4.6 onnxruntime==1.32.0 pillow==11.3.0
[ "${WITH_OPEN3D:-0}" != 1 ] || "$VENV/bin/pip" install -q open3d==0.20.0

mkdir -p "$OUT"/{camshift,refs/models,models,video,rgbd}
# The scripts read their inputs relative to the folder they run in, as in tests/data.
cp "$DATA"/camshift/*.py "$OUT/camshift/"
cp "$DATA"/refs/*.py "$OUT/refs/"
ln -sfn "$DATA/video/vtest_f030-129_640x480.y4m" "$OUT/video/vtest_f030-129_640x480.y4m"
ln -sfn "$DATA/rgbd/mrpt_openni2_bookshelf" "$OUT/rgbd/mrpt_openni2_bookshelf"
ln -sfn "$DATA/rgbd/middlebury2014_motorcycle_q" "$OUT/rgbd/middlebury2014_motorcycle_q"
for f in "$ROOT"/public/models/*.onnx "$ROOT"/public/models/*.txt "$DATA/models/ssd300_anchors_yxyx.npy"; do
  ln -sfn "$f" "$OUT/models/$(basename "$f")"
done

say "cv2.CamShift reference track"
(cd "$OUT/camshift" && "$VENV/bin/python" camshift_ref.py ../video/vtest_f030-129_640x480.y4m vtest_f030_camshift_cv4 \
  --window 512,199,55,111)
say "onnxruntime references (classifier, person detector, OIDv4 detector)"
"$VENV/bin/python" "$OUT/refs/make_model_refs.py" "$OUT/models" "$DATA/images" "$OUT/refs/models"
"$VENV/bin/python" "$OUT/refs/make_oid_refs.py" "$OUT/models" "$DATA/images" "$OUT/refs/models"
if [ "${WITH_OPEN3D:-0}" = 1 ]; then
  say "Open3D reference"
  "$VENV/bin/python" "$OUT/refs/open3d_ref.py" >"$OUT/refs/open3d_ref.json"
fi

say "comparing with tests/data"
status=0
cd "$DATA"
# JSON files: the same structure and strings, numbers within float32 rounding (onnxruntime's sums are not
# bit-stable across CPUs: scores 1-2 ulp, box corners after the exp of the decoder up to ~20 ulp, 2e-6
# relative, 5e-5 px); anything else must be byte-identical.
close_json() {
  "$VENV/bin/python" - "$1" "$2" <<'PY'
import json, math, sys
def close(a, b):
    if isinstance(a, bool) or isinstance(b, bool) or isinstance(a, str) or a is None:
        return a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-5, abs_tol=1e-6)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(close(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(close(a[k], b[k]) for k in a)
    return a == b
with open(sys.argv[1]) as x, open(sys.argv[2]) as y:
    sys.exit(0 if close(json.load(x), json.load(y)) else 1)
PY
}
for f in camshift/vtest_f030_camshift_cv4.csv refs/models/*.json refs/open3d_ref.json; do
  [ -f "$OUT/$f" ] || continue
  if cmp -s "$OUT/$f" "$DATA/$f"; then
    echo "same      $f"
  elif [ "${f##*.}" = json ] && close_json "$OUT/$f" "$DATA/$f"; then
    echo "close     $f (numbers within float32 rounding, 1e-5 relative)"
  else
    echo "DIFFERENT $f"; status=1
  fi
done
exit "$status"
