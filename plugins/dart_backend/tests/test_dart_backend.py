"""DART-specific behaviour the conformance suite does not pin down."""

import math

import numpy as np
import pytest
from locoframe_dart import DartBackend, DartSettings
from pydantic import ValidationError

from locoframe.errors import LocoframeError
from locoframe.run import IDENTITY_QUAT, hold, place_standing
from locoframe.testing.conformance import hoap2, make_backend


@pytest.fixture(scope="module")
def robot():
    return hoap2()


@pytest.fixture(scope="module")
def backend(robot):
    b = make_backend("dart", robot)
    yield b
    b.close()


def test_snapshot_needs_prepare(backend, robot) -> None:
    place_standing(backend, robot)
    with pytest.raises(LocoframeError, match="no step"):
        backend.snapshot()
    backend.step()
    with pytest.raises(LocoframeError, match="prepare_snapshot"):
        backend.snapshot()
    backend.prepare_snapshot()
    backend.step()
    assert backend.snapshot() is backend.snapshot()  # cached until the next step
    backend.step()
    with pytest.raises(LocoframeError, match="prepare_snapshot"):
        backend.snapshot()


def test_link_pose_is_at_the_start_of_the_step(backend, robot) -> None:
    backend.reset(robot.standing_joints, np.array([0.0, 0.0, 1.0]), IDENTITY_QUAT)
    hold(backend, robot.standing_joints, 0.05)  # falling: the pose changes every step
    pos0, quat0 = backend.base_pose()
    backend.step()
    pos, rot = backend.link_pose(0)
    np.testing.assert_allclose(pos, pos0, atol=1e-15)
    assert not np.allclose(backend.base_pose()[0], pos0, atol=1e-9)
    _, x, y, _ = quat0
    assert rot[2, 2] == pytest.approx(1 - 2 * (x * x + y * y), abs=1e-12)


def test_position_limits_enforced_velocity_limits_not(backend, robot) -> None:
    """Position limits hold; the URDF velocity limit (5 rad/s) does not act as a constraint."""
    backend.reset(robot.standing_joints, np.array([0.0, 0.0, 2.0]), IDENTITY_QUAT)
    i = robot.role_index["l_elbow"]
    target = robot.standing_joints.copy()
    target[i] = robot.joint_lower[i] - 0.5
    backend.set_targets(target)
    q_min, qd_max = math.inf, 0.0
    for _ in range(200):
        backend.step()
        q, qd = backend.joint_state()
        q_min, qd_max = min(q_min, q[i]), max(qd_max, abs(qd[i]))
    assert q_min >= robot.joint_lower[i] - 1e-3
    assert qd_max > 5.0 * 1.5


def test_contact_parameters_follow_the_stepping_backend(robot) -> None:
    a = make_backend("dart", robot)
    b = DartBackend({"contact_cfm": 1e-4, "contact_erp": 0.2})
    b.load(robot)
    assert b.describe()["contact_constraint"] == {"erp": 0.2, "cfm": 1e-4, "allowance": 0.0}
    a.step()
    assert a.describe()["contact_constraint"] == {"erp": 0.01, "cfm": 5e-3, "allowance": 0.0}


def test_describe_changes_no_process_wide_state(robot) -> None:
    """DART's contact parameters are process-wide (``contact_constraint``): describing a
    backend reports its own without applying them; only stepping applies them."""
    from locoframe_dart.contact_constraint import _CONTACT

    a = make_backend("dart", robot)
    b = DartBackend({"contact_cfm": 1e-4, "contact_erp": 0.2})
    b.load(robot)  # b's parameters in effect
    before = _CONTACT.get()
    assert before == {"erp": 0.2, "cfm": 1e-4, "allowance": 0.0}
    described = a.describe()
    assert described["contact_constraint"] == {"erp": 0.01, "cfm": 5e-3, "allowance": 0.0}
    assert _CONTACT.get() == before and _CONTACT.active == (0.2, 1e-4, 0.0)
    assert a.describe() == described  # and describing twice gives the same
    a.step()  # stepping applies a's
    assert _CONTACT.get() == {"erp": 0.01, "cfm": 5e-3, "allowance": 0.0}


@pytest.mark.parametrize("bad", [{"collision_detector": "physx"}, {"lcp_solver": "lemke"},
                                 {"contact_cfm": 0.0}, {"friction": -1.0}, {"unknown": 1}])
def test_settings_are_validated(bad) -> None:
    with pytest.raises(ValidationError):
        DartSettings.model_validate(bad)
