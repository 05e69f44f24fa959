"""The command interface: a plugin kind (``locoframe_register_commands``), like backends.

A command is a class with a ``name`` (``"walk"``; two words for a sub-command:
``"robot init"``), a one-line ``help``, its ``group`` in ``locoframe --help``, its options as a
config model (``Config``, :mod:`locoframe.commands.options`) and four steps the command line
(:mod:`locoframe.cli`) calls in order: :meth:`Command.check` before anything is simulated,
:meth:`Command.run` for the result (the ``--json`` object), :meth:`Command.show` for the
human-readable text, and :meth:`Command.exit_status`. docs/architecture.md, "a command".
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

from locoframe.commands.options import CommandConfig


@dataclass(frozen=True)
class Invocation:
    """How the command was called: its arguments (for provenance records) and ``--config``."""

    argv: list[str]
    config: str | None = None

    def command_line(self) -> str:
        """``locoframe ARGS...``."""
        return "locoframe " + " ".join(self.argv)

    def provenance(self) -> dict[str, Any]:
        """The command line and ``--config`` file, for a results folder's manifest."""
        from locoframe.execution.resume import invocation

        return invocation(self.argv, self.config)


class Command:
    """One ``locoframe`` command. Subclasses set the class attributes and :meth:`run`."""

    #: The command's name on the command line (two words: a sub-command).
    name: ClassVar[str] = ""
    #: One line for ``locoframe --help``.
    help: ClassVar[str] = ""
    #: Its group in ``locoframe --help`` (run, analyse, robots, plugins, or a new one).
    group: ClassVar[str] = "run"
    #: Its options and ``--config`` keys.
    Config: ClassVar[type[CommandConfig]] = CommandConfig

    def check(self, cfg: Any) -> None:
        """Load and check what the command will use before anything runs (a
        :class:`~locoframe.errors.ConfigError` is the one-line error)."""
        from locoframe.preflight import check_options

        check_options(cfg)

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        """Do the work; the result is the ``--json`` object."""
        raise NotImplementedError

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        """Print ``result`` for a person (a key/value table unless the command says more)."""
        from locoframe.output import print_table

        print_table(self.name, result)

    def exit_status(self, result: dict[str, Any]) -> int:
        """0, or 1 when the result says the run failed."""
        return 0
