"""Where the compiled kernels are cached: numba's own places, else a temporary folder."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from locoframe.numba_cache import cache_dir_fallback, writable


def unwritable(tmp_path: Path) -> Path:
    """A folder that cannot be made, even by root: its parent is a file."""
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    return blocker / "dir"


def test_a_set_numba_cache_dir_is_kept(tmp_path) -> None:
    env = {"NUMBA_CACHE_DIR": str(tmp_path), "XDG_CACHE_HOME": str(unwritable(tmp_path))}
    assert cache_dir_fallback(env, unwritable(tmp_path)) is None


def test_a_writable_package_or_user_cache_needs_nothing(tmp_path) -> None:
    assert cache_dir_fallback({"XDG_CACHE_HOME": str(unwritable(tmp_path))}, tmp_path) is None
    env = {"XDG_CACHE_HOME": str(tmp_path / "xdg")}
    assert cache_dir_fallback(env, unwritable(tmp_path)) is None
    assert (tmp_path / "xdg" / "numba").is_dir()  # made, as numba would


def test_neither_writable_gives_a_temporary_folder(tmp_path) -> None:
    env = {"XDG_CACHE_HOME": str(unwritable(tmp_path))}
    path = cache_dir_fallback(env, unwritable(tmp_path))
    assert path is not None and "locoframe-numba-" in path
    assert writable(Path(path))


def test_kernels_are_cached_to_disk_not_compiled_on_every_first_call(tmp_path) -> None:
    """A fresh process with a fresh NUMBA_CACHE_DIR writes the CPG and sensor kernels there;
    a second process loads them (numba's own statistics: no compilation)."""
    code = """
import numpy as np
from locoframe.controllers import cpg_kernel
from locoframe import sensor_kernels
q, loads = np.empty(3), np.ones((2, 4))
fb = cpg_kernel.new_feedback_state(np.array([0.1, 0.1]), 0.0, 0.0, 10.0)
s, B, par = np.ones((3, 2)), np.zeros((2, 2), complex), np.ones((4, 2))
args = cpg_kernel.CpgKernelArgs.build(np.zeros(3), np.array([2]), np.ones(1), np.zeros(1),
    np.array([0, 1]), [[(0, 0.0)], [(1, 0.0)]], fb, s, B, par, np.zeros(2))
cpg_kernel.cpg_step(0.1, 1e-3, True, q, loads, *args.arrays())
out = np.empty((2, 4))
sensor_kernels.foot_loads(np.array([0]), 1, np.zeros((1, 3)), np.ones(1), np.zeros((2, 3)),
    np.tile(np.eye(3), (2, 1, 1)), np.ones((2, 4, 2)), 1e-3, out)
for f in (cpg_kernel.cpg_step, sensor_kernels.foot_loads):
    print(f.stats.cache_hits and 'hit' or 'miss')
"""
    env = {"NUMBA_CACHE_DIR": str(tmp_path / "cache"), "PATH": "/usr/bin:/bin"}
    runs = [subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                           text=True, check=True).stdout.split() for _ in range(2)]
    assert runs == [["miss", "miss"], ["hit", "hit"]]
    assert len(list((tmp_path / "cache").rglob("*.nbi"))) >= 2
