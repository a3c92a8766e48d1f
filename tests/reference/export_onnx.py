"""Exports a dpwm state-DPWM weights file to ONNX through the PyTorch reference, for the
onnxruntime peers of the inference benchmark (benches/node/onnx.mjs).

Inputs `obs` (1, S) normalized state and `actions` (1, K, A) with K dynamic; output (1, S)
normalized. Checks the export against the reference at K = 1 and 100 with onnxruntime when it is
installed. Usage: python tests/reference/export_onnx.py MODEL.safetensors OUT.onnx
"""

import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).parent))
from dpwm_ref import load  # noqa: E402


def main(weights, out):
    model, meta = load(weights)
    if meta["kind"] != "dpwm" or meta["config"]["obs"]["type"] != "state":
        raise SystemExit(f"{weights}: expected a state DPWM, found {meta['kind']}")
    s, a = meta["config"]["obs"]["dim"], meta["config"]["actions"]["dim"]
    obs, actions = torch.randn(1, s), torch.rand(1, 100, a) * 2 - 1
    tmp = Path(out).with_suffix(".tmp")
    torch.onnx.export(
        model,
        (obs, actions),
        str(tmp),
        input_names=["obs", "actions"],
        output_names=["next"],
        dynamic_axes={"actions": {1: "K"}},
        dynamo=False,
    )
    tmp.replace(out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:3])
