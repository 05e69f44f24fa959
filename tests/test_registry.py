"""Plugin discovery: built-ins through the same hooks, duplicates and unknown names, and broken
plugins (listed with the reason, never blocking the others; tests/plugins_fixtures/)."""

from __future__ import annotations

import importlib.metadata as md
import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from locoframe.backend import Backend
from locoframe.controllers.sine import SineController
from locoframe.errors import (
    BrokenPluginError,
    DuplicateNameError,
    EngineNotInstalledError,
    LocoframeError,
    UnknownNameError,
)
from locoframe.hookspecs import hookimpl
from locoframe.perturbations.push import RandomPush
from locoframe.registry import KINDS, Registry, get_registry

ROOT = Path(__file__).resolve().parents[1]
TESTS = ROOT / "tests"
#: Fake installed distributions whose entry points name modules of tests/plugins_fixtures/.
FIXTURE_DISTS = TESTS / "plugins_fixtures" / "dists"
BROKEN_DIST = "locoframe-fixture-broken"


class _A(SineController):
    name = "sine"


class _Plugin:
    @hookimpl
    def locoframe_register_controllers(self):
        return [_A]


def test_duplicate_of_a_builtin_is_broken_and_the_builtin_kept() -> None:
    reg = Registry(load_entry_points=False)
    reg.pm.register(_Plugin())
    assert reg.classes("controllers")["sine"] is SineController
    assert reg.get("controllers", "sine") is SineController
    (row,) = [b for b in reg.broken() if b.name == "sine"]
    assert row.kind == "controllers" and row.duplicate
    assert "SineController" in row.error and "_A" in row.error and "built-in" in row.error


def test_unknown_name_lists_known_and_closest() -> None:
    reg = Registry(load_entry_points=False)
    with pytest.raises(UnknownNameError) as exc:
        reg.get("controllers", "sinus")
    assert "sine" in exc.value.known and "Did you mean 'sine'" in str(exc.value)


def test_missing_backend_plugin_names_the_package() -> None:
    reg = Registry(load_entry_points=False)  # as if no backend distribution were installed
    with pytest.raises(EngineNotInstalledError, match="locoframe-mujoco"):
        reg.get("backends", "mujoco")


def test_builtins_registered_like_plugins() -> None:
    reg = Registry(load_entry_points=False)
    assert "sine" in reg.classes("controllers")
    assert "hoap2" in reg.robots()
    assert "pso" in reg.classes("optimizers")


