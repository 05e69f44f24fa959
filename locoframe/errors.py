"""Exceptions. Every error locoframe raises on purpose derives from :class:`LocoframeError`.

The command line turns a :class:`LocoframeError` into one readable message and exit status 2;
anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class LocoframeError(Exception):
    """Root of all locoframe errors."""


class ConfigError(LocoframeError):
    """Bad user input: a file, a field, a value. The message names all three and what is allowed."""

    def __init__(self, message: str, *, file: str | None = None, field: str | None = None):
        self.file = file
        self.field = field
        self.reason = message  # the message without the file and field
        where = ", ".join(p for p in (file and f"file {file}", field and f"field {field!r}") if p)
        super().__init__(f"{where}: {message}" if where else message)


class UnknownNameError(ConfigError):
    """A plugin, robot or gait name that is not registered."""

    def __init__(self, kind: str, name: str, known: Iterable[str], *, hint: str = ""):
        known = sorted(known)
        close = difflib.get_close_matches(name, known, n=1)
        msg = f"unknown {kind} {name!r}; known: {', '.join(known) or '(none)'}"
        if close:
            msg += f". Did you mean {close[0]!r}?"
        if hint:
            msg += f" {hint}"
        self.name = name
        self.known = known
        super().__init__(msg)


class BrokenPluginError(LocoframeError):
    """A plugin name that cannot be used: its import, hook, class or robot spec is broken, or the
    name is taken (``locoframe plugins`` lists it under "broken" with the same reason)."""

    def __init__(self, name: str, kind: str, reason: str):
        self.name = name
        self.kind = kind
        self.reason = reason
        super().__init__(f"plugin {name!r} is broken: {reason}")


class DuplicateNameError(BrokenPluginError):
    """A name registered by two classes (robots: two spec files); see :mod:`locoframe.registry`
    for which one, if any, is used."""


class EngineNotInstalledError(LocoframeError):
    """A backend whose physics engine (or plugin distribution) is missing."""


class ModelLoadError(LocoframeError):
    """An engine could not load a robot model; carries the file and the engine's reason."""


class SimulationDivergedError(LocoframeError):
    """The engine produced a non-finite state; the run is reported as failed."""


class LocoframeWarning(UserWarning):
    """Something the user should know that does not stop the command (a stored file redone,
    a resume across versions); the command line prints it as one ``locoframe: warning:``
    line."""
