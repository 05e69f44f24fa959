"""The run store: one folder per batch of runs, written as results arrive, safe to resume.

Layout (docs/execution.md §2)::

    DIR/config.json         the batch's configuration and input hashes; a resume must match
    DIR/manifest.json       configuration, every command's versions, engine settings, executor
    DIR/runs/<id>.json      one finished run's record (the source of truth)
    DIR/runs/<id>.parquet   its samples table, if it has one (written before the record)
    DIR/index.jsonl         one line per finished run, appended (fast listing)
    DIR/.lock               held (flock) by the one process writing here; names its pid

Every file is written to a temporary name and renamed, so a kill leaves either the old file or
the new one, and nothing is read or written through a link (:mod:`locoframe.execution.files`).
Every stored file is checked against its model (:mod:`locoframe.execution.schemas`) when the
folder opens: a run file that does not validate is left out with a warning and its run done
again; a ``config.json`` or ``manifest.json`` that does not validate is an error naming it. The
index is rebuilt from the run files, in the order its lines list them; a torn or corrupt line is
dropped with a warning.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import socket
import stat
import warnings
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import pandas as pd

from locoframe.errors import ConfigError, LocoframeError, LocoframeWarning
from locoframe.execution.files import (
    StoreWriteError,
    append_line,
    check_table,
    read_bytes,
    read_json,
    read_table,
    refuse_link,
    refuse_links,
    write_atomic,
    write_table,
)
from locoframe.execution.resume import (
    check_same_config,
    check_same_inputs,
    hash_inputs,
    version_changes,
)
from locoframe.execution.schemas import Manifest, RunRecord, StoredConfig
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


class RunStore:
    """One batch's folder. Use as a context manager: it holds the folder's lock while open.

    ``record``: the model every run file must validate as. ``inputs``: the batch's input files
    by role; their hashes go into ``config.json`` and a resume must find the same content
    (:mod:`locoframe.experiments.resume`). ``ignore``: keys of ``config`` a resume may change
    (counts that may grow)."""

    def __init__(self, out: Path, config: dict[str, Any], *, ignore: Iterable[str] = (),
                 inputs: dict[str, Path] | None = None, record: type[RunRecord] = RunRecord):
        self.out = Path(out)
        if self.out.exists() and not self.out.is_dir():
            raise ConfigError(f"--out {str(self.out)!r} is a file, not a folder", field="out")
        self.config = dict(config)
        if inputs is not None:
            self.config["inputs"] = hash_inputs(inputs)
        self._ignore, self._record = tuple(ignore), record
        self._lock_fd: int | None = None
        self._provenance: list[dict[str, Any]] = []
        self._entry_added = False

    # -- opening -------------------------------------------------------------------------
    def __enter__(self) -> RunStore:
        if self.out.is_dir():
            refuse_links(self.out, CHECKED)
        try:
            (self.out / "runs").mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ConfigError(f"cannot create the folder {str(self.out)!r}: {exc}",
                              field="out") from None
        self._lock()
        try:
            self._open()
        except BaseException:
            self.__exit__()
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        if self._lock_fd is not None:
            _HELD_LOCKS.discard(self._lock_fd)
            os.close(self._lock_fd)  # releases the flock
            self._lock_fd = None

    def _open(self) -> None:
        """Check the configuration and inputs against the folder's, read the manifest and
        the finished runs."""
        cfg = self.out / "config.json"
        if os.path.lexists(cfg):
            old = read_json(cfg, StoredConfig)
            check_same_config(cfg, old, self.config, ignore=self._ignore)
            check_same_inputs(cfg, old.get("inputs") or {}, self.config.get("inputs") or {})
        self._provenance = self._read_provenance()
        write_atomic(cfg, json.dumps(json_safe(self.config), indent=2))
        self._done = self._recover()

    def _lock(self) -> None:
        """Take the folder's lock, or refuse naming the process that holds it. The kernel
        drops a flock when its process dies, so a killed run's lock is taken over (forked
        workers do not hold it: :func:`_drop_locks_in_child`). The lock file must be a
        regular file of its own: it is truncated and written."""
        path = self.out / ".lock"
        refuse_link(path)
        if os.path.lexists(path) and not stat.S_ISREG(os.lstat(path).st_mode):
            raise ConfigError("is not a regular file; delete it", file=str(path))
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_NONBLOCK, 0o644)
        except OSError as exc:
            refuse_link(path)
            raise StoreWriteError(path, exc) from None
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode) or st.st_nlink != 1:
            os.close(fd)
            raise ConfigError("has other names (hard links) or is not a regular file; delete "
                              "it", file=str(path))
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = os.read(fd, 256).decode(errors="replace").strip() or "another process"
            os.close(fd)
            raise StoreLockedError(f"{self.out} is in use by {holder}; wait for it to finish "
                                   "or use another --out") from None
        try:
            os.ftruncate(fd, 0)
            os.write(fd, f"pid {os.getpid()} on {socket.gethostname()}".encode())
        except OSError as exc:
            os.close(fd)
            raise StoreWriteError(path, exc) from None
        self._lock_fd = fd
        _HELD_LOCKS.add(fd)

    def _read_provenance(self) -> list[dict[str, Any]]:
        """The provenance entries of ``manifest.json``, oldest first (a manifest from before
        they were a list: its top level is the one entry)."""
        path = self.out / "manifest.json"
        if not os.path.lexists(path):
            return []
        manifest = read_json(path, Manifest)
        if "provenance" in manifest:
            return list(manifest["provenance"])
        return [{k: v for k, v in manifest.items() if k not in ("config", "runs_finished")}]

    def _recover(self) -> dict[str, dict[str, Any]]:
        """Finished runs (id -> record) from the run files; repairs the index. A run file that
        does not validate, or whose samples table does not, is left out with a warning: its
        run is done again, and the new file replaces it."""
        done: dict[str, dict[str, Any]] = {}
        runs = self.out / "runs"
        for path in sorted(runs.glob("*.json")):
            run_id = path.name.removesuffix(".json")
            try:
                record = read_json(path, self._record, context=self._context(run_id))
                if record["has_samples"]:
                    check_table(runs / f"{run_id}.parquet", self._record.SAMPLE_COLUMNS)
            except ConfigError as exc:
                warnings.warn(f"{exc}; left out: its run, if this batch has it, is done again",
                              LocoframeWarning, stacklevel=3)
                continue
            done[run_id] = record
        self._repair_index(done)
        return done

    def _context(self, run_id: str) -> dict[str, Any]:
        return {"run_id": run_id, "config": self.config}

    def _repair_index(self, done: dict[str, dict[str, Any]]) -> None:
        """Rewrite the index from the records, in the order its lines list them (the order
        the runs finished), records without a line at the end."""
        index = self.out / "index.jsonl"
        try:
            old = read_bytes(index)
        except FileNotFoundError:
            old = b""
        lines = old.decode(errors="replace").split("\n")
        order: dict[str, None] = {}
        for i, line in enumerate(lines):
            if not line:
                continue
            try:
                run_id = json.loads(line)["run_id"]
                if not isinstance(run_id, str):
                    raise TypeError(run_id)
            except (ValueError, KeyError, TypeError):
                what = ("a torn last line (interrupted write)" if i == len(lines) - 1 else
                        f"line {i + 1} is corrupt ({line[:60]!r})")
                warnings.warn(f"{index}: {what}; rebuilt from runs/", LocoframeWarning,
                              stacklevel=4)
                continue
            if run_id in done:
                order[run_id] = None
        order.update(dict.fromkeys(done))
        text = "".join(f"{json.dumps(json_safe(done[k]))}\n" for k in order)
        if text.encode() != old:
            write_atomic(index, text)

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
        """Write one finished run: samples, then the record, then its index line. The record
        must validate as the store's record model (what is written can be read back)."""
        if run_id in self._done:
            raise LocoframeError(f"run {run_id} is already in {self.out}")
        text = json.dumps(json_safe({"run_id": run_id, **record,
                                     "has_samples": samples is not None}))
        stored = json.loads(text)
        self._record.model_validate(stored, context=self._context(run_id))
        runs = self.out / "runs"  # ids may hold dots (gait names): no with_suffix here
        if samples is not None:
            write_table(runs / f"{run_id}.parquet", samples)
        write_atomic(runs / f"{run_id}.json", text)
        append_line(self.out / "index.jsonl", text)
        self._done[run_id] = stored

    def samples(self, run_id: str) -> pd.DataFrame | None:
        """The samples table of one run, if it has one."""
        if not self._done[run_id]["has_samples"]:
            return None
        path = self.out / "runs" / f"{run_id}.parquet"
        try:
            return read_table(path, self._record.SAMPLE_COLUMNS)
        except ConfigError as exc:
            raise ConfigError(f"{exc.reason}; delete it and runs/{run_id}.json, then rerun the "
                              "same command to do the run again", file=str(path)) from None

    def manifest(self) -> dict[str, Any]:
        """The latest provenance entry of ``manifest.json`` (versions, engine, executor)."""
        return dict(self._provenance[-1]) if self._provenance else {}

    def set_config(self, key: str, value: Any) -> None:
        """Change one key of the configuration (a count a resume may change) in
        ``config.json``."""
        self.config[key] = value
        write_atomic(self.out / "config.json", json.dumps(json_safe(self.config), indent=2))

    def write_manifest(self, manifest: dict[str, Any]) -> None:
        """``manifest.json``: the configuration, every command's provenance (``manifest``:
        versions, engine settings, executor...) in order, the latest also at the top level,
        and the runs finished. The first call of a command appends its entry, later ones
        update it; an entry whose versions differ from an earlier one's is warned about."""
        entry = json_safe(manifest)
        if not self._entry_added:
            changes = sorted({c for old in self._provenance for c in version_changes(old, entry)})
            if changes:
                warnings.warn(f"{self.out}: runs stored there were made with other versions "
                              f"({'; '.join(changes)}): the results mix them; manifest.json "
                              "lists the versions of every command", LocoframeWarning,
                              stacklevel=2)
            self._provenance.append(entry)
            self._entry_added = True
        self._provenance[-1] = entry
        write_atomic(self.out / "manifest.json", json.dumps(json_safe(
            {"config": self.config, **entry, "provenance": self._provenance,
             "runs_finished": len(self._done)}), indent=2))


#: Sub-folders whose entries are checked for links when a store opens, besides the folder's
#: own: the runs and the report's figures.
CHECKED = ("runs", "report_files")

