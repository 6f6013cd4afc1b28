"""The page's binary payload: arrays packed once, gzip-compressed and base64-embedded in the HTML.

A series is stored as 16-bit integers over its own range ``[lo, hi]`` (``v = lo + q (hi - lo) /
65535``: within ``(hi - lo) / 131070`` of the value, far below a pixel), delta-encoded so that the
smooth signals of a run compress well. Float64 arrays (the ranges, map values) are stored as they
are, a log's tracks (which have gaps) as float32 with their NaNs. Every part starts at a
multiple of 8 bytes, so the page reads it with typed-array views.
"""

from __future__ import annotations

import numpy as np

__all__ = ["Blob", "quantize", "dequantize"]

LEVELS = 65535


def quantize(rows):
    """``(q, lo, hi)``: rows of a 2-D float array as uint16 levels over each row's range."""
    a = np.asarray(rows, dtype=np.float64)
    a = np.where(np.isfinite(a), a, np.nan)
    lo = np.nanmin(a, axis=1) if a.size else np.zeros(0)
    hi = np.nanmax(a, axis=1) if a.size else np.zeros(0)
    lo, hi = np.nan_to_num(lo), np.nan_to_num(hi)
    span = np.where(hi > lo, hi - lo, 1.0)
    q = np.rint((np.nan_to_num(a, nan=0.0) - lo[:, None]) / span[:, None] * LEVELS)
    return np.clip(q, 0, LEVELS).astype(np.uint16), lo, hi


def dequantize(q, lo, hi):
    """The values the page shows for levels ``q`` (the inverse of :func:`quantize`, to the level)."""
    span = np.where(hi > lo, hi - lo, 0.0)
    return lo[:, None] + q.astype(np.float64) * (span[:, None] / LEVELS)


class Blob:
    """Collects arrays; :meth:`encode` gives the gzip + base64 text of all of them."""

    def __init__(self):
        self._parts, self._size = [], 0

    def _add(self, data: bytes) -> int:
        off = self._size
        pad = (-len(data)) % 8
        self._parts.append(data + b"\0" * pad)
        self._size += len(data) + pad
        return off

    def f64(self, values) -> dict:
        """A float64 array: ``{"f64": offset, "n": size}``."""
        a = np.ascontiguousarray(values, dtype="<f8").ravel()
        return {"f64": self._add(a.tobytes()), "n": int(a.size)}

    def f32(self, values) -> dict:
        """A float32 array (NaN kept: a log's gaps): ``{"f32": offset, "n": size}``."""
        a = np.ascontiguousarray(values, dtype="<f4").ravel()
        return {"f32": self._add(a.tobytes()), "n": int(a.size)}

    def q16(self, rows) -> dict:
        """Rows of a 2-D array, quantized and delta-encoded: ``{"q16", "rows", "cols", "lo", "hi"}``."""
        q, lo, hi = quantize(rows)
        d = np.diff(q.astype(np.int64), axis=1, prepend=0) % 65536
        off = self._add(np.ascontiguousarray(d, dtype="<u2").tobytes())
        return {"q16": off, "rows": int(q.shape[0]), "cols": int(q.shape[1]), "lo": self.f64(lo), "hi": self.f64(hi)}

    def encode(self) -> str:
        import base64
        import gzip

        return base64.b64encode(gzip.compress(b"".join(self._parts), compresslevel=9, mtime=0)).decode("ascii")
