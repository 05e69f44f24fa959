"""ContactWindow.changed (bisection) against its definition (a scan of the ±5-step window)."""

from __future__ import annotations

import numpy as np

from locoframe.analysis.sampler import CONTACT_WINDOW_STEPS, ContactWindow


def test_changed_is_the_window_scan() -> None:
    rng = np.random.default_rng(2)
    w = ContactWindow([3, 7])
    steps = np.sort(rng.choice(2000, 600, replace=False))
    sets = [frozenset(rng.choice([3, 7], rng.integers(0, 3), replace=False).tolist())
            for _ in steps]
    w._history = list(zip(steps.tolist(), sets, strict=True))
    for step in range(-10, 2010, 3):
        want = len({b for k, b in w._history if abs(k - step) <= CONTACT_WINDOW_STEPS}) > 1
        assert w.changed(step) == want
    assert any(w.changed(s) for s in range(0, 2000, 3))
    assert not all(w.changed(s) for s in range(-10, 2010, 3))
