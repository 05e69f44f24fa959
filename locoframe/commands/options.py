"""Command options declared once, as pydantic fields, and the argparse options made from them.

A command's config model (a :class:`CommandConfig`) is the schema of its ``--config`` files and
of its command-line options: each field is one option ``--<name with - for _>`` (an alias is the
name), its ``Field(description=...)`` is the option's help and its default the default shown
there. How a flag's text becomes a value follows the field's type (``float``, ``int``, ``str``,
a ``Literal`` of choices, ``list[str]`` as a comma-separated list, ``bool`` as a flag); a field
whose text needs its own parser says so with a :class:`Cli` in its ``Annotated`` metadata, which
also marks positional arguments and file-only tables. Shared option groups are mixin models
(:class:`EngineOptions`, :class:`ExecutorOptions`, ...). docs/architecture.md, "a command".
"""

from __future__ import annotations

import argparse
import types
import typing
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, create_model
from pydantic.fields import FieldInfo

from locoframe.config import load_toml, validate
from locoframe.errors import ConfigError
from locoframe.preflight import CONTROLLER_OPTIONS, MAX_RUN_S
from locoframe.render.config import VideoSize

if TYPE_CHECKING:
    from locoframe.render.video import RenderOptions


@dataclass(frozen=True)
class Cli:
    """How a field appears on the command line, where its type does not say it all.

    ``parse``: text to value (an :class:`argparse.ArgumentTypeError` is the one-line error);
    ``positional``: an argument without ``--``; ``file_only``: a key of ``--config`` files
    only, not an option (a table such as ``backend_settings``; :func:`in_files_only`);
    ``repeat``: the option may be given several times (a list);
    ``default_text``: the default as shown in the help; ``metavar``: argparse's.
    """

    parse: Callable[[str], Any] | None = None
    positional: bool = False
    file_only: bool = False
    repeat: bool = False
    default_text: str | None = None
    metavar: str | None = None


def names(text: str) -> list[str]:
    """A comma-separated list of names (empty items dropped)."""
    return [t.strip() for t in text.split(",") if t.strip()]


