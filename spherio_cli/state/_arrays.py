"""The shape check the containers share."""

from __future__ import annotations

import numpy as np


def _vec(a: object, n: int | None, name: str, width: int | None = None) -> np.ndarray:
    arr = np.ascontiguousarray(a, dtype=np.float64)
    want = (n,) if width is None else (n, width)
    if arr.ndim != len(want) or (n is not None and arr.shape[0] != n) or (width is not None and arr.shape[1] != width):
        raise ValueError(f"SPHState.{name} has shape {arr.shape}; expected {want}")
    return arr
