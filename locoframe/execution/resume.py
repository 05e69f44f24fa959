"""Resuming a folder: a rerun into the same folder must be the same experiment.

A folder's ``config.json`` holds the batch's configuration and, under ``inputs``, the sha256 of
every input file by role (``robot`` spec, robot ``model``, ``gait``, CPG ``network``; the gaits
of a transfer as ``gait:<name>``). A resume compares both: a changed value is refused naming the
key, a changed file is refused naming the file (docs/execution.md §2). Which files a batch reads
is the experiment's to say (:func:`locoframe.experiments.resume.robot_inputs`).
"""

from __future__ import annotations

import hashlib
import json
import warnings
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from locoframe.errors import ConfigError, LocoframeWarning
from locoframe.json_safe import json_safe


def sha256(path: Path) -> str:
    """The sha256 of a file's content (hex)."""
    h = hashlib.sha256()
    with Path(path).open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def hash_inputs(files: dict[str, Path]) -> dict[str, dict[str, str]]:
    """``{role: {"file", "sha256"}}`` of the input files by role."""
    return {role: {"file": str(path), "sha256": sha256(path)} for role, path in files.items()}


def check_same_config(path: Path, old: dict[str, Any], config: dict[str, Any], *,
                      ignore: Iterable[str] = ()) -> None:
    """Every key of ``config`` and of the earlier configuration ``old`` (read from ``path``)
    but ``ignore`` and ``inputs`` must have the same value in both (absent: None); otherwise
    a :class:`ConfigError` naming the key and both values. ``config`` is compared as
    ``config.json`` stores it (JSON: a tuple is a list, a non-finite float null)."""
    skip = {*ignore, "inputs"}
    config = json.loads(json.dumps(json_safe(config)))
    for key in [*config, *(k for k in old if k not in config)]:
        if key not in skip and old.get(key) != config.get(key):
            raise ConfigError(f"cannot resume: {key} was {old.get(key)!r}, now "
                              f"{config.get(key)!r}; use another --out or the same settings",
                              file=str(path), field=key)


def check_same_inputs(path: Path, old: dict[str, dict[str, str]],
                      new: dict[str, dict[str, str]]) -> None:
    """Each input file must have the content it had when the folder's runs were made: a
    :class:`ConfigError` naming the file otherwise. Roles the folder records no hash for are
    warned about and recorded from then on."""
    folder = path.parent
    unknown = [now["file"] for role, now in new.items() if role not in old]
    if unknown:
        warnings.warn(f"{path} records no hash of {', '.join(unknown)} (written by an earlier "
                      "locoframe): the runs already stored cannot be checked against them; "
                      "they are recorded from now on", LocoframeWarning, stacklevel=4)
    for role, now in new.items():
        then = old.get(role)
        if then is not None and then["sha256"] != now["sha256"]:
            raise ConfigError(
                f"cannot resume {folder}: this {role} file changed since the runs there were "
                f"made (sha256 {then['sha256'][:12]} then, {now['sha256'][:12]} now; it was "
                f"{then['file']}); restore it or use another --out", file=now["file"])


def invocation(argv: list[str], config_file: str | None) -> dict[str, Any]:
    """A command's line and its ``--config`` file (path and sha256), for ``manifest.json``.
    The file is not compared on resume: the settings read from it are, key by key (a resume
    may change a count in it, or the workers)."""
    out: dict[str, Any] = {"command": ["locoframe", *argv]}
    if config_file is not None:
        out["config_file"] = {"file": config_file, "sha256": sha256(Path(config_file))}
    return out


def version_changes(old: dict[str, Any], new: dict[str, Any]) -> list[str]:
    """What differs between two manifest entries' versions, as ``"name a -> b"``."""
    def flat(entry: dict[str, Any]) -> dict[str, Any]:
        out = {"locoframe": entry.get("locoframe_version"), **(entry.get("engines") or {})}
        engine = entry.get("engine") or {}
        if engine.get("backend"):
            out.setdefault(engine["backend"], engine.get("engine_version"))
        return {k: v for k, v in out.items() if v is not None}

    a, b = flat(old), flat(new)
    return [f"{k} {a[k]} -> {b[k]}" for k in sorted(set(a) & set(b)) if a[k] != b[k]]
