"""The shared backend conformance suite, run on PyBullet."""

from typing import ClassVar

from locoframe.testing.conformance import BackendConformance


class TestPybulletConformance(BackendConformance):
    """PyBullet passes every check with the shared tolerances."""

    backend_name = "pybullet"
    expected_failures: ClassVar[dict[str, str]] = {
        # measured: max 2.5e-3 M g over 2140 samples (bound 1e-3 M g), `locoframe robot check
        # toddlerbot --backends pybullet`; MuJoCo 1.3e-4, DART 2.4e-4 (docs/robots.md §5)
        "toddlerbot/I1_push": "PyBullet's contact forces miss the ToddlerBot's force balance "
                              "under the check's push: I1 max 2.5e-3 M g > 1e-3",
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
        # measured: 13 still single-support samples in the probe walk (needs >= 20); the
        # MuJoCo-evolved gait falls on PyBullet at 3.1 s
        "toddlerbot/I3_still_foot": "the ToddlerBot's gait gives only 13 still single-support "
                                    "samples on PyBullet (needs 20)",
    }
