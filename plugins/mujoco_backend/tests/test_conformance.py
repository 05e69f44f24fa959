"""The shared backend conformance suite, run on MuJoCo."""

from locoframe.testing.conformance import BackendConformance


class TestMujocoConformance(BackendConformance):
    """MuJoCo passes every check with the shared tolerances."""

    backend_name = "mujoco"
