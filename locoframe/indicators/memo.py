"""Per-snapshot memo: indicators measured on one snapshot share their common sub-results
(CoM, ZMP, sensor loads) instead of recomputing them."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from locoframe.backend import Snapshot

_SNAP: list[Any] = [None]  # the snapshot the memo belongs to (kept alive while cached)
_VALUES: dict[str, Any] = {}


def memo(snap: Snapshot, key: str, compute: Callable[[], Any]) -> Any:
    """``compute()`` once per snapshot and key."""
    if _SNAP[0] is not snap:
        _SNAP[0] = snap
        _VALUES.clear()
    if key not in _VALUES:
        _VALUES[key] = compute()
    return _VALUES[key]
