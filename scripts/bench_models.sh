#!/usr/bin/env bash
# Model inference time, tract (ours) against onnxruntime (PyPI onnxruntime 1.32.0, one thread, in a venv under
# ~/.cache/cobotsense/bench-venv made on first use), on the same input tensors in the same run. Prints both
# and the ratio ours/onnxruntime for each of the three models.
#
# Usage: scripts/bench_models.sh   (COBOTSENSE_BENCH_OPS=tract: tract's own convolutions instead of ours, for comparison)
set -euo pipefail
# shellcheck source=scripts/env.sh
source "$(dirname "$0")/env.sh"
cd "$ROOT"

VENV="$HOME/.cache/cobotsense/bench-venv"
[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
if ! "$VENV/bin/python" -c 'import onnxruntime, sys; sys.exit(onnxruntime.__version__ != "1.32.0")' 2>/dev/null; then
  "$VENV/bin/pip" install --quiet onnxruntime==1.32.0 numpy
fi

# Build first, so the compiler does not share the cores with either timing.
cargo bench -p cobotsense-bridge --bench models --no-run --quiet
OURS="$(cargo bench -p cobotsense-bridge --bench models --quiet)"
echo "$OURS" | grep -v '^\['
"$VENV/bin/python" - "$(echo "$OURS" | grep '^\[')" <<'PY'
import json, sys, time
import numpy as np, onnxruntime as ort
models = json.loads(sys.argv[1])
options = ort.SessionOptions()
options.intra_op_num_threads = 1
options.inter_op_num_threads = 1
print(f"onnxruntime {ort.__version__}, 1 thread; medians of 30 runs (p95)")
print(f"{'':46} {'tract':>16} {'onnxruntime':>16} {'tract/ort':>10}")
for m in models:
    session = ort.InferenceSession(m["onnx"], options, providers=["CPUExecutionProvider"])
    x = np.fromfile(m["input"], dtype=np.float32).reshape(m["shape"])
    for _ in range(3):
        session.run(None, {m["input_name"]: x})
    ms = []
    for _ in range(30):
        started = time.perf_counter()
        session.run(None, {m["input_name"]: x})
        ms.append((time.perf_counter() - started) * 1e3)
    ms.sort()
    median, p95 = ms[15], ms[int(29 * 0.95)]
    print(f"{m['name']:46} {m['median_ms']:7.1f} ({m['p95_ms']:6.1f}) {median:7.1f} ({p95:6.1f}) {m['median_ms'] / median:10.2f}")
PY
