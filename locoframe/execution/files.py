"""Files inside a results folder: written atomically, never through a link (docs/security.md).

A results folder is input that someone else may have made: any entry in it may be a symbolic
link to a file elsewhere, a hard link, a FIFO or junk. So every write goes to a new temporary
file (created ``O_EXCL | O_NOFOLLOW`` under a random name) that is renamed over the entry, and
an entry that is a link is refused; every read opens with ``O_NOFOLLOW`` and accepts only a
regular file; a deletion removes only a regular file whose name the caller's pattern matches.
A write that fails (a full disk, a read-only folder) removes its temporary file and is one
:class:`StoreWriteError`; the entry keeps its old content.
"""

from __future__ import annotations

import contextlib
import errno
import io
import json
import os
import re
import secrets
import stat
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, BinaryIO, TypeVar

from pydantic import BaseModel

from locoframe.config import validate
from locoframe.errors import ConfigError, LocoframeError

if TYPE_CHECKING:  # pandas is imported by the table functions: a command that writes no
    import pandas as pd  # table starts without it (docs/timing.md §6)

M = TypeVar("M", bound=BaseModel)
_UNSAFE_FILE_CHAR = re.compile(r"[^A-Za-z0-9._-]")

LINK_HELP = ("locoframe neither reads nor writes through links inside a results folder; "
             "replace it with the file itself or use another folder")


class StoreWriteError(LocoframeError):
    """A file of a results folder could not be written (full disk, no permission)."""

    def __init__(self, path: Path, exc: OSError):
        hint = ("free some space and rerun the same command: it resumes"
                if exc.errno in (errno.ENOSPC, errno.EDQUOT) else
                "rerun the same command once the folder can be written: it resumes")
        super().__init__(f"cannot write {path}: {exc.strerror or exc}; nothing was left half "
                         f"written: {hint}")


def refuse_link(path: Path) -> None:
    """A :class:`ConfigError` if ``path`` is a symbolic link (a missing path is fine)."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return
    if stat.S_ISLNK(st.st_mode):
        raise ConfigError(f"is a symbolic link (to {os.readlink(path)!r}); {LINK_HELP}",
                          file=str(path))


def refuse_links(folder: Path, subfolders: Iterable[str] = ()) -> None:
    """No entry of ``folder``, nor of its ``subfolders`` (those that exist), is a link."""
    folder = Path(folder)
    for sub in ("", *subfolders):
        here = folder / sub if sub else folder
        if sub:
            refuse_link(here)
        if not here.is_dir():
            continue
        with os.scandir(here) as entries:
            for entry in sorted(entries, key=lambda e: e.name):
                if entry.is_symlink():
                    refuse_link(Path(entry.path))


def write_atomic(path: Path, data: str | bytes) -> None:
    """Write ``data`` to ``path`` through a new temporary file and a rename."""
    path = Path(path)
    refuse_link(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o666)
    except OSError as exc:
        raise StoreWriteError(path, exc) from None
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode() if isinstance(data, str) else data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException as exc:  # Ctrl-C as well: never leave the temporary file behind
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise StoreWriteError(path, exc) from None
        raise


def append_line(path: Path, line: str) -> None:
    """Append one line to ``path`` (created if missing), never through a link."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NOFOLLOW, 0o666)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            refuse_link(path)
        raise StoreWriteError(path, exc) from None
    try:
        os.write(fd, f"{line}\n".encode())
    except OSError as exc:
        raise StoreWriteError(path, exc) from None
    finally:
        os.close(fd)


def write_table(path: Path, table: pd.DataFrame) -> None:
    """A table as ``.csv`` or ``.parquet`` (by the suffix), atomically."""
    if path.suffix == ".csv":
        write_atomic(path, table.to_csv(index=False))
        return
    buf = io.BytesIO()
    table.to_parquet(buf, index=False)
    write_atomic(path, buf.getvalue())


def write_figure(path: Path, fig: Any, **savefig: Any) -> Path:
    """A matplotlib figure as a PNG, atomically; the figure is closed."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", **savefig)
    plt.close(fig)
    write_atomic(path, buf.getvalue())
    return path


@contextlib.contextmanager
def open_regular(path: Path) -> Iterator[BinaryIO]:
    """``path`` opened for reading if it is a regular file; a link, a folder, a FIFO or a
    device is a :class:`ConfigError` naming it (``FileNotFoundError`` if it is missing)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            refuse_link(path)
        if isinstance(exc, FileNotFoundError):
            raise
        raise ConfigError(f"cannot be read: {exc.strerror or exc}", file=str(path)) from None
    with os.fdopen(fd, "rb") as f:
        if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):
            raise ConfigError("is not a regular file", file=str(path))
        yield f


def read_bytes(path: Path) -> bytes:
    """The content of the regular file ``path`` (:func:`open_regular`)."""
    with open_regular(path) as f:
        return f.read()


def read_json(path: Path, model: type[M] | None = None, *, context: dict[str, Any] | None = None
              ) -> Any:
    """The JSON of ``path``, validated as ``model`` if given (the parsed JSON is returned, not
    the model); a file that is no JSON or does not validate is a :class:`ConfigError` naming
    it, a missing one too."""
    try:
        data = json.loads(read_bytes(path))
    except FileNotFoundError:
        raise ConfigError("not found", file=str(path)) from None
    except ValueError as exc:
        raise ConfigError(f"cannot read it ({exc}); repair or delete it, or use another folder",
                          file=str(path)) from None
    if model is not None:
        if not isinstance(data, dict):
            raise ConfigError(f"holds a JSON {type(data).__name__}, not an object; repair or "
                              "delete it, or use another folder", file=str(path))
        validate(model, data, file=path, context=context)
    return data


def read_table(path: Path, columns: Iterable[str] = ()) -> pd.DataFrame:
    """A ``.parquet`` table holding at least ``columns``; one that cannot be read is a
    :class:`ConfigError` naming it."""
    import pandas as pd

    try:
        table = pd.read_parquet(io.BytesIO(read_bytes(path)))
    except (OSError, ValueError) as exc:  # pyarrow's errors derive from these
        raise ConfigError(f"not a readable parquet table ({exc})", file=str(path)) from None
    missing = sorted(set(columns) - set(table.columns))
    if missing:
        raise ConfigError(f"lacks the columns {', '.join(missing)}", file=str(path))
    return table


def check_table(path: Path, columns: Iterable[str] = ()) -> None:
    """Cheap check of a ``.parquet`` file: its footer (schema, row groups) reads and names
    ``columns``; a :class:`ConfigError` naming it otherwise."""
    import pyarrow.parquet as pq

    try:
        with open_regular(path) as f:
            schema = pq.read_schema(f)
    except (OSError, ValueError) as exc:
        raise ConfigError(f"not a readable parquet table ({exc})", file=str(path)) from None
    missing = sorted(set(columns) - set(schema.names))
    if missing:
        raise ConfigError(f"lacks the columns {', '.join(missing)}", file=str(path))


def remove_own(folder: Path, pattern: str) -> None:
    """Delete the regular files directly in ``folder`` whose names match ``pattern`` (a
    regular expression, whole name); links and anything else are left alone."""
    name = re.compile(pattern)
    with os.scandir(folder) as entries:
        for entry in entries:
            if name.fullmatch(entry.name) and entry.is_file(follow_symlinks=False):
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(entry.path)


def safe_file_name(name: str) -> str:
    """``name`` with every character but letters, digits, ``.``, ``_`` and ``-`` replaced by
    ``_``, no leading dot (never a path, a quote or a newline)."""
    return _UNSAFE_FILE_CHAR.sub("_", name).lstrip(".") or "file"
