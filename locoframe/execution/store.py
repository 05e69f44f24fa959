"""The run store: one folder per batch of runs, written as results arrive, safe to resume.

Layout (docs/execution.md §2)::

    DIR/config.json         the batch's configuration; a resume must match it
    DIR/manifest.json       configuration, versions, engine settings, executor, hosts, counts
    DIR/runs/<id>.json      one finished run's record (the source of truth)
    DIR/runs/<id>.parquet   its samples table, if it has one (written before the record)
    DIR/index.jsonl         one line per finished run, appended (fast listing)
    DIR/.lock               held (flock) by the one process writing here; names its pid

Every file is written to a temporary name and renamed, so a kill leaves either the old file or
the new one. The index is only appended; a torn last line (a kill mid-write) is dropped with a
warning, and runs whose record exists but whose line is missing are added back. A run file that
cannot be read is deleted and the run is redone; a corrupt ``config.json`` or ``manifest.json``
is an error naming the file.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import socket
import warnings
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import pandas as pd

from locoframe.errors import ConfigError, LocoframeError
from locoframe.experiments.resume import check_same_config
from locoframe.json_safe import json_safe


class StoreLockedError(LocoframeError):
    """Another process is writing into the same folder."""


#: Lock descriptors of the stores open in this process.
_HELD_LOCKS: set[int] = set()


def _drop_locks_in_child() -> None:
    """A forked worker (the processes executor forks) closes its copies of the store locks:
    a flock lives while any copy is open, so a worker still exiting after its parent was
    killed would otherwise keep the folder locked against the resume."""
    for fd in _HELD_LOCKS:
        with contextlib.suppress(OSError):
            os.close(fd)
    _HELD_LOCKS.clear()


os.register_at_fork(after_in_child=_drop_locks_in_child)


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with tmp.open("w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def read_json(path: Path) -> Any:
    """JSON of ``path``; a corrupt file is a :class:`ConfigError` naming it."""
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise ConfigError(f"cannot read it ({exc}); repair or delete it, or use another --out",
                          file=str(path)) from None


class RunStore:
    """One batch's folder. Use as a context manager: it holds the folder's lock while open."""

    def __init__(self, out: Path, config: dict[str, Any], *, ignore: Iterable[str] = ()):
        self.out = Path(out)
        if self.out.exists() and not self.out.is_dir():
            raise ConfigError(f"--out {str(self.out)!r} is a file, not a folder", field="out")
        self.config = config
        self._ignore = tuple(ignore)
        self._lock_fd: int | None = None

    # -- opening -------------------------------------------------------------------------
    def __enter__(self) -> RunStore:
        try:
            (self.out / "runs").mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ConfigError(f"cannot create the folder {str(self.out)!r}: {exc}",
                              field="out") from None
        self._lock()
        cfg = self.out / "config.json"
        if cfg.exists():
            read_json(cfg)
            check_same_config(cfg, self.config, ignore=self._ignore)
        write_atomic(cfg, json.dumps(json_safe(self.config), indent=2))
        self._done = self._recover()
        return self

    def __exit__(self, *exc: object) -> None:
        if self._lock_fd is not None:
            _HELD_LOCKS.discard(self._lock_fd)
            os.close(self._lock_fd)  # releases the flock
            self._lock_fd = None

    def _lock(self) -> None:
        """Take the folder's lock, or refuse naming the process that holds it. The kernel
        drops a flock when its process dies, so a killed run's lock is taken over (forked
        workers do not hold it: :func:`_drop_locks_in_child`)."""
        path = self.out / ".lock"
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = os.read(fd, 256).decode(errors="replace").strip() or "another process"
            os.close(fd)
            raise StoreLockedError(f"{self.out} is in use by {holder}; wait for it to finish "
                                   "or use another --out") from None
        os.ftruncate(fd, 0)
        os.write(fd, f"pid {os.getpid()} on {socket.gethostname()}".encode())
        self._lock_fd = fd
        _HELD_LOCKS.add(fd)

    def _recover(self) -> dict[str, dict[str, Any]]:
        """Finished runs (id -> record) from the run files; repairs the index."""
        done: dict[str, dict[str, Any]] = {}
        for path in sorted((self.out / "runs").glob("*.json")):
            try:
                record = json.loads(path.read_text())
                if record.get("has_samples") and not path.with_suffix(".parquet").exists():
                    raise ValueError("its samples file is missing")
            except (OSError, ValueError) as exc:
                warnings.warn(f"{path}: unreadable run file ({exc}); the run will be redone",
                              stacklevel=2)
                path.unlink()
                continue
            done[path.stem] = record
        self._repair_index(done)
        return done

    def _repair_index(self, done: dict[str, dict[str, Any]]) -> None:
        index = self.out / "index.jsonl"
        lines = index.read_text().split("\n") if index.exists() else []
        kept, listed, torn = [], set(), False
        for i, line in enumerate(lines):
            if not line:
                continue
            try:
                run_id = json.loads(line)["run_id"]
            except (ValueError, KeyError, TypeError):
                if i == len(lines) - 1:  # the last line without its newline: a torn write
                    torn = True
                    continue
                raise ConfigError(f"line {i + 1} is corrupt: {line[:60]!r}; delete the file to "
                                  "rebuild it from runs/", file=str(index)) from None
            if run_id in done and run_id not in listed:
                kept.append(line)
                listed.add(run_id)
        if torn:
            warnings.warn(f"{index}: dropped a torn last line (interrupted write)", stacklevel=2)
        kept += [json.dumps(json_safe(r)) for k, r in done.items() if k not in listed]
        write_atomic(index, "".join(f"{line}\n" for line in kept))

    # -- the runs ------------------------------------------------------------------------
    def finished(self) -> set[str]:
        """Ids of the finished runs."""
        return set(self._done)

    def record(self, run_id: str) -> dict[str, Any]:
        """The record of one finished run."""
        return self._done[run_id]

    def records(self) -> list[dict[str, Any]]:
        """Every finished run's record, in run-id order."""
        return [self._done[k] for k in sorted(self._done)]

    def add(self, run_id: str, record: dict[str, Any], samples: pd.DataFrame | None = None
            ) -> None:
        """Write one finished run: samples, then the record, then its index line."""
        if run_id in self._done:
            raise LocoframeError(f"run {run_id} is already in {self.out}")
        record = {"run_id": run_id, **record, "has_samples": samples is not None}
        runs = self.out / "runs"  # ids may hold dots (gait names): no with_suffix here
        if samples is not None:
            tmp = runs / f".{run_id}.parquet.tmp"
            samples.to_parquet(tmp, index=False)
            os.replace(tmp, runs / f"{run_id}.parquet")
        write_atomic(runs / f"{run_id}.json", json.dumps(json_safe(record)))
        with (self.out / "index.jsonl").open("a") as f:
            f.write(json.dumps(json_safe(record)) + "\n")
            f.flush()
        self._done[run_id] = record

    def samples(self, run_id: str) -> pd.DataFrame | None:
        """The samples table of one run, if it has one."""
        path = self.out / "runs" / f"{run_id}.parquet"
        return pd.read_parquet(path) if path.exists() else None

    def write_manifest(self, manifest: dict[str, Any]) -> None:
        """``manifest.json``: the configuration plus what produced the results."""
        write_atomic(self.out / "manifest.json", json.dumps(json_safe(
            {"config": self.config, **manifest, "runs_finished": len(self._done)}), indent=2))
