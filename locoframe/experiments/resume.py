"""The input files and engine versions of an experiment on a registered robot, for its
``config.json`` and ``manifest.json``; the comparison on resume is
:mod:`locoframe.execution.resume` (docs/execution.md §2).
"""

from __future__ import annotations

from collections.abc import Iterable
from importlib.metadata import version
from pathlib import Path
from typing import Any


def robot_inputs(robot: str, *, gaits: Iterable[str | None] = (), controller: str | None = None,
                 controller_params: dict[str, Any] | None = None) -> dict[str, Path]:
    """The input files of a batch on a registered robot: its spec and model; the files of
    ``gaits`` (one: role ``gait``; several: ``gait:<name>``); the network of a controller
    that takes one (the CPG)."""
    from locoframe.registry import get_registry
    from locoframe.robot import load_robot
    from locoframe.session import gait_path

    reg = get_registry()
    model = load_robot(reg.robot_path(robot))
    files = {"robot": model.spec_path, "model": model.urdf_path}
    gaits = list(gaits)
    for g in gaits:
        files["gait" if len(gaits) == 1 else f"gait:{g}"] = gait_path(model, g)
    if controller and "network" in reg.get("controllers", controller).Params.model_fields:
        from locoframe.controllers.cpg import network_path

        files["network"] = network_path(model, (controller_params or {}).get("network"))
    return files


def versions(backends: Iterable[str]) -> dict[str, Any]:
    """``locoframe_version`` and ``engines`` (backend -> engine version) for a manifest."""
    from locoframe.registry import get_registry

    reg = get_registry()
    return {"locoframe_version": version("locoframe"),
            "engines": {b: reg.get("backends", b).engine_version() for b in backends}}
