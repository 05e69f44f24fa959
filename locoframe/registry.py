"""The plugin manager: finds plugins through the ``locoframe`` entry-point group and looks names up.

One broken plugin never blocks the others. Whatever a plugin gets wrong is recorded as a
:class:`BrokenPlugin` (name, kind, distribution, error), listed by ``locoframe plugins`` (and
``plugins --json``) under "broken", and everything else keeps working; only *using* a broken
name is an error, :class:`~locoframe.errors.BrokenPluginError` ("plugin X is broken: <reason>",
exit status 2). Broken are:

- an entry point whose module fails to import (anything it raises: SyntaxError, ``sys.exit()``,
  a KeyboardInterrupt of its own; the user's Ctrl-C still stops the command:
  :mod:`locoframe.plugin_guard`), that implements no locoframe hook, or that pluggy refuses
  (kind ``"plugin"``, named after the entry point: the names it would have registered are
  unknown). An implementation of a hook this locoframe does not have is listed the same way, but
  the plugin's other hooks keep working;
- a hook that raises (anything) or returns something other than a list (kind: the hook's, name:
  the entry point); an item of the list that is not a class (robots: not a path);
- a class without a non-empty string ``name``, not a subclass of its kind's base class
  (:data:`BASES`; a kind not listed there, like ``optimizers``, only needs the ``name``), or
  still abstract;
- a robot spec that does not load with :func:`locoframe.robot.load_robot` (missing file,
  invalid ``robot.toml``, missing or mismatched URDF);
- a name taken twice (two different classes, or two different spec files). **The built-in one
  wins** and every other claimant is broken. Between plugins there is no "first": entry points
  come in the order of the ``sys.path`` entries and of the files in them, which differs between
  installs, so **every claimant is broken** and the name is unusable until all but one are
  uninstalled. The reason names every class (spec file) and its distribution.

All of this is lazy and done once per process. An entry point named ``<kind>.<name>`` (the
engine plugins': ``backends.mujoco``) registers that one name of that kind and is imported only
when the name is looked up or its kind listed, so ``locoframe walk --backend mujoco`` never
imports PyBullet or DART, and a plugin that fails or hangs at import affects only the commands
that use it. Names its other hooks or items claim are broken. Every other entry point is imported
when the registry is made. A kind's hooks are called and its classes (robot specs) checked the
first time the kind is looked up or listed, so ``locoframe walk`` checks no optimizer and
``locoframe plugins`` pays one :func:`~locoframe.robot.load_robot` per robot spec.

Unknown names are answered with the known ones and the closest match; a backend whose plugin or
engine is missing names the package to install.
"""

from __future__ import annotations

import functools
import importlib
import importlib.metadata as md
import inspect
import os
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pluggy

from locoframe import hookspecs
from locoframe.config import load_toml
from locoframe.errors import (
    BrokenPluginError,
    DuplicateNameError,
    EngineNotInstalledError,
    LocoframeError,
    UnknownNameError,
)
from locoframe.plugin_guard import describe as _why
from locoframe.plugin_guard import run_plugin_code

KINDS = ("backends", "controllers", "indicators", "perturbations", "robots", "optimizers",
         "executors", "commands", "renderers")

#: Backends locoframe knows by name, and how to install each.
BACKEND_PACKAGES = {
    "mujoco": "locoframe-mujoco (pip install ./plugins/mujoco_backend)",
    "pybullet": "locoframe-pybullet (pip install ./plugins/bullet_backend)",
    "dart": "locoframe-dart (pip install ./plugins/dart_backend)",
}
#: Renderers locoframe knows by name, and how to install each.
RENDERER_PACKAGES = {
    "tiny": "locoframe-pybullet (pip install ./plugins/bullet_backend)",
    "mujoco": "locoframe-mujoco (pip install ./plugins/mujoco_backend)",
}
_PACKAGES = {"backends": BACKEND_PACKAGES, "renderers": RENDERER_PACKAGES}


#: The base class each kind's classes must subclass ("module:Class"). A kind not listed here
#: (optimizers, or one a newer hookspecs adds) only needs classes with a string ``name``.
BASES = {
    "backends": "locoframe.backend:Backend",
    "controllers": "locoframe.controller:Controller",
    "indicators": "locoframe.indicator:Indicator",
    "perturbations": "locoframe.perturbation:Perturbation",
    "executors": "locoframe.execution.executors:Executor",
    "commands": "locoframe.commands.base:Command",
    "renderers": "locoframe.renderer:Renderer",
}

