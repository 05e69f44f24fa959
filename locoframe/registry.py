"""The plugin manager: finds plugins through the ``locoframe`` entry-point group and looks names up.

Unknown names are answered with the known ones and the closest match; two classes with one name
are an error naming both; a backend whose plugin or engine is missing names the package to
install.
"""

from __future__ import annotations

import functools
import importlib.metadata as md
from pathlib import Path
from types import ModuleType
from typing import Any

import pluggy

from locoframe import hookspecs
from locoframe.config import load_toml
from locoframe.errors import DuplicateNameError, EngineNotInstalledError, UnknownNameError

KINDS = ("backends", "controllers", "indicators", "perturbations", "robots", "optimizers")

#: Backends locoframe knows by name, and how to install each.
BACKEND_PACKAGES = {
    "mujoco": "locoframe-mujoco (pip install ./plugins/mujoco_backend)",
    "pybullet": "locoframe-pybullet (pip install ./plugins/bullet_backend)",
    "dart": "locoframe-dart (pip install ./plugins/dart_backend)",
}


def _class_id(cls: type) -> str:
    return f"{cls.__module__}.{cls.__qualname__}"


class Registry:
    """All registered plugins, by kind and name."""

    def __init__(self, *, load_entry_points: bool = True):
        self.pm = pluggy.PluginManager("locoframe")
        self.pm.add_hookspecs(hookspecs)
        self.broken: dict[str, str] = {}  # entry-point name -> why it failed to load
        self._dist: dict[str, tuple[str, str]] = {}  # plugin module name -> (dist, version)
        from locoframe import builtins

        self._register(builtins, "locoframe", md.version("locoframe"))
        if load_entry_points:
            self._load_entry_points()
        self.pm.check_pending()

    def _register(self, module: ModuleType, dist: str, version: str) -> None:
        self.pm.register(module, name=module.__name__)
        self._dist[module.__name__] = (dist, version)

    def _load_entry_points(self) -> None:
        for ep in md.entry_points(group="locoframe"):
            dist = ep.dist.name if ep.dist else "?"
            try:
                module = ep.load()
            except Exception as exc:  # a broken plugin must not break the others
                self.broken[ep.name] = f"plugin {ep.name!r} from {dist} failed to load: {exc!r}"
                continue
            if self.pm.is_registered(module):
                continue
            self._register(module, dist, ep.dist.version if ep.dist else "?")

    def _impls(self, kind: str) -> list[tuple[str, Any]]:
        """(plugin module name, returned item) for every item every plugin registers."""
        hook = getattr(self.pm.hook, f"locoframe_register_{kind}")
        out = []
        for impl in hook.get_hookimpls():
            for item in impl.function() or []:
                out.append((impl.plugin_name, item))
        return out

    @functools.cache  # noqa: B019 - the registry lives for the whole process
    def classes(self, kind: str) -> dict[str, type]:
        """Name -> class for one kind (not ``robots``)."""
        found: dict[str, type] = {}
        for _plugin, cls in self._impls(kind):
            name = getattr(cls, "name", None)
            if not isinstance(name, str) or not name:
                raise DuplicateNameError(f"{_class_id(cls)} has no string class attribute 'name'")
            if name in found and found[name] is not cls:
                raise DuplicateNameError(f"two {kind} are named {name!r}: "
                                         f"{_class_id(found[name])} and {_class_id(cls)}")
            found[name] = cls
        return found

    @functools.cache  # noqa: B019
    def robots(self) -> dict[str, Path]:
        """Robot name -> spec path."""
        found: dict[str, Path] = {}
        for _plugin, path in self._impls("robots"):
            path = Path(path)
            name = str(load_toml(path).get("name", path.parent.name))
            if name in found and found[name] != path:
                raise DuplicateNameError(f"two robots are named {name!r}: {found[name]} and {path}")
            found[name] = path
        return found

    def get(self, kind: str, name: str) -> type:
        """The class registered as ``name``; unknown names raise with the known ones."""
        known = self.classes(kind)
        if name in known:
            return known[name]
        if kind == "backends" and name in BACKEND_PACKAGES:
            why = self.broken.get(name, "its plugin is not installed")
            raise EngineNotInstalledError(f"backend {name!r} is not available ({why}); install "
                                          f"{BACKEND_PACKAGES[name]}")
        if kind == "backends":
            import difflib

            close = difflib.get_close_matches(name, [*known, *BACKEND_PACKAGES], n=1)
            hint = f"Did you mean {close[0]!r}?" if close and close[0] not in known else ""
            raise UnknownNameError("backend", name, known, hint=hint)
        raise UnknownNameError(kind.rstrip("s"), name, known)

    def robot_path(self, name: str) -> Path:
        """Spec path of the robot ``name``, or of ``name`` itself if it is a spec file."""
        robots = self.robots()
        if name in robots:
            return robots[name]
        if name.endswith(".toml") and Path(name).is_file():
            return Path(name)
        raise UnknownNameError("robot", name, robots, hint="(or give a path to a robot.toml)")

    def distribution(self, cls: type) -> tuple[str, str]:
        """(distribution, version) that registered ``cls``."""
        for plugin, item in self._impls_all():
            if item is cls:
                return self._dist.get(plugin, ("?", "?"))
        return ("?", "?")

    def _impls_all(self) -> list[tuple[str, Any]]:
        return [pair for kind in KINDS for pair in self._impls(kind)]

    def robot_distribution(self, path: Path) -> tuple[str, str]:
        """(distribution, version) that registered the robot spec at ``path``."""
        for plugin, item in self._impls("robots"):
            if Path(item) == path:
                return self._dist.get(plugin, ("?", "?"))
        return ("?", "?")


@functools.cache
def get_registry() -> Registry:
    """The process-wide registry (entry points loaded once)."""
    return Registry()
