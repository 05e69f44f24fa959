"""No code from data (docs/security.md): nothing locoframe reads from a folder, a model or a config
is unpickled or evaluated. A source scan of the core and the plugins for the calls that would,
and a crafted CMA-ES ``state.json`` carrying a pickle: the resume refuses it (one error line
naming the file, exit status 2) and its payload never runs."""

from __future__ import annotations

import ast
import base64
import json
import pickle
from pathlib import Path

import pytest

from locoframe import cli
from locoframe.registry import get_registry

ROOT = Path(__file__).resolve().parents[1]
#: The shipped code: the core package and each backend plugin's package (not their tests).
SOURCES = sorted([*(ROOT / "locoframe").rglob("*.py"),
                  *(p for p in (ROOT / "plugins").glob("*/locoframe_*/**/*.py"))])
#: Modules whose loading of bytes runs code they name.
UNPICKLERS = {"pickle", "cPickle", "_pickle", "cloudpickle", "dill", "marshal", "shelve",
              "joblib", "jsonpickle"}


def _offences(tree: ast.AST) -> list[str]:
    """Imports of an unpickler and calls that evaluate or unpickle, as ``line: what``."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else [
                node.module or ""]
            found += [f"{node.lineno}: import {n}" for n in names
                      if n.split(".")[0] in UNPICKLERS]
        if not isinstance(node, ast.Call):
            continue
        func = node.func
        name = func.id if isinstance(func, ast.Name) else (
            func.attr if isinstance(func, ast.Attribute) else "")
        kwargs = {k.arg: k.value for k in node.keywords}
        pickled = kwargs.get("allow_pickle")
        owner = func.value.id if isinstance(func, ast.Attribute) and isinstance(
            func.value, ast.Name) else None
        evaluates = ((name in ("eval", "exec") and isinstance(func, ast.Name))
                     or name in ("read_pickle", "unsafe_load", "full_load")
                     or (name == "load" and owner in ("yaml", "torch")))
        if evaluates:
            found.append(f"{node.lineno}: {name}()")
        elif pickled is not None and not (isinstance(pickled, ast.Constant)
                                          and pickled.value is False):
            found.append(f"{node.lineno}: {name}(allow_pickle=...)")
    return found


def test_shipped_code_never_unpickles_or_evaluates() -> None:
    assert len(SOURCES) > 50 and any("locoframe_mujoco" in str(p) for p in SOURCES)
    bad = {str(p.relative_to(ROOT)): hits for p in SOURCES
           if (hits := _offences(ast.parse(p.read_text(), str(p))))}
    assert bad == {}


class _Payload:
    """Unpickling this creates ``marker`` (``Path.touch``, pickled by reference)."""

    def __init__(self, marker: Path):
        self.marker = marker

    def __reduce__(self):
        return (Path.touch, (self.marker,))


def _b64_pickle(marker: Path) -> str:
    return base64.b64encode(pickle.dumps(_Payload(marker))).decode()


#: (id, how the stored state is altered: state, base64 pickle -> state, words of the error).
CRAFTED = [
    ("pickled strategy", lambda s, blob: {**s, "strategy": blob}, ["field 'strategy'"]),
    ("pickle as the digest", lambda s, blob: {**s, "asked_sha256": blob},
     ["field 'asked_sha256'", "asks other candidates"]),
]



def _search(out: Path, iterations: int) -> list[str]:
    return ["search", "--out", str(out), "--optimizer", "cma", "--particles", "4",
            "--iterations", str(iterations), "--duration", "0.3", "--seed", "3",
            "--executor", "serial"]


@pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                    reason="the search runs on MuJoCo")
@pytest.mark.parametrize(("alter", "words"), [c[1:] for c in CRAFTED],
                         ids=[c[0] for c in CRAFTED])
def test_crafted_cma_state_is_refused_and_runs_nothing(tmp_path, capsys, alter, words) -> None:
    out, marker = tmp_path / "search", tmp_path / "marker"
    with pytest.raises(SystemExit) as done:
        cli.main(_search(out, 1))
    assert done.value.code == 0
    state = out / "state.json"
    state.write_text(json.dumps(alter(json.loads(state.read_text()), _b64_pickle(marker))))
    capsys.readouterr()
    with pytest.raises(SystemExit) as done:
        cli.main(_search(out, 2))
    err = capsys.readouterr().err
    assert not marker.exists()
    assert done.value.code == 2
    assert err.startswith("locoframe: error: ") and err.count("\n") == 1, err
    for word in [f"file {state}", *words]:
        assert word in err, (word, err)
    assert not (out / "runs" / "i00001-p000.json").exists()  # refused before simulating