def pair(text: str) -> tuple[float, float]:
    """``"a,b"``: two numbers."""
    try:
        a, b = (float(t) for t in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected two numbers 'a,b', got {text!r}") from None
    return a, b


class CommandConfig(BaseModel):
    """What every command takes: ``--json``. A key a command does not use is an error listing
    the ones it does; every number must be finite."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    json_output: bool = Field(False, alias="json", description="print one JSON object")
    _file: str | None = PrivateAttr(None)
    _file_keys: frozenset[str] = PrivateAttr(frozenset())
    #: What the command's ``check`` resolved for its ``run`` (a :class:`~locoframe.spec.RunSpec`
    #: for a sweep): the preflight builds the spec, the run uses it as it is.
    _spec: Any = PrivateAttr(None)

    def file_of(self, key: str) -> str | None:
        """The ``--config`` file if the top-level ``key`` was read from it (not a flag)."""
        return self._file if key in self._file_keys else None


#: ``--robot``: a registered robot or a ``robot.toml``.
ROBOT_HELP = "robot name or path to a robot.toml"
#: ``--gait``: a gait of the robot or a gait ``.toml``.
GAIT_HELP = "gait name or .toml path (default: the robot's)"
WORKERS_HELP = "processes (default: one per core)"


class RobotOption(BaseModel):
    """``--robot``."""

    robot: str = Field("hoap2", description=ROBOT_HELP)


class EngineOptions(RobotOption):
    """``--backend``, ``--robot`` and the engine's settings (``[backend_settings]``)."""

    backend: str = Field("mujoco", description="physics engine")
    backend_settings: Annotated[dict[str, Any], Cli(file_only=True)] = Field(
        default_factory=dict, description="the engine's settings (docs/engines.md)")


class SeedOption(BaseModel):
    """``--seed``."""

    seed: int = Field(0, ge=0, description="random seed")


class WorkersOption(BaseModel):
    """``--workers``."""

    workers: int | None = Field(None, ge=1, description=WORKERS_HELP)


class ExecutorOptions(WorkersOption):
    """``--workers``, ``--executor``, ``--address`` (docs/execution.md §1)."""

    executor: str = Field("processes", description="serial, processes or ray")
    address: str | None = Field(None, description="Ray cluster address, e.g. auto (ray "
                                                  "executor)")


class ControlledOptions(EngineOptions, SeedOption):
    """A controller walking a gait, sampled by indicators."""

    controller: str = Field("sine", description="controller name")
    gait: str | None = Field(None, description=GAIT_HELP)
    controller_params: Annotated[dict[str, Any], Cli(file_only=True)] = Field(
        default_factory=dict, description="the controller's parameters")
    indicators: list[str] | None = Field(None, description="comma-separated (default: all)")
    sample_after: float = Field(5.0, ge=0, le=MAX_RUN_S, description="start sampling at, s")

    def controller_parameters(self) -> dict[str, Any]:
        """``controller_params`` with the options that set a parameter (walk: ``--form``
        etc., :data:`~locoframe.preflight.CONTROLLER_OPTIONS`) over it."""
        params = dict(self.controller_params)
        for key in CONTROLLER_OPTIONS:
            if getattr(self, key, None) is not None:
                params[key] = getattr(self, key)
        return params


class VideoOptions(BaseModel):
    """``--video-size`` and ``--renderer`` (docs/usage.md, videos)."""

    video_size: Annotated[VideoSize, Cli(default_text="320x240", metavar="WxH")] = Field(
        (320, 240), description="video pane size, pixels")
    renderer: str = Field(
        "tiny", description="a registered renderer (locoframe plugins): tiny (PyBullet's "
        "TinyRenderer, no GPU) or mujoco (MuJoCo's own renderer, needs EGL)")

    def renders(self) -> bool:
        """Whether this invocation renders a video (then :meth:`check_renderer` runs first)."""
        return True

    def check_renderer(self) -> None:
        """The renderer's environment set (before its engine is imported), and the renderer
        looked up: one that is not installed is an error before anything runs (exit 2)."""
        import os

        from locoframe.registry import get_registry
        from locoframe.render.video import RENDERER_ENVIRONMENT

        for key, value in RENDERER_ENVIRONMENT.get(self.renderer, {}).items():
            os.environ.setdefault(key, value)
        get_registry().get("renderers", self.renderer)

    def check_renderer_name(self) -> None:
        """The renderer's name among the ``renderers.<name>`` entry points, importing nothing
        (a run without a video: a misspelt ``--renderer`` is still an error, exit 2)."""
        import importlib.metadata as md

        from locoframe.errors import UnknownNameError

        known = {ep.name.split(".", 1)[1] for ep in md.entry_points(group="locoframe")
                 if ep.name.startswith("renderers.")}
        if self.renderer not in known:
            raise UnknownNameError("renderer", self.renderer, known)

    def render_options(self) -> RenderOptions:
        """The video's :class:`~locoframe.render.video.RenderOptions`."""
        from locoframe.render.video import RenderOptions

        return RenderOptions(width=self.video_size[0], height=self.video_size[1],
                             renderer=self.renderer)


def in_files_only(model: type[BaseModel]) -> type[BaseModel]:
    """A mixin with the fields of ``model``, each a ``--config`` key only (no option)."""
    fields: dict[str, Any] = {name: (Annotated[info.annotation, Cli(file_only=True)], info)
                              for name, info in model.model_fields.items()}
    return create_model(f"{model.__name__}InFiles", **fields)


def cli_of(info: FieldInfo) -> Cli:
    """The field's :class:`Cli` (an empty one if it has none)."""
    return next((m for m in info.metadata if isinstance(m, Cli)), Cli())


def options(model: type[BaseModel]) -> dict[str, FieldInfo]:
    """The model's command-line options: key (alias or name) -> field; file-only tables left
    out."""
    return {info.alias or name: info for name, info in model.model_fields.items()
            if not cli_of(info).file_only}


def _bare(annotation: Any) -> Any:
    """``X`` of ``X | None`` and ``Annotated[X, ...]``."""
    while True:
        origin = typing.get_origin(annotation)
        if origin is Annotated:
            annotation = typing.get_args(annotation)[0]
        elif origin in (Union, types.UnionType):
            args = [a for a in typing.get_args(annotation) if a is not type(None)]
            annotation = args[0] if len(args) == 1 else str
        else:
            return annotation


def _default_text(info: FieldInfo, cli: Cli) -> str | None:
    if cli.default_text is not None:
        return cli.default_text
    if (info.is_required() or info.default_factory is not None or info.default is None
            or isinstance(info.default, bool)):
        return None
    return f"{info.default:g}" if isinstance(info.default, float) else str(info.default)


def add_options(parser: argparse.ArgumentParser, model: type[BaseModel]) -> None:
    """One argparse option per field of ``model`` (:func:`options`); each option's value is
    ``None`` unless given, so a ``--config`` file's key or the model's default applies."""
    for key, info in options(model).items():
        cli = cli_of(info)
        kind = _bare(info.annotation)
        shown = _default_text(info, cli)
        text = (info.description or "") + (f" (default {shown})" if shown else "")
        kw: dict[str, Any] = {"help": text, "dest": key}
        flag = "--" + key.replace("_", "-")
        if kind is bool:
            const = info.default is not True
            flag = flag if const else "--no-" + key.replace("_", "-")
            kw.update(action="store_const", const=const, default=None)
        else:
            if typing.get_origin(kind) is Literal:
                kw["choices"] = typing.get_args(kind)
            kw["type"] = cli.parse or {float: float, int: int}.get(kind) or (
                names if typing.get_origin(kind) is list and not cli.positional else str)
            kw["metavar"] = cli.metavar
            if cli.repeat:
                kw.update(action="append", type=str)
        if cli.positional:
            kw.pop("dest")
            kw.pop("metavar")
            if typing.get_origin(kind) is list:
                kw["nargs"] = "+"
            parser.add_argument(key, **kw)
        else:
            parser.add_argument(flag, required=info.is_required(), **kw)


def read_config(model: type[CommandConfig], given: dict[str, Any],
                file: str | None) -> CommandConfig:
    """The command's options: the ``--config`` ``file``, the flags ``given`` over it,
    validated by ``model``; an error names the file only for a key read from it."""
    data: dict[str, Any] = load_toml(file) if file else {}
    flags = {k: v for k, v in given.items() if v is not None}
    try:
        cfg = validate(model, {**data, **flags}, file=file)
    except ConfigError as exc:
        if (exc.field or "").split(".")[0] in flags or not data:
            raise ConfigError(exc.reason, field=exc.field) from None
        raise
    cfg._file, cfg._file_keys = file, frozenset(set(data) - set(flags))
    return cfg
