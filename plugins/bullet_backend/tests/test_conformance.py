"""The shared backend conformance suite, run on PyBullet."""

from locoframe.testing.conformance import BackendConformance


class TestPybulletConformance(BackendConformance):
    """PyBullet passes every check with the shared tolerances."""

    backend_name = "pybullet"
