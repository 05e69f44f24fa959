"""The ``locoframe`` command line: a dispatcher over the registered commands.

Each command is a class of the plugin kind ``commands`` (:mod:`locoframe.commands`, one module
each; a plugin may add one): its config model gives its options, so every command takes
``--config FILE.toml`` (keys as the long option names, with ``-`` written ``_``, plus the
command's tables such as ``[backend_settings]``); flags override the file. ``--json`` prints
one JSON object on stdout and nothing else there. Bad input exits with status 2 and one
message naming the file, the field, the value and what was allowed.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import warnings
from collections.abc import Iterator
from typing import Any, NoReturn, TextIO

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import (
    CommandConfig,
    VideoOptions,
    add_options,
    options,
    read_config,
)
from locoframe.errors import ConfigError, LocoframeError, LocoframeWarning
from locoframe.json_safe import json_safe
from locoframe.plugin_guard import describe, run_plugin_code
from locoframe.quiet import flush_c_stdio

#: The commands of ``locoframe --help``, grouped (a plugin's command joins its ``group``).
COMMAND_GROUPS = {
    "run": ("stand", "walk", "check", "compare", "search", "stability", "transfer"),
    "analyse": ("report", "pick", "render", "cpg-plot"),
    "robots": ("robot",),
    "plugins": ("plugins",),
}

#: The help line of a command with sub-commands (``robot init`` ...).
PARENT_HELP = {"robot": "bring in a robot: init (draft a package), check, gait"}


class _Parser(argparse.ArgumentParser):
    """Bad arguments are one line (a :class:`ConfigError`: exit status 2), not a usage dump."""

    def error(self, message: str) -> NoReturn:
        raise ConfigError(f"{message} (see '{self.prog} --help')")


def commands() -> dict[str, type[Command]]:
    """The registered commands by name (built-ins and plugins')."""
    from locoframe.registry import get_registry

    return get_registry().classes("commands")


def _parser(registered: dict[str, type[Command]] | None = None) -> argparse.ArgumentParser:
    """The parser of every command in ``registered`` (default: :func:`commands`)."""
    registered = commands() if registered is None else registered
    made = {name: _options_of(name, cls) for name, cls in registered.items()}
    registered = {name: cls for name, cls in registered.items() if made[name] is not None}
    p = _Parser(prog="locoframe", usage="locoframe [-h] COMMAND ...",
                description="Biped locomotion experiments (the thesis' sine and CPG gaits, "
                "stability under pushes) on MuJoCo, PyBullet and DART.",
                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND", prog="locoframe",
                           help=argparse.SUPPRESS)
    nested: dict[str, Any] = {}
    for name, cls in registered.items():
        head, _, leaf = name.partition(" ")
        where = sub
        if leaf:
            if head not in nested:
                words = [n.partition(" ")[2] for n in registered
                         if n.startswith(head + " ")]
                parent = sub.add_parser(head, help=PARENT_HELP.get(head, ", ".join(words)))
                nested[head] = parent.add_subparsers(dest=f"{head}_command", required=True)
            where = nested[head]
        cmd = where.add_parser(leaf or name, help=cls.help, parents=[made[name]])
        cmd.set_defaults(command_class=cls)
    p.epilog = _command_groups(sub, registered)
    return p


def _options_of(name: str, cls: type[Command]) -> argparse.ArgumentParser | None:
    """The options of command ``name``, or ``None`` (with a warning) when its ``Config``
    cannot make them: a broken plugin's command is left out, the others keep working."""
    opts = argparse.ArgumentParser(add_help=False)
    opts.add_argument("--config", help="TOML file with the same keys as the options")

    def build() -> None:
        if not (isinstance(cls.Config, type) and issubclass(cls.Config, CommandConfig)):
            raise TypeError(f"its Config is {cls.Config!r}, not a CommandConfig subclass")
        add_options(opts, cls.Config)

    _, exc = run_plugin_code(build)
    if exc is not None:
        warnings.warn(f"command {name!r} ({cls.__module__}.{cls.__qualname__}) is left out: "
                      f"its options cannot be made: {describe(exc)}", LocoframeWarning,
                      stacklevel=2)
        return None
    return opts


def _command_groups(sub: argparse._SubParsersAction, registered: dict[str, type[Command]]
                    ) -> str:
    """The grouped command list, one line each (``locoframe COMMAND --help`` for its options)."""
    helps = {a.dest: a.help for a in sub._choices_actions}
    groups = {group: list(names) for group, names in COMMAND_GROUPS.items()}
    listed = {n for names in groups.values() for n in names}
    for name, cls in registered.items():
        head = name.partition(" ")[0]
        if head not in listed:
            groups.setdefault(cls.group, []).append(head)
            listed.add(head)
    lines = ["commands (locoframe COMMAND --help for its options):"]
    for group, names in groups.items():
        lines.append(f"  {group}:")
        lines += [f"    {n:<11} {' '.join(str(helps[n]).split())}" for n in names if n in helps]
    return "\n".join(lines)


def run(argv: list[str] | None = None) -> int:
    """Parse ``argv``, run the command, print its result; returns the exit status."""
    args = _parser().parse_args(argv)
    model = args.command_class.Config
    cfg = read_config(model, {k: getattr(args, k) for k in options(model)}, args.config)
    args.argv = list(sys.argv[1:] if argv is None else argv)  # for provenance records
    if isinstance(cfg, VideoOptions) and cfg.renders():  # before an engine is imported
        # (docs/engines.md §2); a run without a video imports no renderer
        cfg.check_renderer()
    elif isinstance(cfg, VideoOptions):
        cfg.check_renderer_name()
    args.command_class().check(cfg)  # before anything is simulated
    if not cfg.json_output:
        return _run(args, cfg, None)
    with _stdout_reserved_for_json() as out:
        return _run(args, cfg, out)


def _run(args: argparse.Namespace, cfg: CommandConfig, json_out: TextIO | None) -> int:
    """Run the command of ``args``; its text, or its JSON object on ``json_out``."""
    command = args.command_class()
    result = command.run(cfg, Invocation(args.argv, cfg._file))
    if json_out is None:
        command.show(cfg, result)
    else:
        json_out.write(json.dumps(json_safe(result)) + "\n")
    return command.exit_status(result)


@contextlib.contextmanager
def _stdout_reserved_for_json() -> Iterator[TextIO]:
    """Send everything else written to stdout (engines' C code included) to stderr; yield a
    stream on the real stdout for the one JSON object."""
    sys.stdout.flush()
    real = os.dup(1)
    os.dup2(2, 1)
    out = os.fdopen(real, "w")
    try:
        yield out
    finally:
        sys.stdout.flush()
        flush_c_stdio()  # engines' buffered C output goes to stderr too
        out.flush()
        os.dup2(real, 1)
        out.close()


def _show_warning(message: Warning | str, category: type[Warning], *args: Any,
                  **kwargs: Any) -> None:
    """A :class:`LocoframeWarning` as one ``locoframe: warning:`` line; others as Python
    shows them."""
    if issubclass(category, LocoframeWarning):
        print(f"locoframe: warning: {' '.join(str(message).splitlines())}", file=sys.stderr)
    else:
        _python_showwarning(message, category, *args, **kwargs)


_python_showwarning = warnings.showwarning


def main(argv: list[str] | None = None) -> None:
    """Console entry point: errors the user can fix exit with status 2 and no traceback;
    SIGINT and SIGTERM stop the command with one line and 130 or 143 (docs/execution.md §5)."""
    from locoframe.execution.interrupt import Interrupted, handling_signals

    with warnings.catch_warnings():
        warnings.showwarning = _show_warning
        try:
            with handling_signals():
                status = run(argv)
        except Interrupted as exc:
            print(f"locoframe: {exc.message()}", file=sys.stderr)
            status = exc.exit_status
        except LocoframeError as exc:
            print(f"locoframe: error: {' '.join(str(exc).splitlines())}", file=sys.stderr)
            status = 2
    sys.exit(status)