#: Plugin name of locoframe's own hooks (:mod:`locoframe.builtins`): it wins a taken name. The
#: module is imported by this name, as an entry point is: it lists parts of every layer, the
#: commands included, so it sits at the top and the registry never imports it back
#: (docs/architecture.md §1).
BUILTINS = "locoframe.builtins"


def _class_id(cls: type) -> str:
    return f"{cls.__module__}.{cls.__qualname__}"


def _short(obj: Any) -> str:
    try:
        text = repr(obj)
    except Exception:  # a plugin's object may fail even at that
        text = f"<{type(obj).__name__} object>"
    return f"{text if len(text) <= 80 else text[:77] + '...'} ({type(obj).__name__})"


def _of(dist: str) -> str:
    return "an unknown distribution" if dist == "?" else f"distribution {dist!r}"


def _hooks() -> str:
    prefix = "locoframe_register_"
    kinds = sorted(n.removeprefix(prefix) for n in dir(hookspecs) if n.startswith(prefix))
    return f"{prefix}{{{', '.join(kinds)}}}"


@functools.cache
def _base(kind: str) -> type | None:
    spec = BASES.get(kind)
    if spec is None:
        return None
    module, _, attr = spec.partition(":")
    return getattr(importlib.import_module(module), attr)


@dataclass(frozen=True)
class BrokenPlugin:
    """Something a plugin registers that cannot be used, and why (a "broken" row of ``plugins``).

    ``kind`` is a kind of :data:`KINDS`, or ``"plugin"`` for a whole entry point (then ``name`` is
    the entry point's).
    """

    name: str
    kind: str
    distribution: str
    error: str
    duplicate: bool = field(default=False, repr=False)  # broken because the name is taken

    def row(self) -> dict[str, str]:
        """``{name, kind, distribution, error}``, as in ``plugins --json``."""
        return {"name": self.name, "kind": self.kind, "distribution": self.distribution,
                "error": self.error}


class _ItemError(Exception):
    """One item of a hook's list cannot be used: the name it goes by, and why."""

    def __init__(self, name: str, reason: str):
        super().__init__(reason)
        self.name = name
        self.reason = reason


def _item_name(obj: Any) -> str:
    try:
        name = getattr(obj, "name", None)
    except Exception:
        name = None
    return name if isinstance(name, str) and name else _short(obj).rsplit(" (", 1)[0]


def _check_class(kind: str, cls: Any, where: str, of: str) -> str:
    """The name of ``cls``, or :class:`_ItemError` saying why it cannot be one of ``kind``."""
    if not isinstance(cls, type):
        raise _ItemError(_item_name(cls),
                         f"{where} returned {_short(cls)} in its list, not a class")
    cid = _class_id(cls)
    try:
        name = getattr(cls, "name", None)
    except Exception as exc:
        raise _ItemError(cid, f"class {cid} of {of}: reading 'name' raised {_why(exc)}") from None
    if not isinstance(name, str) or not name:
        raise _ItemError(cid, f"class {cid} of {of} has no string class attribute 'name' "
                              f"(got {name!r})")
    base = _base(kind)
    if base is not None and not issubclass(cls, base):
        raise _ItemError(name, f"class {cid} of {of} is not a subclass of {_class_id(base)}")
    if inspect.isabstract(cls):
        missing = ", ".join(sorted(getattr(cls, "__abstractmethods__", ())))
        raise _ItemError(name, f"class {cid} of {of} is abstract: it does not implement {missing}")
    return name


def _check_robot(item: Any, where: str, of: str) -> str:
    """The name of the robot spec at ``item`` (it loads), or :class:`_ItemError` saying why not."""
    if not isinstance(item, (str, os.PathLike)):
        raise _ItemError(_item_name(item),
                         f"{where} returned {_short(item)} in its list, not a robot spec path")
    from locoframe.robot import load_robot

    path = Path(item)
    try:
        return load_robot(path).name
    except Exception as exc:
        why = str(exc) if isinstance(exc, LocoframeError) else _why(exc)
        spec = "robot spec" if str(path.resolve()) in why else f"robot spec {path}"
        raise _ItemError(_robot_name(path), f"{spec} of {of} does not load: {why}") from None


def _robot_name(path: Path) -> str:
    """The name a spec that does not load would have had: its ``name``, else its folder's."""
    try:
        name = load_toml(path).get("name")
    except Exception:
        name = None
    return name if isinstance(name, str) and name else path.parent.name


