"""The shared backend conformance suite, run on MuJoCo."""

from typing import ClassVar

from locoframe.testing.conformance import BackendConformance


class TestMujocoConformance(BackendConformance):
    """MuJoCo passes every check with the shared tolerances but one of the world's."""

    backend_name = "mujoco"
    expected_failures: ClassVar[dict[str, str]] = {
        # measured: on tan θ = 0.6 μ (μ = 0.05) the standing HOAP-2 creeps down at a steady
        # 6.4 mm/s (7.2 mm in the check's 1 s, 20 mm in 3 s); at 0.3 μ it holds (rocking
        # ±0.4 mm). MuJoCo's soft friction lets contacts slip at a rate that grows with the
        # tangential load (docs/engines.md §2)
        "incline_sticks": "MuJoCo's soft contacts creep 7.2 mm in 1 s down an incline of "
                          "tan θ = 0.6 μ (max 5 mm)",
    }
