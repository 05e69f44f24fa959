"""Resuming long experiments: a rerun into the same folder must be the same experiment."""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from locoframe.errors import ConfigError


def check_same_config(path: Path, config: dict[str, Any], *, ignore: Iterable[str] = ()) -> None:
    """If ``path`` holds an earlier configuration, every key of ``config`` (but ``ignore``)
    must match it; otherwise raise :class:`ConfigError` naming the key and both values."""
    if not path.exists():
        return
    old = json.loads(path.read_text())
    skip = set(ignore)
    for key, value in config.items():
        if key not in skip and old.get(key) != value:
            raise ConfigError(f"cannot resume: {key} was {old.get(key)!r}, now {value!r}; use "
                              "another --out or the same settings", file=str(path), field=key)
