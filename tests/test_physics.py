"""CoP, ZMP, CMP and FRI against closed forms on hand-built snapshots (docs/physics.md §1, §2)."""

from __future__ import annotations

import numpy as np
import pytest

from locoframe.backend import GRAVITY, Bodies, Contacts, ExternalForces, Snapshot
from locoframe.physics import cmp_from_moment, cmp_point, cop, fri, residuals, zmp


def snapshot(mass, com, lin_acc=None, contacts=None, external=None, ang_vel=None,
             ang_acc=None, inertia=None) -> Snapshot:
    mass = np.asarray(mass, float)
    n = mass.size
    z = np.zeros((n, 3))
    bodies = Bodies(mass=mass, com=np.asarray(com, float), lin_vel=z.copy(),
                    ang_vel=z.copy() if ang_vel is None else np.asarray(ang_vel, float),
                    inertia=np.zeros((n, 3, 3)) if inertia is None else np.asarray(inertia),
                    lin_acc=z.copy() if lin_acc is None else np.asarray(lin_acc, float),
                    ang_acc=z.copy() if ang_acc is None else np.asarray(ang_acc, float))
    return Snapshot(time=0.0, dt=0.001, q=np.zeros(0), qd=np.zeros(0), tau=np.zeros(0),
                    base_pos=np.zeros(3), base_quat=np.array([1.0, 0, 0, 0]),
                    base_lin_vel=np.zeros(3), base_ang_vel=np.zeros(3),
                    body_names=tuple(f"b{i}" for i in range(n)), bodies=bodies,
                    contacts=contacts or Contacts.empty(),
                    external=external or ExternalForces.empty())


def two_point_contacts(p1, p2, f1, f2) -> Contacts:
    return Contacts(np.array([0, 0]), np.array([p1, p2], float),
                    np.array([[0, 0, 1.0], [0, 0, 1.0]]), np.array([f1, f2], float))


def test_cop_is_the_load_weighted_point() -> None:
    c = two_point_contacts([0, 0, 0], [0.1, 0.2, 0], [0, 0, 30.0], [0, 0, 10.0])
    np.testing.assert_allclose(cop(snapshot([4.0], [[0, 0, 0.3]], contacts=c)), [0.025, 0.05])


def test_cop_wrench_form_handles_points_below_ground() -> None:
    """Contact points 1 mm below z = 0 with a tangential force: CoP on z = 0 is shifted."""
    c = Contacts(np.array([0]), np.array([[0.0, 0, -0.001]]), np.array([[0, 0, 1.0]]),
                 np.array([[2.0, 0, 20.0]]))
    p = cop(snapshot([2.0], [[0, 0, 0.3]], contacts=c))
    assert p[0] == pytest.approx(2.0 * 0.001 / 20.0)  # the force line met at z = 0


def test_zmp_cart_table() -> None:
    """One point mass at height h accelerating forward: ZMP_x = x − h a_x / g."""
    h, ax = 0.3, 1.5
    s = snapshot([5.0], [[0.02, -0.01, h]], lin_acc=[[ax, 0.0, 0.0]])
    np.testing.assert_allclose(zmp(s), [0.02 - h * ax / GRAVITY, -0.01])


def test_zmp_includes_hdot() -> None:
    """A spinning-up body at the origin: ZMP_x = −Ḣ_y / (M g)."""
    inertia = np.diag([0.01, 0.02, 0.03])[None]
    s = snapshot([2.0], [[0, 0, 0.3]], ang_acc=[[0, 5.0, 0]], inertia=inertia)
    np.testing.assert_allclose(zmp(s), [-0.02 * 5.0 / (2.0 * GRAVITY), 0.0], atol=1e-15)


def static_push():
    """4 kg at rest, pushed with F_x = 3 N at height 0.25 m: contacts balance it exactly."""
    m, g_x, h, f = 4.0, 0.01, 0.25, 3.0
    p_x = g_x + h * f / (m * GRAVITY)  # moment balance about the CoP
    c = Contacts(np.array([0]), np.array([[p_x, 0, 0.0]]), np.array([[0, 0, 1.0]]),
                 np.array([[-f, 0, m * GRAVITY]]))
    e = ExternalForces(np.array([0]), np.array([[g_x, 0, h]]), np.array([[f, 0, 0.0]]))
    return snapshot([m], [[g_x, 0, 0.4]], contacts=c, external=e), p_x


def test_zmp_with_push_terms_equals_static_cop() -> None:
    s, p_x = static_push()
    np.testing.assert_allclose(zmp(s), [p_x, 0.0], atol=1e-15)
    np.testing.assert_allclose(cop(s), [p_x, 0.0], atol=1e-15)
    assert abs(zmp(s, with_push=False)[0] - p_x) > 0.01  # ignoring the push must show


def test_cmp_static_push_closed_form() -> None:
    """I4: CMP = G_xy + F_e,xy / (M g − F_ez) · G_z."""
    s, _ = static_push()
    want = 0.01 + 3.0 / (4.0 * GRAVITY) * 0.4
    assert cmp_point(s)[0] == pytest.approx(want)
    assert cmp_from_moment(s)[0] == pytest.approx(want)


def test_residuals_vanish_for_consistent_data() -> None:
    s, _ = static_push()
    r = residuals(s)
    assert r.force_balance < 1e-15 and r.cop_zmp < 1e-15 and r.cmp_identity < 1e-15


def test_fri_equals_cop_when_the_stance_foot_is_still() -> None:
    """I3: two bodies (foot still, upper body accelerating); contacts from the dynamics."""
    mass = np.array([0.5, 3.0])
    com = np.array([[0.0, 0, 0.02], [0.03, 0.01, 0.3]])
    acc = np.array([[0, 0, 0], [0.8, -0.4, 0.2]])
    s0 = snapshot(mass, com, lin_acc=acc)
    p = zmp(s0)
    fz = (mass * (acc[:, 2] + GRAVITY)).sum()
    fxy = (mass[:, None] * acc[:, :2]).sum(0)
    c = Contacts(np.array([0]), np.array([[p[0], p[1], 0.0]]), np.array([[0, 0, 1.0]]),
                 np.array([[fxy[0], fxy[1], fz]]))
    s = snapshot(mass, com, lin_acc=acc, contacts=c)
    np.testing.assert_allclose(fri(s, 0), cop(s), atol=1e-12)
