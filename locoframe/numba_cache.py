"""Where numba caches the compiled kernels (docs/timing.md §3), for read-only installs.

The per-step kernels are compiled with ``cache=True``: on first use numba writes them to the
``__pycache__`` beside their module, or, where that is not writable (a read-only install), to
its user-wide cache (``$XDG_CACHE_HOME/numba``, else ``~/.cache/numba``). Where neither is
writable numba refuses to decorate the function, so importing a kernel module fails. Before
any kernel module is imported, :func:`ensure_cache_dir` then points ``NUMBA_CACHE_DIR`` at a
per-user folder in the temporary directory. A ``NUMBA_CACHE_DIR`` already set is kept.
"""

from __future__ import annotations

import os
import sys
import tempfile
from collections.abc import Mapping
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def writable(path: Path) -> bool:
    """Whether a file can be made in ``path`` (created if missing), as numba tests it."""
    try:
        path.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
    except OSError:
        return False
    return True


def user_cache_dir(env: Mapping[str, str]) -> Path | None:
    """numba's user-wide cache folder on Linux and macOS (None elsewhere)."""
    if sys.platform == "darwin":
        return Path(env.get("HOME", "~")).expanduser() / "Library" / "Caches" / "numba"
    if sys.platform.startswith("win"):
        return None
    base = env.get("XDG_CACHE_HOME") or str(Path(env.get("HOME", "~")).expanduser() / ".cache")
    return Path(base) / "numba"


def cache_dir_fallback(env: Mapping[str, str], package_dir: Path = PACKAGE_DIR) -> str | None:
    """The ``NUMBA_CACHE_DIR`` to set, or None: numba has a writable place of its own (the
    package's ``__pycache__`` or its user-wide cache) or the variable is set already."""
    if env.get("NUMBA_CACHE_DIR"):
        return None
    if writable(package_dir / "__pycache__"):
        return None
    user = user_cache_dir(env)
    if user is None or writable(user):
        return None
    uid = os.getuid() if hasattr(os, "getuid") else 0
    return str(Path(tempfile.gettempdir()) / f"locoframe-numba-{uid}")


def ensure_cache_dir() -> None:
    """Set ``NUMBA_CACHE_DIR`` where :func:`cache_dir_fallback` says (also in numba's config
    if numba is imported already)."""
    path = cache_dir_fallback(os.environ)
    if path is None:
        return
    os.environ["NUMBA_CACHE_DIR"] = path
    numba = sys.modules.get("numba")
    if numba is not None:
        numba.config.CACHE_DIR = path
