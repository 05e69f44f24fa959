"""Entry point: registers the DART backend with locoframe.

Importing this module imports dartpy; if that fails, locoframe records the plugin as broken and
names the package to install when the backend is asked for.
"""

from locoframe.hookspecs import hookimpl
from locoframe_dart.backend import DartBackend


@hookimpl
def locoframe_register_backends() -> list[type]:
    """The DART backend class."""
    return [DartBackend]
