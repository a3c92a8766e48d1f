"""Sets model options that need no weights (e.g. `ball_sharp`, how a Pong model draws its
ball in predictions) in a dpwm weights file's config, tensors untouched, into a new file:

    python3 scripts/set-option.py IN.safetensors OUT.safetensors ball_sharp=0.3 [KEY=VALUE...]

VALUE is JSON. The file is checked when a model loads it (`dpwm eval`, the package), which
refuses an option outside its range by name; OUT is written whole or not at all.
"""

import json
import os
import struct
import sys

NO_WEIGHTS = {"ball_sharp"}


def main(src, dst, *settings):
    data = open(src, "rb").read()
    (n,) = struct.unpack("<Q", data[:8])
    header = json.loads(data[8 : 8 + n])
    meta = json.loads(header["__metadata__"]["dpwm"])
    for setting in settings:
        key, _, value = setting.partition("=")
        if key not in NO_WEIGHTS:
            sys.exit(f"set-option.py: {key!r} is not an option that needs no weights ({', '.join(sorted(NO_WEIGHTS))})")
        try:
            meta["config"][key] = json.loads(value)
        except json.JSONDecodeError:
            sys.exit(f"set-option.py: {setting!r}: the value is not JSON")
    header["__metadata__"]["dpwm"] = json.dumps(meta, separators=(",", ":"))
    text = json.dumps(header, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 8)
    tmp = dst + ".tmp"
    with open(tmp, "wb") as f:
        f.write(struct.pack("<Q", len(text)) + text + data[8 + n :])
    os.replace(tmp, dst)


if __name__ == "__main__":
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
