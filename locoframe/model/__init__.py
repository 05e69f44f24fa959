"""Robot models from real robot files: URDF or MJCF, read without a physics engine.

:func:`read_model` reads either format into a :class:`RobotModel`; the engines then load
:func:`engine_model_path` (a URDF normalised for them, or the MJCF itself on engines that read
MJCF) or :func:`~locoframe.model.engine_file.engine_urdf` (a URDF in any case). What is
supported and what each engine is given: ``docs/robots.md``.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from locoframe.errors import ModelLoadError
from locoframe.model.assets import AssetRoots
from locoframe.model.geometry import Geom
from locoframe.model.tree import MASSLESS_KG, RobotModel

__all__ = ["MASSLESS_KG", "Geom", "RobotModel", "engine_model_path", "model_format",
           "read_model"]


def model_format(path: str | Path) -> str:
    """``"urdf"`` or ``"mjcf"``, from the file's root element."""
    path = Path(path)
    try:
        for _, el in ET.iterparse(path, events=("start",)):
            return {"robot": "urdf", "mujoco": "mjcf"}.get(el.tag, el.tag)
    except (OSError, ET.ParseError) as exc:
        raise ModelLoadError(f"{path}: cannot read the model: {exc}") from exc
    raise ModelLoadError(f"{path}: empty model file")


def read_model(path: str | Path, roots: AssetRoots | None = None) -> RobotModel:
    """A URDF (``<robot>``) or MJCF (``<mujoco>``) file as a :class:`RobotModel`; with
    ``roots`` (``robot init``), every file it reads must lie inside them
    (:mod:`locoframe.model.assets`)."""
    fmt = model_format(path)
    if fmt == "urdf":
        from locoframe.model.urdf_reader import read_urdf

        return read_urdf(path, roots)
    if fmt == "mjcf":
        from locoframe.model.mjcf_reader import read_mjcf

        return read_mjcf(path, roots)
    raise ModelLoadError(f"{path}: root element is <{fmt}>, expected <robot> (URDF) or "
                         "<mujoco> (MJCF)")


def engine_model_path(model: RobotModel) -> Path:
    """The file an engine should load: a normalised URDF, or the MJCF file itself."""
    if model.format == "mjcf":
        return model.path
    from locoframe.model.engine_file import engine_urdf

    return engine_urdf(model)
