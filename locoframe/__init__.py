"""locoframe"""

from locoframe.numba_cache import ensure_cache_dir

ensure_cache_dir()  # before any compiled kernel is imported (read-only installs)
