#!/usr/bin/env python3
"""Compares two model folders (e.g. scripts/models.sh --from-registries output against the prebuilt copies).

Usage: check_models.py DIR_A DIR_B
   (run it with the models venv: ~/.cache/cobotsense/models-venv/bin/python scripts/check_models.py A B)

For each ONNX model: same input and output names, element types and shapes, and the same numbers on a fixed
random input in [-1, 1) (onnxruntime, CPU, one thread); prints one line per model with the max abs diff per
output. Converted ONNX files are not byte-identical between tf2onnx/torch runs, so bytes are not compared.
Label files must be byte-identical. Exits 1 if any diff > 1e-4, any name/shape/type differs or a file is
missing.
"""
import os
import sys

import numpy as np

MODELS = ["person_ssdlite_mbv2.onnx", "efficientnet_lite0.onnx", "ssd_mbv2_oidv4.onnx"]
LABELS = ["imagenet_labels.txt", "oidv4_labelmap.txt"]
TOL = 1e-4


def session(path):
    import onnxruntime as ort

    so = ort.SessionOptions()
    so.intra_op_num_threads = 1
    so.inter_op_num_threads = 1
    return ort.InferenceSession(path, so, providers=["CPUExecutionProvider"])


def signature(args):
    return [(a.name, a.type, list(a.shape)) for a in args]


def check_model(name, a_dir, b_dir):
    sa, sb = session(os.path.join(a_dir, name)), session(os.path.join(b_dir, name))
    ia, ib = signature(sa.get_inputs()), signature(sb.get_inputs())
    oa, ob = signature(sa.get_outputs()), signature(sb.get_outputs())
    if ia != ib or oa != ob:
        return False, f"{name}: signature differs: inputs {ia} vs {ib}; outputs {oa} vs {ob}"
    feeds = {}
    for i, (iname, itype, shape) in enumerate(ia):
        if itype != "tensor(float)" or not all(isinstance(d, int) and d > 0 for d in shape):
            return False, f"{name}: input {iname} is {itype} {shape}, expected a float tensor of fixed shape"
        feeds[iname] = np.random.default_rng(1234 + i).uniform(-1, 1, size=shape).astype(np.float32)
    ra, rb = sa.run(None, feeds), sb.run(None, feeds)
    ok, parts = True, []
    for (oname, _, _), x, y in zip(oa, ra, rb):
        if x.shape != y.shape:
            ok = False
            parts.append(f"{oname} shape {x.shape} vs {y.shape}")
            continue
        d = float(np.max(np.abs(x.astype(np.float64) - y.astype(np.float64)))) if x.size else 0.0
        ok = ok and d <= TOL
        parts.append(f"{oname} {list(x.shape)} max abs diff {d:.3g}" + ("" if d <= TOL else f" > {TOL}"))
    inputs = ", ".join(f"{n} {s}" for n, _, s in ia)
    return ok, f"{name}: {'ok' if ok else 'DIFFERS'}: input {inputs}; " + "; ".join(parts)


def main():
    if len(sys.argv) != 3 or not all(os.path.isdir(d) for d in sys.argv[1:]):
        sys.stderr.write(__doc__)
        return 2
    a_dir, b_dir = sys.argv[1:]
    all_ok = True
    for name in MODELS + LABELS:
        missing = [d for d in (a_dir, b_dir) if not os.path.isfile(os.path.join(d, name))]
        if missing:
            print(f"{name}: MISSING in {', '.join(missing)}")
            all_ok = False
            continue
        if name in LABELS:
            with open(os.path.join(a_dir, name), "rb") as f:
                a = f.read()
            with open(os.path.join(b_dir, name), "rb") as f:
                b = f.read()
            ok = a == b
            print(f"{name}: {'ok: byte-identical' if ok else 'DIFFERS'} ({len(a)} / {len(b)} bytes)")
        else:
            ok, line = check_model(name, a_dir, b_dir)
            print(line)
        all_ok = all_ok and ok
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
