"""Episode files and dataset metadata shared by the collectors (docs/data-format.md)."""

import hashlib
import io
import json
import os
import sys
import time
from importlib import metadata

import numpy as np

FORMAT_VERSION = 1


def split_seeds(seed, n_train, n_eval):
    """Per-episode seeds; train and evaluation episodes never share one."""
    base = seed * 1_000_000
    return [base + i for i in range(n_train)], [base + 500_000 + i for i in range(n_eval)]


def write_atomic(path, data: bytes):
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def save_episode(path, **arrays):
    """Writes one compressed .npz atomically and returns its sha256."""
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    data = buf.getvalue()
    write_atomic(path, data)
    return hashlib.sha256(data).hexdigest()


def versions(*packages):
    return {p: metadata.version(p) for p in packages}


def write_meta(out, meta):
    write_atomic(os.path.join(out, "meta.json"), (json.dumps(meta, indent=2) + "\n").encode())


class Progress:
    """A one-line progress report with rate and ETA, on stderr."""

    def __init__(self, total, what):
        self.total, self.what, self.start, self.done = total, what, time.time(), 0

    def update(self, n, note=""):
        self.done += n
        dt = max(time.time() - self.start, 1e-9)
        rate = self.done / dt
        eta = (self.total - self.done) / rate if rate > 0 else 0
        sys.stderr.write(f"\r{self.what}: {self.done}/{self.total} [{rate:.0f}/s, ETA {eta:.0f}s] {note}   ")
        sys.stderr.flush()

    def close(self):
        sys.stderr.write("\n")
        return time.time() - self.start
