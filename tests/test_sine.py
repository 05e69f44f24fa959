"""The sine controller against eq. 2.2 and the thesis' symmetry rules (Table 2.1)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from locoframe.controllers.sine import SineController
from locoframe.controllers.sine_gait import SEARCH_KEYS, SineGait, load_gait
from locoframe.registry import get_registry

GAIT = SineGait(frequency_hz=0.75, startup_s=0.4, hip_roll={"amplitude": 0.1},
                hip_pitch={"amplitude": 0.3, "phase": 0.5},
                knee={"amplitude": 0.2, "phase": -1.0, "offset": 0.3},
                ankle_pitch={"amplitude": 0.1, "phase": 2.0, "offset": -0.2})


@pytest.fixture
def ctrl(hoap2):
    c = SineController({"gait": GAIT})
    c.reset(hoap2, np.random.default_rng(0), dt=0.001, q0=hoap2.standing_roles)
    return c


def test_periodic_part_is_eq_2_2(ctrl, hoap2) -> None:
    w = 2 * math.pi * 0.75
    for t in (0.4, 1.0, 3.3):
        q = ctrl.targets(t)
        tt = t - 0.4
        knee = 0.2 * math.sin(w * tt - 1.0) + 0.3
        assert q[hoap2.role_index["l_knee"]] == pytest.approx(knee, abs=1e-12)
        assert q[hoap2.role_index["r_knee"]] == pytest.approx(
            0.2 * math.sin(w * tt - 1.0 + math.pi) + 0.3, abs=1e-12)
        assert q[hoap2.role_index["torso_pitch"]] == pytest.approx(math.radians(20))


def test_mirror_symmetry_half_a_cycle_later(ctrl, hoap2) -> None:
    """Right leg(t + T/2) = mirror(left leg(t)): pitch equal, roll negated... and roll equal
    in the role convention because both hip-roll axes point along +x."""
    half = 1 / 0.75 / 2
    idx = hoap2.role_index
    for t in np.linspace(1.0, 3.0, 7):
        a, b = ctrl.targets(t), ctrl.targets(t + half)
        for j in ("hip_pitch", "knee", "ankle_pitch"):
            assert b[idx[f"r_{j}"]] == pytest.approx(a[idx[f"l_{j}"]], abs=1e-12)
        assert a[idx["r_hip_roll"]] == pytest.approx(a[idx["l_hip_roll"]], abs=1e-12)
        # lateral ankle follows the lateral hip with the opposite sign (sole stays level)
        assert a[idx["l_ankle_roll"]] == pytest.approx(-a[idx["l_hip_roll"]], abs=1e-12)


def test_left_stance_first_and_phase(ctrl, hoap2) -> None:
    """At the end of start-up the hip roll is at its minimum: body over the left foot, s = 0.25."""
    q = ctrl.targets(0.4)
    assert q[hoap2.role_index["l_hip_roll"]] == pytest.approx(-0.1)
    ctrl.step(0.4, None)
    assert ctrl.phase() == pytest.approx(0.25)
    ctrl.step(0.4 + 1 / 0.75 / 2, None)
    assert ctrl.phase() == pytest.approx(0.75)


def test_startup_ramp_is_linear(ctrl, hoap2) -> None:
    start, end = ctrl.targets(0.0), ctrl.targets(0.4)
    np.testing.assert_allclose(start, hoap2.standing_roles)
    np.testing.assert_allclose(ctrl.targets(0.1), start + 0.25 * (end - start), atol=1e-12)


def test_vector_round_trip_full_precision() -> None:
    x = GAIT.to_vector()
    assert len(x) == len(SEARCH_KEYS)
    again = SineGait.from_vector(x, frequency_hz=0.75)
    assert again.to_vector() == x


@pytest.mark.parametrize("bad", [
    {"knee": {"amplitude": 2.0, "phase": 0, "offset": 0.1}},
    {"hip_pitch": {"amplitude": 0.1, "phase": 2.0}},
    {"hip_roll": {"amplitude": 0.1, "phase": 0.3}},
    {"startup_s": 5.0},
])
def test_out_of_range_gait_rejected(bad) -> None:
    with pytest.raises(ValidationError):
        SineGait(**{**GAIT.model_dump(), **bad})


def test_shipped_gaits_load(hoap2) -> None:
    for name in hoap2.gait_names():
        gait = load_gait(hoap2.gaits_dir / f"{name}.toml")
        assert gait.frequency_hz > 0
    assert hoap2.spec.default_gait in hoap2.gait_names()


def test_sine_is_registered() -> None:
    assert get_registry().get("controllers", "sine") is SineController


def test_without_ankle_roll_the_other_roles_move_as_with_it(hoap2, tmp_path) -> None:
    """A robot without ankle roll roles (the HOAP-2 with its ankle rolls fixed): the sine gait
    drives every role it has exactly as on the full robot, and nothing else."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parent))
    from test_check_scaling import no_ankle_roll_robot

    from locoframe.robot import load_robot

    noroll = load_robot(no_ankle_roll_robot(tmp_path))
    assert "l_ankle_roll" not in noroll.role_index and "l_hip_roll" in noroll.role_index
    full, part = SineController({"gait": GAIT}), SineController({"gait": GAIT})
    full.reset(hoap2, np.random.default_rng(0), dt=0.001, q0=hoap2.standing_roles)
    part.reset(noroll, np.random.default_rng(0), dt=0.001, q0=noroll.standing_roles)
    for t in (0.1, 0.4, 1.0, 3.3):
        a, b = full.targets(t), part.targets(t)
        assert b.shape == (len(noroll.roles),)
        for role, i in noroll.role_index.items():
            assert b[i] == pytest.approx(a[hoap2.role_index[role]], abs=1e-12), role
