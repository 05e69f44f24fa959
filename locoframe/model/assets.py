"""Where the files a robot model names may come from when ``robot init`` copies them.

A URDF or MJCF names other files: meshes, textures, height fields, skins, MJCF ``<include>``s.
``robot init`` copies them into a package that may be shared or built into a wheel, so it takes
only files inside the model's roots (docs/robots.md §2):

* the folder of the model file;
* for a ``package://pkg/...`` path, the folder of the ROS package ``pkg`` it was found in, if
  that folder is one (it holds a ``package.xml``);
* every folder given with ``--asset-root``.

Each path is resolved first (``..``, ``file://`` and symlinks followed), so a symlink inside
the folder to a file elsewhere is outside. The readers resolve a file the same way with or
without roots: the roots only decide whether the file they found may be used.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from locoframe.errors import ConfigError

_LICENSE = re.compile(r"(licen[cs]e|copying)(\.(txt|md|rst))?", re.IGNORECASE)


@dataclass(frozen=True)
class AssetRoots:
    """The folders a model's files may come from (see the module docstring)."""

    model: Path
    extra: tuple[Path, ...] = ()

    @classmethod
    def of(cls, model: str | Path, extra: Iterable[str | Path] = ()) -> AssetRoots:
        """The roots of ``model``, widened by the folders ``extra`` (each must exist)."""
        folders = []
        for e in extra:
            if not Path(e).is_dir():
                raise ConfigError(f"{str(e)!r} is not a folder; expected the folder the "
                                  "model's files may also come from", field="asset_root")
            folders.append(Path(e).resolve())
        return cls(Path(model), tuple(folders))

    @property
    def folder(self) -> Path:
        """The model file's folder, resolved."""
        return self.model.parent.resolve()

    def check(self, found: Path, what: str, ref: str, *, source: Path | None = None,
              package: Path | None = None) -> Path:
        """``found`` resolved, if it lies inside a root; else a :class:`ConfigError` naming
        the element ``what`` of ``source`` (default: the model), the path as written
        (``ref``) and where it leads. ``package``: the ROS package folder a ``package://``
        path was found in."""
        found = found.resolve()
        allowed = [self.folder, *self.extra]
        pkg_note = ""
        if package is not None:
            if (package / "package.xml").is_file():
                allowed.append(package.resolve())
            else:
                pkg_note = f" ({package} holds no package.xml: not a ROS package)"
        if any(found.is_relative_to(root) for root in allowed):
            return found
        raise ConfigError(
            f"{what} {ref!r} is {found}, outside {', '.join(str(r) for r in allowed)}"
            f"{pkg_note}: robot init copies only the model's own files (--asset-root DIR "
            "allows another folder)", file=str(source or self.model))

    def license(self) -> Path | None:
        """The model's licence file: a ``LICENSE``, ``LICENCE`` or ``COPYING`` (optionally
        ``.txt``, ``.md``, ``.rst``) in the model's folder or the folders above it, up to the
        nearest that is an ``--asset-root`` or a ROS package (holds a ``package.xml``); only
        the model's folder if there is none such. It must lie inside the roots."""
        def top(folder: Path) -> bool:
            return folder in self.extra or (folder / "package.xml").is_file()

        folders = [self.folder]
        for up in () if top(self.folder) else self.folder.parents:
            folders.append(up)
            if top(up):
                break
        else:
            folders = [self.folder]
        for folder in folders:
            package = folder if (folder / "package.xml").is_file() else None
            found = sorted(p for p in folder.iterdir() if _LICENSE.fullmatch(p.name))
            for p in found:
                if p.is_file():
                    try:
                        return self.check(p, "licence", p.name, package=package)
                    except ConfigError:  # a link to a file elsewhere: not the model's
                        return None
        return None
