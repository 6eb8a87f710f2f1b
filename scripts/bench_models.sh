#!/usr/bin/env bash
# Model inference time, tract (ours) against onnxruntime (PyPI onnxruntime 1.32.0, one thread, in a venv under
# ~/.cache/cobotsense/bench-venv made on first use), on the same input tensors in the same run. Prints both
# and the ratio ours/onnxruntime for each of the three models.
#
# Usage: scripts/bench_models.sh   (COBOTSENSE_BENCH_OPS=tract: tract's own convolutions instead of ours, for comparison;
#        COBOTSENSE_BENCH_ISA=avx2: our 1x1 convolution on AVX2 where the CPU has AVX-512;
#        BENCH_ROUNDS=N: N rounds of both halves back to back, then each model's ratios over the rounds: a machine
#        whose speed moves between the two halves of one round shows as the rounds' spread;
#        BENCH_PAIRS=N: then N pairs per model, one run of ours and one of onnxruntime back to back, the pair's
#        order alternating, so that a slow spell of the machine lands on both: the ratio of the medians and the
#        median of the pairs' ratios)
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
ROUNDS="${BENCH_ROUNDS:-1}"
PAIRS="${BENCH_PAIRS:-0}"
[[ "$PAIRS" =~ ^[0-9]+$ ]] || { echo "bench_models: BENCH_PAIRS=$PAIRS: a whole number of pairs" >&2; exit 2; }
[[ "$ROUNDS" =~ ^[1-9][0-9]*$ ]] || { echo "bench_models: BENCH_ROUNDS=$ROUNDS: a whole number of rounds, 1 or more" >&2; exit 2; }
RATIOS="$(mktemp)"
trap 'rm -f "$RATIOS"' EXIT
for round in $(seq 1 "$ROUNDS"); do
  [ "$ROUNDS" = 1 ] || echo "== round $round of $ROUNDS"
  OURS="$(cargo bench -p cobotsense-bridge --bench models --quiet)"
  # The profile (every line but the JSON one) once.
  [ "$round" != 1 ] || echo "$OURS" | grep -v '^\['
  "$VENV/bin/python" - "$(echo "$OURS" | grep '^\[')" "$RATIOS" <<'PY'
import json, sys, time
import numpy as np, onnxruntime as ort
models = json.loads(sys.argv[1])
options = ort.SessionOptions()
options.intra_op_num_threads = 1
options.inter_op_num_threads = 1
print(f"onnxruntime {ort.__version__}, 1 thread; medians of 30 runs (p95)")
print(f"{'':46} {'tract':>16} {'onnxruntime':>16} {'tract/ort':>10}")
with open(sys.argv[2], "a") as ratios:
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
        ratios.write(f"{m['median_ms'] / median}\t{m['name']}\n")
PY
done
if [ "$ROUNDS" != 1 ]; then
  "$VENV/bin/python" - "$RATIOS" <<'PY'
import statistics, sys
by_model = {}
for line in open(sys.argv[1]):
    ratio, name = line.rstrip("\n").split("\t")
    by_model.setdefault(name, []).append(float(ratio))
print(f"tract/ort over {len(next(iter(by_model.values())))} rounds: median (range)")
for name, ratios in by_model.items():
    print(f"{name:46} {statistics.median(ratios):6.2f} ({min(ratios):.2f}-{max(ratios):.2f})")
PY
fi
if [ "$PAIRS" != 0 ]; then
  "$VENV/bin/python" - "$PAIRS" <<'PY'
import json, os, statistics, subprocess, sys, time
import numpy as np, onnxruntime as ort
pairs = int(sys.argv[1])
# Our bench as a server: one run of model i per line `run i`, answered `ms <time>` (nothing else on its
# stdout after the JSON line: no A/B comparison).
server_env = {k: v for k, v in os.environ.items() if k != "COBOTSENSE_BENCH_AB"}
ours = subprocess.Popen(
    ["cargo", "bench", "-p", "cobotsense-bridge", "--bench", "models", "--quiet"],
    stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
    env={**server_env, "COBOTSENSE_BENCH_SERVE": "1"},
)
models = next(json.loads(line) for line in ours.stdout if line.startswith("["))
options = ort.SessionOptions()
options.intra_op_num_threads = 1
options.inter_op_num_threads = 1

def run_ours(i):
    ours.stdin.write(f"run {i}\n")
    ours.stdin.flush()
    answer = ours.stdout.readline().split()
    if len(answer) != 2 or answer[0] != "ms":
        sys.exit(f"bench_models: the bench answered {answer!r}")
    return float(answer[1])

print(f"paired: {pairs} pairs per model, one run of each back to back, order alternating; ms")
print(f"{'':46} {'tract':>7} {'ort':>7} {'ratio of medians':>17} {'median of ratios (p10-p90)':>28}")
for i, m in enumerate(models):
    session = ort.InferenceSession(m["onnx"], options, providers=["CPUExecutionProvider"])
    x = np.fromfile(m["input"], dtype=np.float32).reshape(m["shape"])
    feed = {m["input_name"]: x}

    def run_ort():
        started = time.perf_counter()
        session.run(None, feed)
        return (time.perf_counter() - started) * 1e3

    for _ in range(3):
        run_ours(i), run_ort()
    mine, theirs = [], []
    for k in range(pairs):
        if k % 2 == 0:
            mine.append(run_ours(i)); theirs.append(run_ort())
        else:
            theirs.append(run_ort()); mine.append(run_ours(i))
    ratios = sorted(a / b for a, b in zip(mine, theirs))
    p10, p90 = ratios[int(0.1 * (pairs - 1))], ratios[int(0.9 * (pairs - 1))]
    om, tm = statistics.median(mine), statistics.median(theirs)
    print(f"{m['name']:46} {om:7.1f} {tm:7.1f} {om / tm:17.2f} {statistics.median(ratios):15.2f} ({p10:.2f}-{p90:.2f})")
ours.stdin.close()
ours.wait()
PY
fi
