"""Compiled kernels for the per-step sensor path (numba): the foot load sensors.

A load-feedback controller reads the eight foot sensors every physics step. In numpy the
inverse-distance model of :mod:`locoframe.analysis.load_sensors` is two dozen array operations
on a handful of contacts, each dominated by numpy's call overhead (about 100 µs a step on the
development machine, more than a MuJoCo step); compiled it is one call of a few µs
(docs/timing.md §3). :func:`~locoframe.analysis.load_sensors.sensor_loads` stays the reference
it is tested against (tests/test_sensors.py).

Kernels are compiled on first use and cached next to this file (``cache=True``).
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def foot_loads(body: np.ndarray, right: int, position: np.ndarray, fn: np.ndarray,
               origin: np.ndarray, rot: np.ndarray, sensors: np.ndarray, tol: float,
               out: np.ndarray) -> None:  # pragma: no cover - compiled
    """Corrected eq. 5.6 on the feet's contacts, into ``out`` (2, S) N (overwritten).

    Args:
        body: (k,) body index of each contact; ``right``: the right foot's (others: left).
        position: (k, 3) contact positions, world frame, m.
        fn: (k,) normal forces on the foot, N (negative ones count as 0).
        origin: (2, 3) per foot (left, right), the origin of the frame ``sensors`` are in.
        rot: (2, 3, 3) per foot, that frame's rotation (columns 0, 1: its x and y axes).
        sensors: (2, S, 2) sensor positions in that frame, m.
        tol: a contact closer than this to sensors loads only those, equally (m).
    """
    out[:, :] = 0.0
    dist = np.empty(sensors.shape[1])
    for i in range(body.shape[0]):
        s = 1 if body[i] == right else 0
        add_contact(out, s, position[i], fn[i], origin[s], rot[s], sensors, tol, dist)


@numba.njit(cache=True, nogil=True)
def add_contact(out: np.ndarray, s: int, p: np.ndarray, f: float, origin: np.ndarray,
                rot: np.ndarray, sensors: np.ndarray, tol: float, dist: np.ndarray
                ) -> None:  # pragma: no cover - compiled
    """One contact of foot ``s`` (at ``p`` (3,), normal force ``f``) added into ``out[s]``:
    :func:`foot_loads`'s step per contact, for the engines' one-call readings (the same
    operations, so the same bits). ``origin`` (3,), ``rot`` (3, 3): the foot's sensor frame;
    ``dist`` (S,): scratch."""
    if not f > 0.0:
        return
    n_sensors = sensors.shape[1]
    dx = p[0] - origin[0]
    dy = p[1] - origin[1]
    dz = p[2] - origin[2]
    x = dx * rot[0, 0] + dy * rot[1, 0] + dz * rot[2, 0]
    y = dx * rot[0, 1] + dy * rot[1, 1] + dz * rot[2, 1]
    at = 0
    for j in range(n_sensors):
        ex = sensors[s, j, 0] - x
        ey = sensors[s, j, 1] - y
        dist[j] = math.sqrt(ex * ex + ey * ey)
        if dist[j] <= tol:
            at += 1
    if at:  # at one or more sensors: those only, equally
        for j in range(n_sensors):
            if dist[j] <= tol:
                out[s, j] += f / at
        return
    total = 0.0
    for j in range(n_sensors):
        dist[j] = 1.0 / dist[j]
        total += dist[j]
    share = f / total
    for j in range(n_sensors):
        out[s, j] += dist[j] * share
