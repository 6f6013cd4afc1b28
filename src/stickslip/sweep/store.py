"""Checkpoints of long sweeps: finished blocks on disk, so an interrupted sweep resumes.

A checkpoint is a directory (by default ``OUTPUT.checkpoint/`` next to the output file)::

    manifest.json        format, the sweep spec (config TOML, keys, values, initial, block plan)
                         and its SHA-256 hash
    block_000000.npz     the runner's outputs for the points of block 0 (incl. final states)
    block_000001.npz     ...

Each file is written to a temporary name, flushed and renamed into place, so a killed process
leaves either a complete block or none. :meth:`Checkpoint.open` with ``resume=True`` loads the
finished blocks and refuses a checkpoint written for a different sweep.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
from pathlib import Path

import numpy as np

from ..errors import ConfigError

__all__ = ["Checkpoint", "default_store", "spec_hash"]

FORMAT = 1
_BLOCK = "block_{:06d}.npz"


def spec_hash(spec: dict) -> str:
    """SHA-256 of the canonical JSON of a sweep spec (floats by their exact shortest repr)."""
    text = json.dumps(spec, sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


def default_store(output) -> Path:
    """The checkpoint directory that belongs to an output file: ``OUTPUT.checkpoint``."""
    p = Path(output)
    return p.with_name(p.name + ".checkpoint")


def _write_atomic(path: Path, write):
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        write(f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


class Checkpoint:
    """A sweep's checkpoint directory (see module doc)."""

    def __init__(self, path, spec: dict, digest: str):
        self.path = Path(path)
        self.spec = spec
        self.digest = digest

    @classmethod
    def open(cls, path, spec: dict, *, resume: bool, field: str = "--resume") -> Checkpoint:
        """Create a checkpoint for ``spec``, or (``resume=True``) reopen the one at ``path``.

        Raises :class:`~stickslip.errors.ConfigError` if a checkpoint exists and ``resume`` is
        False (it would be lost), or if the existing one was written for a different sweep.
        """
        path = Path(path)
        digest = spec_hash(spec)
        manifest = path / "manifest.json"
        if path.exists() and manifest.exists():
            if not resume:
                raise ConfigError(field, f"{path} holds an unfinished sweep: rerun with --resume to continue it "
                                         "(or delete the directory to start again)")
            try:
                old = json.loads(manifest.read_text())
            except (OSError, ValueError) as exc:
                raise ConfigError(field, f"cannot read {manifest}: {exc}") from None
            if old.get("hash") != digest:
                what = _difference(old.get("spec", {}), spec)
                raise ConfigError(field, f"{path} was written for a different sweep ({what} differ): "
                                         "resume it with the same config and options, or delete it to start again")
            return cls(path, spec, digest)
        if path.exists() and any(path.iterdir()):
            raise ConfigError(field, f"{path} exists and is not a sweep checkpoint: remove it or choose another output")
        path.mkdir(parents=True, exist_ok=True)
        body = json.dumps({"format": FORMAT, "hash": digest, "spec": spec}, indent=1, sort_keys=True)
        _write_atomic(manifest, lambda f: f.write(body.encode()))
        return cls(path, spec, digest)

    def finished(self) -> dict:
        """``{block id: result dict}`` of the blocks on disk."""
        out = {}
        for p in sorted(self.path.glob("block_*.npz")):
            try:
                bid = int(p.stem.split("_")[1])
                with np.load(p, allow_pickle=False) as z:
                    out[bid] = {k: z[k] for k in z.files}
            except (ValueError, OSError, KeyError):
                continue  # an unreadable block is simply run again
        return out

    def save(self, block_id: int, result: dict):
        """Write one finished block (atomically)."""
        arrays = {k: np.asarray(v) for k, v in result.items()}
        for k, v in arrays.items():
            if v.dtype == object:
                arrays[k] = v.astype(str)
        _write_atomic(self.path / _BLOCK.format(block_id), lambda f: np.savez(f, **arrays))

    def remove(self):
        """Delete the checkpoint (after the assembled result is safely written)."""
        discard(self.path)


def discard(path):
    """Delete a checkpoint directory (after the assembled result is safely written)."""
    shutil.rmtree(path, ignore_errors=True)


def _difference(old: dict, new: dict) -> str:
    keys = sorted(set(old) | set(new))
    diff = [k for k in keys if old.get(k) != new.get(k)]
    return ", ".join(diff) if diff else "the engine version"
