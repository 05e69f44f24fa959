"""Example locoframe plugin: the capture point indicator."""

from locoframe_capture_point.indicator import CapturePoint

__all__ = ["CapturePoint"]
