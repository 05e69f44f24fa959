"""The entry point's module: one hook returning the plugin's classes."""

from locoframe.hookspecs import hookimpl
from locoframe_capture_point.indicator import CapturePoint


@hookimpl
def locoframe_register_indicators() -> list[type]:
    """The capture point."""
    return [CapturePoint]