def test_core_imports_no_engine() -> None:
    code = ("import sys, locoframe.cli, locoframe.session, locoframe.testing.conformance;"
            "print([m for m in ('mujoco', 'pybullet', 'dartpy') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_wheel_ships_the_bundled_robot(tmp_path) -> None:
    """A plain (non-editable) install must find robots/hoap2: check the built wheel."""
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps",
                    "-q", "-w", str(tmp_path), str(ROOT)], check=True, capture_output=True)
    (wheel,) = tmp_path.glob("locoframe-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for f in ("robot.toml", "hoap2.urdf", "gaits/starter.toml", "cpg_network.toml"):
        assert f"locoframe/bundled_robots/hoap2/{f}" in names, f


# --- broken plugins -------------------------------------------------------------------------


def _fixture_entry_points() -> list[md.EntryPoint]:
    """The entry points of the fake distributions in tests/plugins_fixtures/dists/."""
    return [ep for dist in md.distributions(path=[str(FIXTURE_DISTS)])
            for ep in dist.entry_points if ep.group == "locoframe"]


@pytest.fixture
def with_fixtures(monkeypatch) -> Registry:
    """A registry of the really installed plugins plus the fixture distributions."""
    monkeypatch.syspath_prepend(str(TESTS))  # plugins_fixtures importable, as if installed
    reg = Registry()
    reg.add_entry_points(_fixture_entry_points())
    return reg


#: (kind, name, distribution) of every broken fixture -> words its reason must contain.
EXPECTED_BROKEN = {
    ("plugin", "fixture_import_error", BROKEN_DIST):
        ["failed to import", "No module named 'locoframe_fixture_no_such_engine'"],
    ("plugin", "fixture_raises", BROKEN_DIST):
        ["failed to import", "RuntimeError: fixture plugin crashes at import"],
    ("plugin", "fixture_missing", BROKEN_DIST):
        ["No module named 'plugins_fixtures.does_not_exist'"],
    ("plugin", "fixture_no_hooks", BROKEN_DIST): ["implements no locoframe hook"],
    ("plugin", "fixture_bad", BROKEN_DIST): ["locoframe_register_teleporters", "does not have"],
    ("controllers", "fixture_bad", BROKEN_DIST): ["raised RuntimeError: fixture hook fails"],
    ("indicators", "fixture_bad", BROKEN_DIST): ["OkPush", "not a list of classes"],
    ("optimizers", "fixture_bad", BROKEN_DIST): ["returned None", "not a list of classes"],
    ("perturbations", "'fixture_string'", BROKEN_DIST): ["'fixture_string' (str)", "not a class"],
    ("perturbations", "plugins_fixtures.bad_hooks.NoName", BROKEN_DIST):
        ["no string class attribute 'name' (got None)"],
    ("perturbations", "plugins_fixtures.bad_hooks.NumberName", BROKEN_DIST): ["(got 42)"],
    ("perturbations", "fixture_not_perturbation", BROKEN_DIST):
        ["not a subclass of locoframe.perturbation.Perturbation"],
    ("perturbations", "fixture_abstract", BROKEN_DIST): ["abstract", "apply, reset"],
    ("perturbations", "push", BROKEN_DIST):
        ["RandomPush (distribution 'locoframe')", "TakesPush", "built-in"],
    ("backends", "fixture_backend", BROKEN_DIST): ["not a subclass of locoframe.backend.Backend"],
    ("robots", "missing", BROKEN_DIST): ["does not load", "file not found"],
    ("robots", "fixture_invalid_robot", BROKEN_DIST): ["does not load", "field 'model'"],
    ("robots", "42", BROKEN_DIST): ["42 (int)", "not a robot spec path"],
    ("controllers", "sine", "locoframe-fixture-clash"): ["SineController", "MySine", "built-in"],
    # two plugins, neither first: both broken, each reason naming both classes and distributions
    **{("indicators", "fixture_dup", dist): [
        "DupA (distribution 'locoframe-fixture-good')",
        "DupB (distribution 'locoframe-fixture-clash')", "none is used"]
       for dist in ("locoframe-fixture-good", "locoframe-fixture-clash")},
}


def test_broken_plugins_are_listed_and_the_rest_keeps_working(with_fixtures) -> None:
    reg = with_fixtures
    broken = {(b.kind, b.name, b.distribution): b.error for b in reg.broken()}
    for key, words in EXPECTED_BROKEN.items():
        assert key in broken, key
        for word in words:
            assert word in broken[key], (key, word, broken[key])
    fixture_rows = {k for k in broken if k[2].startswith("locoframe-fixture-")}
    assert fixture_rows == set(EXPECTED_BROKEN)
    # the installed plugins and the built-ins are all still there and usable
    real = get_registry()
    for kind in KINDS:
        if kind != "robots":
            assert set(real.classes(kind)) <= set(reg.classes(kind)), kind
            for name, cls in real.classes(kind).items():
                assert reg.get(kind, name) is cls
    assert reg.robot_path("hoap2") == real.robot_path("hoap2")
    assert reg.get("controllers", "sine") is SineController
    assert reg.get("perturbations", "push") is RandomPush
    # and so are the working fixture classes, next to broken ones of the same plugin or hook
    good = reg.get("indicators", "fixture_good")  # registered by two plugins: the same class
    assert reg.distribution(good) in {("locoframe-fixture-good", "0.1.0"),
                                      ("locoframe-fixture-clash", "0.2.0")}
    assert reg.get("perturbations", "fixture_ok").__module__ == "plugins_fixtures.bad_hooks"
    assert "fixture_dup" not in reg.classes("indicators")


@pytest.mark.parametrize(("kind", "name", "error", "words"), [
    ("controllers", "fixture_bad", BrokenPluginError, "fixture hook fails"),
    ("perturbations", "fixture_abstract", BrokenPluginError, "does not implement apply, reset"),
    ("perturbations", "fixture_not_perturbation", BrokenPluginError, "not a subclass"),
    ("backends", "fixture_backend", BrokenPluginError, "not a subclass of locoframe.backend"),
    ("indicators", "fixture_dup", DuplicateNameError, "DupA"),
    ("indicators", "fixture_raises", BrokenPluginError, "crashes at import"),
    ("robots", "fixture_invalid_robot", BrokenPluginError, "field 'model'"),
    ("robots", "missing", BrokenPluginError, "file not found"),
])
def test_using_a_broken_name_says_why(with_fixtures, kind, name, error, words) -> None:
    look_up = with_fixtures.robot_path if kind == "robots" else (
        lambda n: with_fixtures.get(kind, n))
    with pytest.raises(error, match=f"^plugin {name!r} is broken: .*{words}") as exc:
        look_up(name)
    assert isinstance(exc.value, LocoframeError)  # the command line: message, exit status 2


def test_unknown_name_points_at_broken_plugins(with_fixtures) -> None:
    with pytest.raises(UnknownNameError, match=r"broken, see 'locoframe plugins': .*fixture_raises"
                       ):
        with_fixtures.get("indicators", "no_such_indicator")


def test_syntax_error_in_a_plugin_module(tmp_path, monkeypatch) -> None:
    (tmp_path / "lf_fixture_syntax.py").write_text("def locoframe_register_indicators(:\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    reg = Registry(load_entry_points=False)
    reg.add_entry_points([md.EntryPoint("fixture_syntax", "lf_fixture_syntax", "locoframe")])
    (row,) = reg.broken()
    assert (row.name, row.kind, row.distribution) == ("fixture_syntax", "plugin", "?")
    assert "failed to import: SyntaxError" in row.error
    assert reg.get("controllers", "sine") is SineController
    with pytest.raises(BrokenPluginError, match="plugin 'fixture_syntax' is broken"):
        reg.get("indicators", "fixture_syntax")


class _Robots:
    def __init__(self, *paths: Path):
        self.paths = list(paths)

    @hookimpl
    def locoframe_register_robots(self):
        return self.paths


def _robot_copy(folder: Path, name: str, *, urdf: bool = True) -> Path:
    src = ROOT / "robots" / "hoap2"
    if urdf:
        shutil.copytree(src, folder)
    else:
        folder.mkdir()
        shutil.copy(src / "robot.toml", folder)
    spec = folder / "robot.toml"
    spec.write_text(spec.read_text().replace('name = "hoap2"', f'name = "{name}"', 1))
    return spec


def test_robot_specs_checked_with_load_robot(tmp_path) -> None:
    builtin = get_registry().robot_path("hoap2")
    copy = _robot_copy(tmp_path / "copy", "hoap2")
    twin1, twin2 = (_robot_copy(tmp_path / f"twin{i}", "twin") for i in (1, 2))
    no_urdf = _robot_copy(tmp_path / "no_urdf", "no_urdf", urdf=False)
    solo = _robot_copy(tmp_path / "solo", "solo")
    reg = Registry(load_entry_points=False)
    reg.register(_Robots(copy, twin1, no_urdf), name="one", distribution="robots-one")
    reg.register(_Robots(twin2, solo, solo), name="two", distribution="robots-two")
    others = {"toddlerbot", "talos"}  # the other bundled robots
    assert {k: v for k, v in reg.robots().items() if k not in others} == {
        "hoap2": builtin, "solo": solo}  # solo twice: the same file
    assert reg.robot_distribution(solo) == ("robots-two", "?")
    broken = {(b.name, b.distribution): b.error for b in reg.broken()}
    assert set(broken) == {("hoap2", "robots-one"), ("twin", "robots-one"),
                           ("twin", "robots-two"), ("no_urdf", "robots-one")}
    assert str(copy) in broken["hoap2", "robots-one"] and "built-in" in broken["hoap2",
                                                                               "robots-one"]
    assert "hoap2.urdf' does not exist" in broken["no_urdf", "robots-one"]
    with pytest.raises(DuplicateNameError) as exc:
        reg.robot_path("twin")
    for word in (str(twin1), str(twin2), "robots-one", "robots-two"):
        assert word in str(exc.value)


def test_hooks_are_called_lazily_once_per_kind() -> None:
    calls: list[str] = []

    class Counting:
        @hookimpl
        def locoframe_register_controllers(self):
            calls.append("controllers")
            return []

        @hookimpl
        def locoframe_register_robots(self):
            calls.append("robots")
            return []

    reg = Registry(load_entry_points=False)
    reg.register(Counting())
    assert calls == []
    reg.classes("controllers")
    reg.get("controllers", "sine")
    assert calls == ["controllers"]


def _concrete_backend(**attrs):
    body = {m: (lambda *a, **k: None) for m in Backend.__abstractmethods__}
    return type("FixtureBackend", (Backend,), {**body, **attrs})


def test_plugins_json_shape_with_broken_rows(with_fixtures, monkeypatch) -> None:
    import locoframe.session

    def no_engine(cls):
        raise RuntimeError("engine library missing")

    class Flaky:
        @hookimpl
        def locoframe_register_backends(self):
            return [_concrete_backend(name="fixture_flaky", distribution="flaky",
                                      engine_version=classmethod(no_engine))]

    with_fixtures.register(Flaky(), name="flaky", distribution="flaky", version="1")
    monkeypatch.setattr(locoframe.session, "get_registry", lambda: with_fixtures)
    table = json.loads(json.dumps(locoframe.session.plugin_table()))
    assert set(table) == {*KINDS, "broken"}
    for kind in KINDS:
        extra = {"backends": {"engine_version", "capabilities"},
                 "robots": {"path"}}.get(kind, set())
        for row in table[kind]:
            # a sweepable perturbation names its level field and the level's unit
            sweep = {"level", "unit"} if kind == "perturbations" and "level" in row else set()
            assert set(row) == {"name", "distribution", "version", *extra, *sweep}, (kind, row)
    levels = {r["name"]: (r.get("level"), r.get("unit")) for r in table["perturbations"]}
    assert levels["push"] == ("force_n", "N") and levels["slope"] == ("angle_deg", "deg")
    flaky = next(r for r in table["backends"] if r["name"] == "fixture_flaky")
    assert flaky["engine_version"] == "unavailable (RuntimeError: engine library missing)"
    assert flaky["capabilities"]["world_changes"] == []  # what a Backend declares by default
    mujoco = next(r for r in table["backends"] if r["name"] == "mujoco")
    assert mujoco["capabilities"]["open_loop_rollout"] is True
    assert all(set(r) == {"name", "kind", "distribution", "error"} for r in table["broken"])
    listed = {(r["kind"], r["name"], r["distribution"]) for r in table["broken"]}
    assert set(EXPECTED_BROKEN) <= listed


def test_command_line_lists_broken_plugins_and_refuses_their_names() -> None:
    """Real entry points: the fixture distributions on PYTHONPATH, as if pip-installed."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(FIXTURE_DISTS), str(TESTS), *filter(None, [os.environ.get("PYTHONPATH")])])}

    def cli(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "locoframe", *args], capture_output=True,
                              text=True, env=env, timeout=300)

    out = cli("plugins", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert {r["name"] for r in data["backends"]} == set(get_registry().classes("backends"))
    assert "fixture_good" in {r["name"] for r in data["indicators"]}
    listed = {(r["kind"], r["name"], r["distribution"]) for r in data["broken"]}
    assert set(EXPECTED_BROKEN) <= listed
    human = cli("plugins")
    assert human.returncode == 0 and "broken" in human.stdout and "fixture hook fails" in (
        human.stdout.replace("\n", " ")), human.stderr
    use = cli("stand", "--backend", "fixture_backend", "--robot", "hoap2")
    assert use.returncode == 2 and "Traceback" not in use.stderr
    assert "plugin 'fixture_backend' is broken: class plugins_fixtures.bad_hooks.NotABackend" in (
        use.stderr)


def test_known_backend_whose_plugin_fails_to_import_names_the_package(monkeypatch) -> None:
    monkeypatch.syspath_prepend(str(TESTS))
    reg = Registry(load_entry_points=False)
    reg.add_entry_points([md.EntryPoint("mujoco", "plugins_fixtures.import_error", "locoframe")])
    with pytest.raises(EngineNotInstalledError, match=r"plugin 'mujoco' is broken: .*"
                       r"locoframe_fixture_no_such_engine.*install locoframe-mujoco"):
        reg.get("backends", "mujoco")