@dataclass
class _Kind:
    """One kind, checked: usable name -> class (robots: spec path), its plugin; the broken."""

    found: dict[str, Any] = field(default_factory=dict)
    plugin: dict[str, str] = field(default_factory=dict)
    broken: list[BrokenPlugin] = field(default_factory=list)


class Registry:
    """All registered plugins, by kind and name; what cannot be used in :meth:`broken`."""

    def __init__(self, *, load_entry_points: bool = True):
        self.pm = pluggy.PluginManager("locoframe")
        self.pm.add_hookspecs(hookspecs)
        self._dist: dict[str, tuple[str, str]] = {}  # plugin name -> (distribution, version)
        self._label: dict[str, str] = {}  # plugin name -> entry-point name (for broken rows)
        self._plugin_broken: list[BrokenPlugin] = []  # whole entry points (kind "plugin")
        self._kinds: dict[str, _Kind] = {}  # kinds checked so far; a registration redoes its own
        self._lazy: dict[tuple[str, str], list[md.EntryPoint]] = {}  # (kind, name): not imported
        self._owns: dict[str, tuple[str, str]] = {}  # plugin -> the only (kind, name) it may have
        self.register(importlib.import_module(BUILTINS), name=BUILTINS, label="locoframe",
                      distribution="locoframe", version=md.version("locoframe"))
        if load_entry_points:
            self.add_entry_points(md.entry_points(group="locoframe"))

    def add_entry_points(self, entry_points: Iterable[md.EntryPoint]) -> None:
        """Import and register entry points, except those named ``<kind>.<name>``: kept until
        that name is looked up or the kind listed (module doc). One that fails is recorded as
        broken, not raised."""
        for ep in entry_points:
            kind, _, name = ep.name.partition(".")
            if kind in KINDS and name:
                self._lazy.setdefault((kind, name), []).append(ep)
            else:
                self._load(ep)

    def _load(self, ep: md.EntryPoint, owns: tuple[str, str] | None = None) -> None:
        """Import and register one entry point (``owns``: the one name it may register)."""
        dist = ep.dist.name if ep.dist else "?"
        label = owns[1] if owns else ep.name
        plugin, exc = run_plugin_code(ep.load)
        if exc is not None:  # SyntaxError, sys.exit(): a broken plugin must not break the others
            self._plugin_broken.append(BrokenPlugin(
                label, "plugin", dist, f"entry point {ep.name!r} = {ep.value!r} of "
                                       f"{_of(dist)} failed to import: {_why(exc)}"))
            return
        if self.pm.is_registered(plugin):
            return
        self.register(plugin, name=ep.value, label=label, distribution=dist,
                      version=ep.dist.version if ep.dist else "?", owns=owns)

    def _load_lazy(self, kind: str, name: str | None = None) -> None:
        """Import the ``<kind>.<name>`` entry points (``name`` None: all of the kind)."""
        for key in [k for k in self._lazy if k[0] == kind and name in (None, k[1])]:
            for ep in self._lazy.pop(key):
                self._load(ep, owns=key)

    def register(self, plugin: object, *, name: str | None = None, label: str | None = None,
                 distribution: str = "?", version: str = "?",
                 owns: tuple[str, str] | None = None) -> None:
        """Register a module or object with hook implementations, as an entry point does
        (``label``: the entry point's name; ``owns``: the one (kind, name) it may register).
        Whatever is wrong is recorded, never raised."""
        name = (name or getattr(plugin, "__name__", None)
                or f"{type(plugin).__name__}@{id(plugin):x}")
        label = label or name
        where = f"plugin {name} of {_of(distribution)}"
        try:
            self.pm.register(plugin, name=name)
        except Exception as exc:
            self._plugin_broken.append(BrokenPlugin(label, "plugin", distribution,
                                                    f"{where} was refused: {_why(exc)}"))
            return
        self._dist[name] = (distribution, version)
        self._label[name] = label
        callers = self.pm.get_hookcallers(plugin) or []
        for caller in callers:  # those kinds are checked again
            self._kinds.pop(caller.name.removeprefix("locoframe_register_"), None)
        hook = f"locoframe_register_{owns[0]}" if owns else None
        if not callers or (owns and any(c.name != hook for c in callers)):
            self.pm.unregister(plugin)
            self._plugin_broken.append(BrokenPlugin(
                label, "plugin", distribution,
                f"{where} implements no locoframe hook (the entry point must name the module "
                f"with the @hookimpl functions: {_hooks()})" if not callers else
                f"{where}, entry point {owns[0]}.{owns[1]}, implements hooks other than {hook} "
                f"(register those under an entry point of another name)"))
            return
        if owns:
            self._owns[name] = owns
        for caller in callers:
            if not caller.has_spec() and not all(
                    i.optionalhook for i in caller.get_hookimpls() if i.plugin is plugin):
                self._plugin_broken.append(BrokenPlugin(
                    label, "plugin", distribution, f"{where} implements {caller.name}, which this "
                                                   f"locoframe does not have (hooks: {_hooks()})"))

    def _kind(self, kind: str) -> _Kind:
        """``kind`` with its hooks called and their items checked (once; cached)."""
        if kind not in self._kinds:
            self._kinds[kind] = self._check(kind)
        return self._kinds[kind]

    def _check(self, kind: str) -> _Kind:
        if kind not in KINDS:
            raise ValueError(f"unknown plugin kind {kind!r}; kinds: {', '.join(KINDS)}")
        hook_name = f"locoframe_register_{kind}"
        hook = getattr(self.pm.hook, hook_name, None)
        out = _Kind()
        claims: dict[str, list[tuple[Any, str]]] = {}  # name -> [(item, plugin)], in order
        for impl in hook.get_hookimpls() if hook is not None else []:
            plugin = impl.plugin_name
            dist = self._dist.get(plugin, ("?", "?"))[0]
            label = self._label.get(plugin, plugin)
            where = f"{hook_name} of plugin {plugin} ({_of(dist)})"
            items, exc = run_plugin_code(impl.function)
            if exc is not None:
                out.broken.append(BrokenPlugin(label, kind, dist, f"{where} raised {_why(exc)}"))
                continue
            if not isinstance(items, (list, tuple)):
                what = "robot spec paths" if kind == "robots" else "classes"
                out.broken.append(BrokenPlugin(
                    label, kind, dist, f"{where} returned {_short(items)}, not a list of {what}"))
                continue
            for item in items:
                try:
                    check = _check_robot if kind == "robots" else functools.partial(
                        _check_class, kind)
                    name = check(item, where, _of(dist))
                except _ItemError as bad:
                    out.broken.append(BrokenPlugin(bad.name, kind, dist, bad.reason))
                    continue
                owns = self._owns.get(plugin)
                if owns and owns[1] != name:
                    out.broken.append(BrokenPlugin(owns[1], kind, dist, (
                        f"{where} registers {name!r}, but its entry point {kind}.{owns[1]} "
                        f"may register only {owns[1]!r}")))
                    continue
                claims.setdefault(name, []).append((item, plugin))
        for name, claimants in claims.items():
            self._settle(kind, name, claimants, out)
        return out

    def _settle(self, kind: str, name: str, claimants: list[tuple[Any, str]], out: _Kind) -> None:
        """One claimant: it is used. Several: the built-in one, or none (see the module doc)."""
        robots = kind == "robots"
        distinct: dict[Any, tuple[Any, str]] = {}  # the same class (spec file) twice is fine
        for item, plugin in claimants:
            distinct.setdefault(Path(item).resolve() if robots else item, (item, plugin))
        entries = list(distinct.values())
        builtin = [e for e in entries if e[1] == BUILTINS]
        winner = entries[0] if len(entries) == 1 else builtin[0] if len(builtin) == 1 else None
        if winner is not None:
            out.found[name], out.plugin[name] = winner
        if len(entries) == 1:
            return

        def ident(entry: tuple[Any, str]) -> str:
            return str(entry[0]) if robots else _class_id(entry[0])

        listed = ", ".join(f"{ident(e)} ({_of(self._dist_name(e[1]))})" for e in entries)
        outcome = (f"the built-in {ident(winner)} is used" if winner is not None else
                   "none is used until all but one are uninstalled")
        reason = f"{len(entries)} {kind} are named {name!r}: {listed}; {outcome}"
        for e in entries:
            if e is not winner:
                out.broken.append(BrokenPlugin(name, kind, self._dist_name(e[1]), reason,
                                               duplicate=True))

    def _dist_name(self, plugin: str) -> str:
        return self._dist.get(plugin, ("?", "?"))[0]

    def classes(self, kind: str) -> dict[str, type]:
        """Name -> class for one kind (not ``robots``); broken ones are left out. Imports every
        entry point of the kind."""
        self._load_lazy(kind)
        return self._kind(kind).found

    def robots(self) -> dict[str, Path]:
        """Robot name -> spec path, for the specs that load."""
        self._load_lazy("robots")
        return self._kind("robots").found

    def _names(self, kind: str, name: str) -> dict[str, Any]:
        """Name -> class (robots: path) of ``kind``, importing only what may register ``name``;
        the names of entry points not imported are listed with ``None``."""
        self._load_lazy(kind, name)
        return {**{n: None for k, n in self._lazy if k == kind}, **self._kind(kind).found}

    def broken(self) -> list[BrokenPlugin]:
        """Everything registered that cannot be used, and why (checks every kind), sorted."""
        for kind in KINDS:
            self._load_lazy(kind)
        rows = [*self._plugin_broken, *(b for kind in KINDS for b in self._kind(kind).broken)]
        return sorted(rows, key=lambda b: (b.kind, b.name, b.distribution, b.error))

    def _raise_broken(self, rows: list[BrokenPlugin], kind: str, name: str) -> None:
        """:class:`BrokenPluginError` with the reasons of the rows named ``name``, if any."""
        rows = [b for b in rows if b.name == name]
        if rows:
            error = DuplicateNameError if all(b.duplicate for b in rows) else BrokenPluginError
            raise error(name, kind, "; ".join(dict.fromkeys(b.error for b in rows)))

    def _broken_hint(self, kind: str) -> str:
        names = sorted({b.name for b in [*self._plugin_broken, *self._kind(kind).broken]})
        return f"(broken, see 'locoframe plugins': {', '.join(names)})" if names else ""

    def get(self, kind: str, name: str) -> type:
        """The class registered as ``name``; a broken name raises :class:`BrokenPluginError`
        with the reason, an unknown one raises with the known ones."""
        known = self._names(kind, name)
        if name in known:
            return known[name]
        if kind == "perturbations":  # a perturbation's other names (stored sweeps use them)
            for cls in known.values():
                if cls is not None and name in cls.aliases:
                    return cls
        self._raise_broken(self._kind(kind).broken, kind, name)
        packages = _PACKAGES.get(kind, {})
        if name in packages:
            whole = [b for b in self._plugin_broken if b.name == name]
            why = (f"plugin {name!r} is broken: {whole[0].error}" if whole else
                   "its plugin is not installed")
            raise EngineNotInstalledError(f"{kind[:-1]} {name!r} is not available ({why}); "
                                          f"install {packages[name]}")
        self._raise_broken(self._plugin_broken, kind, name)
        hint = self._broken_hint(kind)
        if kind == "backends":
            import difflib

            close = difflib.get_close_matches(name, [*known, *BACKEND_PACKAGES], n=1)
            if close and close[0] not in known:
                hint = f"Did you mean {close[0]!r}? {hint}".strip()
            raise UnknownNameError("backend", name, known, hint=hint)
        raise UnknownNameError(kind.rstrip("s"), name, known, hint=hint)

    def robot_path(self, name: str) -> Path:
        """Spec path of the robot ``name``, or of ``name`` itself if it is a spec file."""
        robots = self._names("robots", name)
        if name in robots:
            return robots[name]
        if name.endswith(".toml") and Path(name).is_file():
            return Path(name)
        self._raise_broken(self._kind("robots").broken, "robots", name)
        self._raise_broken(self._plugin_broken, "robots", name)
        hint = f"(or give a path to a robot.toml) {self._broken_hint('robots')}".strip()
        raise UnknownNameError("robot", name, robots, hint=hint)

    def distribution(self, cls: type) -> tuple[str, str]:
        """(distribution, version) that registered ``cls``."""
        for kind in KINDS:
            if kind == "robots":
                continue
            checked = self._kind(kind)
            for name, item in checked.found.items():
                if item is cls:
                    return self._dist.get(checked.plugin[name], ("?", "?"))
        return ("?", "?")

    def robot_distribution(self, path: Path) -> tuple[str, str]:
        """(distribution, version) that registered the robot spec at ``path``."""
        checked = self._kind("robots")
        for name, item in checked.found.items():
            if Path(item) == Path(path):
                return self._dist.get(checked.plugin[name], ("?", "?"))
        return ("?", "?")


@functools.cache
def get_registry() -> Registry:
    """The process-wide registry (entry points loaded once)."""
    return Registry()
