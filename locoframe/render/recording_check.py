"""Checks of a recording file (``poses.npz``) before it is used: a file handed over with a run
folder is untrusted, so everything the renderer reads is checked here, and a wrong file is one
:class:`~locoframe.errors.ConfigError` naming it, the entry and what was expected.

What is checked: an ``.npz`` archive (never unpickled: object arrays are refused) holding
``meta`` (a JSON object: the fields of :class:`RecordingMeta`) and every array of
:data:`SHAPES`, each with its shape (in frames ``f``, joints ``nj``, bodies ``n``, support
points ``c``), a real (float) dtype, or integer for ``support_start``, and finite poses and
times.
"""

from __future__ import annotations

import io
import json
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from locoframe.config import validate
from locoframe.errors import ConfigError
from locoframe.execution.files import read_bytes

#: Newest recording format this locoframe reads.
FORMAT = 1
#: Shape of each array, in frames ``f``, joints ``nj``, bodies ``n``, support points ``c``.
SHAPES: dict[str, tuple[str | int, ...]] = {
    "t": ("f",), "base_pos": ("f", 3), "base_quat": ("f", 4), "q": ("f", "nj"),
    "link_pos": ("f", "n", 3), "link_rot": ("f", "n", 3, 3), "com": ("f", 3), "cop": ("f", 2),
    "zmp": ("f", 2), "cmp": ("f", 2), "support_xy": ("c", 2), "support_start": ("f+1",),
    "push_force": ("f", 3), "push_point": ("f", 3)}
#: What a damaged archive raises (besides numpy's ValueError).
_UNREADABLE = (OSError, EOFError, zipfile.BadZipFile, zlib.error)
#: Arrays that must be finite everywhere (the others are NaN where a point is undefined).
FINITE = ("t", "base_pos", "base_quat", "q", "support_xy", "push_force", "push_point")


class RecordingMeta(BaseModel):
    """The ``meta`` entry: what the renderer reads of it (other keys are kept as they are)."""

    model_config = ConfigDict(extra="allow", allow_inf_nan=False)

    format: int = Field(FORMAT, ge=1, le=FORMAT)
    robot: str
    robot_spec: str | None = None
    backend: str = ""
    fps: float = Field(gt=0, le=1000)
    dt: float = Field(gt=0)
    overlays: bool = True
    body_names: list[str]
    joint_names: list[str]
    fall_time_s: float | None = None


def read_recording_file(path: Path) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """The checked ``meta`` and arrays of the recording file ``path``."""
    try:
        data = np.load(io.BytesIO(read_bytes(path)), allow_pickle=False)  # no links
    except ValueError:  # numpy's last guess is a pickle, never loaded here
        raise ConfigError("not a recording: neither an .npz archive nor an array",
                          file=str(path)) from None
    except _UNREADABLE as exc:
        raise ConfigError(f"not a recording (.npz): {exc}", file=str(path)) from None
    if not isinstance(data, np.lib.npyio.NpzFile):
        raise ConfigError("a single array (.npy), not a recording (.npz)", file=str(path))
    with data:
        missing = [k for k in ("meta", *SHAPES) if k not in data.files]
        if missing:
            raise ConfigError(f"missing from the recording; it holds {sorted(data.files)}",
                              file=str(path), field=missing[0])
        arrays = {}
        for key in ("meta", *SHAPES):
            try:
                arrays[key] = data[key]
            except (ValueError, *_UNREADABLE) as exc:  # ValueError: object arrays
                raise ConfigError(f"cannot be read: {exc}", file=str(path), field=key) from None
    meta = _meta(path, arrays.pop("meta"))
    _check_arrays(path, meta, arrays)
    return meta, arrays


def _meta(path: Path, raw: np.ndarray) -> dict[str, Any]:
    if raw.shape != () or raw.dtype.kind != "U":
        raise ConfigError(f"expected one JSON text, got a {raw.dtype} array of shape "
                          f"{raw.shape}", file=str(path), field="meta")
    try:
        meta = json.loads(str(raw))
    except ValueError as exc:
        raise ConfigError(f"not JSON: {exc}", file=str(path), field="meta") from None
    if not isinstance(meta, dict):
        raise ConfigError(f"expected a JSON object, got a {type(meta).__name__}",
                          file=str(path), field="meta")
    try:
        checked = validate(RecordingMeta, meta)
    except ConfigError as exc:
        raise ConfigError(exc.reason, file=str(path), field=f"meta.{exc.field}") from None
    return {**meta, **checked.model_dump()}


def _check_arrays(path: Path, meta: dict[str, Any], arrays: dict[str, np.ndarray]) -> None:
    """Shapes, dtypes and values of the arrays (module docstring)."""
    t = arrays["t"]
    f = len(t) if t.ndim == 1 else -1
    dims = {"f": f, "f+1": f + 1, "nj": len(meta["joint_names"]),
            "n": len(meta["body_names"]), "c": len(arrays["support_xy"])}
    for key, symbols in SHAPES.items():
        a = arrays[key]
        want = tuple(dims[s] if isinstance(s, str) else s for s in symbols)
        kinds = "iu" if key == "support_start" else "f"
        if a.dtype.kind not in kinds or a.shape != want:
            names = ", ".join(str(s) for s in symbols)
            raise ConfigError(f"expected a {'integer' if kinds == 'iu' else 'float'} array of "
                              f"shape ({names}) = {want}, got {a.dtype} {a.shape}",
                              file=str(path), field=key)
        if key in FINITE and not np.isfinite(a).all():
            raise ConfigError("holds NaN or Inf; expected finite numbers", file=str(path),
                              field=key)
    starts = arrays["support_start"]
    if f < 1 or (np.diff(t) < 0).any():
        raise ConfigError(f"expected one or more frames in time order (got {f})",
                          file=str(path), field="t")
    if starts[0] != 0 or starts[-1] != dims["c"] or (np.diff(starts) < 0).any():
        raise ConfigError(f"expected ascending offsets from 0 to the {dims['c']} support "
                          "points", file=str(path), field="support_start")
