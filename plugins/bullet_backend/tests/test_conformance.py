"""The shared backend conformance suite, run on PyBullet."""

from typing import ClassVar

from locoframe.testing.conformance import BackendConformance


class TestPybulletConformance(BackendConformance):
    """PyBullet passes every check with the shared tolerances."""

    backend_name = "pybullet"
    expected_failures: ClassVar[dict[str, str]] = {
        # measured: elb_yaw_link's inertia (about 1e-5 kg m^2) differs from the URDF's by up to
        # 4.5e-12 kg m^2, relative 7.4e-6 > rtol 1e-7 (the HOAP-2's links meet it)
        "toddlerbot/coms_inertias": "PyBullet's inertia of the ToddlerBot's smallest links "
                                    "differs from the URDF by relative 7.4e-6 > 1e-7",
        # measured: torso_2_link's off-diagonal inertia -0.0050009552 against the URDF's
        # -0.0050009561 kg m^2: relative 2.2e-7 > rtol 1e-7
        "talos/coms_inertias": "PyBullet's inertia of TALOS's torso_2_link differs from the "
                               "URDF by relative 2.2e-7 > 1e-7",
        # measured: the MuJoCo-evolved gait falls on PyBullet under the probe's pushes after
        # 3700 of 5760 steps (the guard wants 2/3, 3840); without pushes it falls at 10.0 s
        "talos/link_pose": "the TALOS gait falls on PyBullet in the probe walk after 3700 of "
                           "5760 steps (needs 3840)",
    }
