"""Plugins cannot take the program down (docs/security.md): one that exits or raises
KeyboardInterrupt at import or in a hook is listed as broken and the rest keeps working; an
engine plugin is imported only when its backend is used, so one that hangs at import holds up
only the commands that use it, and the user's Ctrl-C still ends those."""

from __future__ import annotations

import importlib.metadata as md
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from locoframe.controllers.sine import SineController
from locoframe.errors import BrokenPluginError
from locoframe.registry import Registry, get_registry

TESTS = Path(__file__).resolve().parent
FIXTURES = TESTS / "plugins_fixtures"

HOOK = ("from locoframe.hookspecs import hookimpl\n\n"
        "@hookimpl\ndef locoframe_register_{}():\n    {}\n")
ENGINE = ("from locoframe.backend import Backend\nfrom locoframe.hookspecs import hookimpl\n\n"
          "Engine = type('Engine', (Backend,), {{'name': {!r}, **{{m: (lambda *a, **k: None)"
          " for m in Backend.__abstractmethods__}}}})\n\n"
          "@hookimpl\ndef locoframe_register_backends():\n    return [Engine]\n")
#: (entry-point name, module source, (kind, name) of the broken row, words of its reason).
#: ``backends.<name>`` entry points are imported only when ``<name>`` is looked up.
HOSTILE = [
    ("fixture_exit", "import sys\nsys.exit(3)\n", ("plugin", "fixture_exit"),
     ["failed to import", "SystemExit(3): the plugin called sys.exit()"]),
    ("fixture_bare_exit", "raise SystemExit\n", ("plugin", "fixture_bare_exit"),
     ["SystemExit(None)"]),
    ("fixture_interrupt", "raise KeyboardInterrupt\n", ("plugin", "fixture_interrupt"),
     ["failed to import", "KeyboardInterrupt raised by the plugin itself (no Ctrl-C"]),
    ("fixture_hook_exit", HOOK.format("controllers", "raise SystemExit(4)"),
     ("controllers", "fixture_hook_exit"), ["raised SystemExit(4)"]),
    ("fixture_hook_interrupt", HOOK.format("indicators", "raise KeyboardInterrupt"),
     ("indicators", "fixture_hook_interrupt"), ["raised KeyboardInterrupt raised by the plugin"]),
    ("backends.fixture_engine", "import sys\nsys.exit(5)\n", ("plugin", "fixture_engine"),
     ["entry point 'backends.fixture_engine'", "SystemExit(5)"]),
    ("backends.fixture_engine", HOOK.format("controllers", "return []"),
     ("plugin", "fixture_engine"), ["implements hooks other than locoframe_register_backends"]),
    ("backends.fixture_engine", ENGINE.format("other"), ("backends", "fixture_engine"),
     ["registers 'other'", "entry point backends.fixture_engine may register only "
                           "'fixture_engine'"]),
]


@pytest.mark.parametrize(("entry", "source", "row", "words"), HOSTILE,
                         ids=[f"{i}-{h[0]}" for i, h in enumerate(HOSTILE)])
def test_a_plugin_that_exits_or_interrupts_is_broken(tmp_path, monkeypatch, entry, source, row,
                                                     words) -> None:
    module = f"lf_hostile_{tmp_path.name}"
    (tmp_path / f"{module}.py").write_text(source)
    monkeypatch.syspath_prepend(str(tmp_path))
    reg = Registry(load_entry_points=False)
    reg.add_entry_points([md.EntryPoint(entry, module, "locoframe")])
    engine = entry.startswith("backends.")
    assert not engine or module not in sys.modules  # imported when the backend is asked for
    kind, name = row
    with pytest.raises(BrokenPluginError, match=f"^plugin {name!r} is broken: "):
        reg.get("backends" if engine else "indicators" if kind == "plugin" else kind, name)
    (broken,) = [b for b in reg.broken() if (b.kind, b.name) == row]
    for word in words:
        assert word in broken.error, (word, broken.error)
    assert reg.get("controllers", "sine") is SineController  # the rest keeps working


def _env(*dists: str, **extra: str) -> dict[str, str]:
    """The environment of a ``locoframe`` whose plugins include the fixture ``dists``."""
    path = [*(str(FIXTURES / d) for d in dists), str(TESTS),
            *filter(None, [os.environ.get("PYTHONPATH")])]
    return {**os.environ, "PYTHONPATH": os.pathsep.join(path), **extra}


def test_command_line_lists_plugins_that_exit_or_interrupt() -> None:
    env = _env("hostile_dists")
    out = subprocess.run([sys.executable, "-m", "locoframe", "plugins", "--json"],
                         capture_output=True, text=True, env=env, timeout=120)
    assert out.returncode == 0 and "Traceback" not in out.stderr, out.stderr
    broken = {r["name"]: r for r in json.loads(out.stdout)["broken"]}
    assert "SystemExit(3)" in broken["fixture_exits"]["error"]
    assert "KeyboardInterrupt raised by the plugin" in broken["fixture_interrupts"]["error"]
    assert {broken[n]["distribution"] for n in ("fixture_exits", "fixture_interrupts")} == {
        "locoframe-fixture-hostile"}
    assert {r["name"] for r in json.loads(out.stdout)["backends"]} == set(
        get_registry().classes("backends"))


#: Runs the command line, then prints which engine modules it imported (as JSON, last line).
PROBE = ("import atexit, json, sys\n"
         "atexit.register(lambda: print(json.dumps(sorted(m for m in sys.modules if m in "
         "('mujoco', 'pybullet', 'dartpy', 'plugins_fixtures.sleeps_on_import')))))\n"
         "from locoframe.cli import main\nmain(sys.argv[1:])\n")


def _default_sigint() -> None:
    """In the child: SIGINT as a terminal gives it (a test runner may have it ignored)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                    reason="the command runs on MuJoCo")
def test_an_engine_plugin_that_hangs_holds_up_only_its_commands(tmp_path) -> None:
    sleeping = tmp_path / "sleeping"
    env = _env("sleepy_dists", LOCOFRAME_FIXTURE_SLEEPING=str(sleeping))
    start = time.monotonic()
    out = subprocess.run([sys.executable, "-c", PROBE, "stand", "--backend", "mujoco",
                          "--duration", "0.1", "--json"], capture_output=True, text=True,
                         env=env, timeout=60)
    assert out.returncode == 0, out.stderr
    assert time.monotonic() - start < 30
    assert json.loads(out.stdout.splitlines()[-1]) == ["mujoco"]  # no other engine, no sleeper
    assert not sleeping.exists()
    # the command that uses it waits (nothing in-process can stop an import); Ctrl-C ends it
    proc = subprocess.Popen([sys.executable, "-m", "locoframe", "stand", "--backend",
                             "fixture_sleepy"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=env, preexec_fn=_default_sigint)
    try:
        deadline = time.monotonic() + 60
        while not sleeping.exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert sleeping.exists() and proc.poll() is None
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=20)
    finally:
        proc.kill()
        proc.wait()
    assert proc.returncode in (-signal.SIGINT, 130), err
    assert "is broken" not in err  # the user's Ctrl-C is not the plugin's fault
