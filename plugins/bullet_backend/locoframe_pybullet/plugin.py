"""Entry point: registers the PyBullet backend with locoframe.

Importing this module imports PyBullet; if that fails, locoframe records the plugin as broken and
names the package to install when the backend is asked for.
"""

from locoframe.hookspecs import hookimpl
from locoframe_pybullet.backend import PybulletBackend


@hookimpl
def locoframe_register_backends() -> list[type]:
    """The PyBullet backend class."""
    return [PybulletBackend]
