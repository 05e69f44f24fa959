"""DART backend for locoframe (distribution ``locoframe-dart``, backend name ``dart``)."""

from locoframe_dart.backend import DartBackend, DartSettings

__all__ = ["DartBackend", "DartSettings"]
