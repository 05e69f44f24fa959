"""Every way a plugin's hooks and classes can be broken, next to one that works (``fixture_ok``)."""

from __future__ import annotations

from pathlib import Path

from locoframe.hookspecs import hookimpl
from locoframe.perturbation import Perturbation

HERE = Path(__file__).resolve().parent
MISSING_ROBOT = HERE / "robots" / "missing" / "robot.toml"
INVALID_ROBOT = HERE / "robots" / "invalid" / "robot.toml"


class _Push(Perturbation):
    def reset(self, rng, backend, robot) -> None:
        pass

    def apply(self, t, backend) -> None:
        pass


class OkPush(_Push):
    name = "fixture_ok"


class NoName(_Push):
    pass


class NumberName(_Push):
    name = 42


class NotAPerturbation:
    name = "fixture_not_perturbation"


class AbstractPush(Perturbation):
    name = "fixture_abstract"  # implements neither reset nor apply


class TakesPush(_Push):
    name = "push"  # the built-in's name


class NotABackend:
    name = "fixture_backend"


@hookimpl
def locoframe_register_controllers() -> list[type]:
    raise RuntimeError("fixture hook fails")


@hookimpl
def locoframe_register_indicators():
    return OkPush  # not a list


@hookimpl
def locoframe_register_optimizers():
    pass  # forgot the return


@hookimpl
def locoframe_register_perturbations() -> list:
    return ["fixture_string", NoName, NumberName, NotAPerturbation, AbstractPush, TakesPush,
            OkPush]


@hookimpl
def locoframe_register_backends() -> list[type]:
    return [NotABackend]


@hookimpl
def locoframe_register_robots() -> list:
    return [MISSING_ROBOT, INVALID_ROBOT, 42]


@hookimpl
def locoframe_register_teleporters() -> list[type]:
    """A hook locoframe does not have."""
    return []
