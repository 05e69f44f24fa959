"""Entry point: registers the MuJoCo backend with locoframe.

Importing this module imports MuJoCo; if that fails, locoframe records the plugin as broken and
names the package to install when the backend is asked for.
"""

from locoframe.hookspecs import hookimpl
from locoframe_mujoco.backend import MujocoBackend


@hookimpl
def locoframe_register_backends() -> list[type]:
    """The MuJoCo backend class."""
    return [MujocoBackend]
