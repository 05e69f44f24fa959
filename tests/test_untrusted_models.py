"""Untrusted models and user files (docs/security.md): ``robot init`` copies only the model's own
files, writes names that cannot inject TOML keys or Python code, and never overwrites a user's
files; ``pick`` never replaces a gait file without ``--force``.

The models are the small biped of ``tests/model/lf_test_models.py``, written into ``tmp_path``
with one file reference changed. Files outside the model's folder hold a marker that must
never appear under anything locoframe wrote.
"""

from __future__ import annotations

import ast
import os
import sys
from pathlib import Path

import pytest

from locoframe import cli
from locoframe.config import load_toml
from locoframe.errors import ConfigError, ModelLoadError
from locoframe.model import read_model
from locoframe.model.assets import AssetRoots
from locoframe.registry import get_registry

sys.path.insert(0, str(Path(__file__).parent / "model"))
from lf_test_models import biped_mjcf, biped_urdf, box_stl

MARKER = b"LOCOFRAME-OUTSIDE-MARKER-5d1e7b"


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("LOCOFRAME_CACHE", str(tmp_path / "cache"))


def run_cli(capsys, *args: str) -> tuple[int, list[str]]:
    """``locoframe ARGS`` in this process: its exit status and its stderr lines."""
    with pytest.raises(SystemExit) as exc:
        cli.main([str(a) for a in args])
    return exc.value.code, capsys.readouterr().err.splitlines()


def outside_files(tmp_path: Path) -> Path:
    """``tmp_path/outside``: a valid STL, a "PNG" and an MJCF fragment, each with MARKER."""
    out = tmp_path / "outside"
    out.mkdir()
    stl = box_stl(out / "secret.stl", (0.1, 0.06, 0.02))
    stl.write_bytes(MARKER.ljust(80, b" ") + stl.read_bytes()[80:])  # the binary STL header
    (out / "secret.png").write_bytes(MARKER)
    (out / "secret.xml").write_text(f'<mujoco><custom><text name="{MARKER.decode()}" '
                                    f'data="{MARKER.decode()}"/></custom></mujoco>')
    return out


def urdf(src: Path, *, mesh: str | None = None, meshdir: str | None = None,
         visual: str | None = None, texture: str | None = None,
         material: str | None = None) -> Path:
    """The biped URDF in ``src``: feet of mesh ``mesh``, a visual mesh or a texture on the
    torso, a top-level material with a texture."""
    path = biped_urdf(src / "b.urdf", foot="mesh" if mesh else "box", mesh=mesh,
                      meshdir=meshdir)
    extra = ""
    if visual:
        extra += f'<visual><geometry><mesh filename="{visual}"/></geometry></visual>'
    if texture:
        extra += ('<visual><geometry><box size="0.1 0.1 0.1"/></geometry><material name="m">'
                  f'<texture filename="{texture}"/></material></visual>')
    text = path.read_text().replace('<link name="torso">', f'<link name="torso">{extra}')
    if material:
        text = text.replace('<robot name="b">', '<robot name="b"><material name="skin">'
                            f'<texture filename="{material}"/></material>')
    path.write_text(text)
    return path


def mjcf(src: Path, *, compiler: str = "", extra: str = "") -> Path:
    """The biped MJCF in ``src`` with ``compiler`` attributes and ``extra`` top-level XML."""
    path = biped_mjcf(src / "b.xml")
    path.write_text(path.read_text().replace(
        '<compiler angle="degree"/>', f'<compiler angle="degree" {compiler}/>\n  {extra}'))
    return path


def _symlink(src: Path, name: str, target: Path) -> str:
    (src / name).parent.mkdir(parents=True, exist_ok=True)
    (src / name).symlink_to(target)
    return name


#: id -> (build(src, outside) -> (model, element named in the error, path named in it)).
#: Each reference leads outside the model's folder ``src``.
OUTSIDE = {
    "urdf-absolute": lambda s, o: (urdf(s, mesh=f"{o}/secret.stl"), "<mesh filename>",
                                   f"{o}/secret.stl"),
    "urdf-dotdot": lambda s, o: (urdf(s, mesh="../outside/secret.stl"), "<mesh filename>",
                                 "../outside/secret.stl"),
    "urdf-file-uri": lambda s, o: (urdf(s, mesh=f"file://{o}/secret.stl"), "<mesh filename>",
                                   f"file://{o}/secret.stl"),
    "urdf-symlink": lambda s, o: (urdf(s, mesh=_symlink(s, "meshes/sole.stl",
                                                        o / "secret.stl")),
                                  "<mesh filename>", "meshes/sole.stl"),
    "urdf-meshdir": lambda s, o: (urdf(s, mesh="secret.stl", meshdir="../outside"),
                                  "<mesh filename>", "secret.stl"),
    "urdf-package-not-ros": lambda s, o: (urdf(s, mesh="package://outside/secret.stl"),
                                          "<mesh filename>", "package://outside/secret.stl"),
    "urdf-texture": lambda s, o: (urdf(s, texture="../outside/secret.png"),
                                  "<texture filename>", "../outside/secret.png"),
    "urdf-material": lambda s, o: (urdf(s, material=f"{o}/secret.png"), "<texture filename>",
                                   f"{o}/secret.png"),
    "urdf-visual-mesh": lambda s, o: (urdf(s, visual=f"{o}/secret.stl"), "<mesh filename>",
                                      f"{o}/secret.stl"),
    "mjcf-mesh-absolute": lambda s, o: (
        mjcf(s, extra=f'<asset><mesh name="extra" file="{o}/secret.stl"/></asset>'),
        "<mesh file>", f"{o}/secret.stl"),
    "mjcf-include": lambda s, o: (mjcf(s, extra='<include file="../outside/secret.xml"/>'),
                                  "<include file>", "../outside/secret.xml"),
    "mjcf-texturedir": lambda s, o: (
        mjcf(s, compiler='texturedir="../outside"',
             extra='<asset><texture name="t" type="2d" file="secret.png"/></asset>'),
        "<texture file>", "../outside/secret.png"),
    "mjcf-meshdir-absolute": lambda s, o: (
        mjcf(s, compiler=f'meshdir="{o}"',
             extra='<asset><mesh name="extra" file="secret.stl"/></asset>'),
        "<mesh file>", f"{o}/secret.stl"),
    "mjcf-cube-face": lambda s, o: (
        mjcf(s, extra=f'<asset><texture name="sky" type="skybox" fileright="{o}/secret.png"/>'
                      "</asset>"), "<texture fileright>", f"{o}/secret.png"),
    "mjcf-symlink": lambda s, o: (
        mjcf(s, extra=f'<asset><texture name="t" type="2d" file='
                      f'"{_symlink(s, "tex.png", o / "secret.png")}"/></asset>'),
        "<texture file>", "tex.png"),
}

#: References to /proc (never allowed here: no --asset-root variant).
PROC = {
    "urdf-visual-proc": lambda s, o: (urdf(s, visual="/proc/self/environ"), "<mesh filename>",
                                      "/proc/self/environ"),
    "urdf-texture-proc": lambda s, o: (urdf(s, texture="../" * 30 + "proc/self/environ"),
                                       "<texture filename>", "proc/self/environ"),
    "mjcf-mesh-proc": lambda s, o: (
        mjcf(s, extra='<asset><mesh name="extra" file="/proc/self/environ"/></asset>'),
        "<mesh file>", "/proc/self/environ"),
    "mjcf-include-proc": lambda s, o: (mjcf(s, extra='<include file="/proc/self/environ"/>'),
                                       "<include file>", "/proc/self/environ"),
}


def _marker_under(folder: Path, skip: Path) -> list[Path]:
    return [p for p in folder.rglob("*") if p.is_file() and not p.is_symlink()
            and skip not in p.parents and MARKER in p.read_bytes()]


@pytest.mark.parametrize("case", sorted({**OUTSIDE, **PROC}))
def test_a_file_outside_the_model_is_refused(tmp_path, capsys, case) -> None:
    """Exit 2, one line naming the element and the path as written, nothing written, the
    marker nowhere outside ``outside/``."""
    outside = outside_files(tmp_path)
    (tmp_path / "src").mkdir()
    model, element, ref = {**OUTSIDE, **PROC}[case](tmp_path / "src", outside)
    code, err = run_cli(capsys, "robot", "init", model, "--out", tmp_path / "out",
                        "--no-verify")
    assert code == 2, err
    assert len(err) == 1 and err[0].startswith("locoframe: error: "), err
    assert element in err[0] and ref in err[0] and ", outside " in err[0], err
    assert not (tmp_path / "out").exists()
    assert _marker_under(tmp_path, outside) == []


@pytest.mark.parametrize("case", sorted(OUTSIDE))
def test_asset_root_allows_the_folder(tmp_path, capsys, case) -> None:
    """``--asset-root outside``: the file is copied into the package, and the package's model
    names only files inside the package (robot init's own check passes on it, and the
    engine file of a URDF names the package's meshes)."""
    outside = outside_files(tmp_path)
    (tmp_path / "src").mkdir()
    model, _, _ = OUTSIDE[case](tmp_path / "src", outside)
    code, err = run_cli(capsys, "robot", "init", model, "--out", tmp_path / "out",
                        "--no-verify", "--asset-root", outside)
    assert code == 0, err
    assert _marker_under(tmp_path / "out", outside) != []  # the copy holds the outside file
    _assert_self_contained(tmp_path / "out" / "locoframe_robot_b" / "model" / model.name)


def _assert_self_contained(copy: Path) -> None:
    from locoframe.model.engine_file import engine_urdf
    from locoframe.robot_package import plan_model_copy

    roots = AssetRoots.of(copy)
    model = read_model(copy, roots)
    assert plan_model_copy(model, roots, visual_meshes=True).files.keys() <= {
        p.resolve() for p in (copy.parent / "meshes").glob("*")}
    if model.format == "urdf":
        import xml.etree.ElementTree as ET

        engine = ET.parse(engine_urdf(model)).getroot()
        for el in engine.iter():  # the engine file lies elsewhere: only absolute names
            if "filename" in el.attrib:
                assert Path(el.get("filename")).is_relative_to(copy.parent.resolve()), el.tag


def test_package_paths_stay_in_their_ros_package(tmp_path, capsys) -> None:
    """A ``package://pkg/...`` path may use the package's folder if it is a ROS package (has a
    package.xml), and nothing outside that folder."""
    outside = outside_files(tmp_path)
    (outside / "package.xml").write_text("<package/>")
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "elsewhere" / "secret.stl").write_bytes((outside / "secret.stl").read_bytes())
    (tmp_path / "src").mkdir()
    ref = "package://outside/../elsewhere/secret.stl"
    code, err = run_cli(capsys, "robot", "init", urdf(tmp_path / "src", mesh=ref), "--out",
                        tmp_path / "out", "--no-verify")
    assert code == 2 and len(err) == 1 and ref in err[0] and ", outside " in err[0], err
    assert not (tmp_path / "out").exists()
    code, err = run_cli(capsys, "robot", "init",
                        urdf(tmp_path / "src", mesh="package://outside/secret.stl"), "--out",
                        tmp_path / "out", "--no-verify")
    assert code == 0, err
    assert _marker_under(tmp_path / "out", outside) != []


#: id -> the MJCF files (name -> text); b.xml is the model.
CYCLES = {
    "self": {"b.xml": '<include file="b.xml"/>'},
    "two-files": {"b.xml": '<include file="c.xml"/>',
                  "c.xml": '<mujoco><include file="b.xml"/></mujoco>'},
    "three-files": {"b.xml": '<include file="c.xml"/>',
                    "c.xml": '<mujoco><include file="d.xml"/></mujoco>',
                    "d.xml": '<mujoco><default><include file="c.xml"/></default></mujoco>'},
}


@pytest.mark.parametrize("case", sorted(CYCLES))
def test_an_mjcf_that_includes_itself_is_an_error(tmp_path, capsys, case) -> None:
    src = tmp_path / "src"
    src.mkdir()
    for name, text in CYCLES[case].items():
        if name == "b.xml":
            mjcf(src, extra=text)
        else:
            (src / name).write_text(text)
    with pytest.raises(ModelLoadError, match="includes itself"):
        read_model(src / "b.xml")
    code, err = run_cli(capsys, "robot", "init", src / "b.xml", "--out", tmp_path / "out",
                        "--no-verify")
    assert code == 2 and len(err) == 1 and "may not form a cycle" in err[0], err
    assert not (tmp_path / "out").exists()
    # not a cycle: one file included in two places
    (src / "d.xml").write_text('<mujoco><default class="x"/></mujoco>')
    model = mjcf(src, extra='<include file="d.xml"/><default><include file="d.xml"/></default>')
    assert read_model(model).format == "mjcf"


#: A name holding what could end a TOML string or line, start a table or set a key.
HOSTILE = 'q"\nhacked = 1\n[x]\r\ny = "2" ]=\\u0041 #\x7f'
SPEC_KEYS = {"name", "description", "model", "torso_link", "cpg_network", "fall", "feet", "engines",
             "standing", "joints"}


def _xml_attr(text: str) -> str:
    return (text.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")
            .replace("\n", "&#10;").replace("\r", "&#13;"))


@pytest.mark.parametrize("where", ["model", "--name"])
def test_hostile_names_stay_values(tmp_path, capsys, where) -> None:
    """Model, robot, link, joint and mesh file names (or ``--name``) holding ``"``, newlines,
    ``]`` and ``=``: robot.toml and pyproject.toml parse with the right keys only, each name
    read back as written; plugin.py defines only its hook; the package's spec loads."""
    from locoframe.robot import load_robot

    src = tmp_path / "src"
    (src / "meshes").mkdir(parents=True)
    box_stl(src / "meshes" / f"{HOSTILE.replace(chr(0x7f), '')}.stl")
    path = urdf(src, mesh=f"meshes/{_xml_attr(HOSTILE.replace(chr(0x7f), ''))}.stl")
    knee = ('<child link="l_knee_link"/><origin xyz="0 0 -0.12"/><axis xyz="0 1 0"/>'
            '<limit lower="-1.5" upper="1.5" effort="4"')
    assert knee in path.read_text()
    path.write_text(path.read_text().replace(knee, knee.replace(' effort="4"', ""))
                    .replace("l_knee", _xml_attr(f"l_knee{HOSTILE}"))
                    .replace('"torso"', f'"{_xml_attr(f"torso{HOSTILE}")}"')
                    .replace('<robot name="b">', f'<robot name="{_xml_attr(HOSTILE)}">'))
    model = src / f"{HOSTILE.replace(chr(0x7f), '')}.urdf"
    path.rename(model)
    args = ["--name", HOSTILE] if where == "--name" else []
    code, err = run_cli(capsys, "robot", "init", model, "--out", tmp_path / "out",
                        "--no-verify", *args)
    assert code == 0, err
    (pkg,) = [p for p in (tmp_path / "out").iterdir() if p.is_dir()]
    spec = load_toml(pkg / "robot.toml")
    assert set(spec) == SPEC_KEYS
    assert spec["torso_link"] == f"torso{HOSTILE}"
    assert spec["joints"]["l_knee"]["joint"] == f"l_knee{HOSTILE}"
    assert HOSTILE in spec["description"]
    assert spec["name"].replace("_", "").isalnum()
    assert pkg.name == f"locoframe_robot_{spec['name']}"
    for table in spec["joints"].values():
        assert set(table) == {"joint", "sign", "kp", "kd", "torque_limit", "velocity_limit"}
    py = load_toml(tmp_path / "out" / "pyproject.toml")
    assert set(py) == {"build-system", "project", "tool"}
    assert py["project"]["entry-points"]["locoframe"] == {spec["name"]: f"{pkg.name}.plugin"}
    assert pkg.name.isidentifier()
    tree = ast.parse((pkg / "plugin.py").read_text())
    assert [type(n).__name__ for n in tree.body] == ["Expr", "ImportFrom", "ImportFrom",
                                                     "FunctionDef"]
    ast.parse((pkg / "__init__.py").read_text())
    names = [p.name for p in pkg.rglob("*")]
    assert all("\n" not in n and '"' not in n and "]" not in n for n in names), names
    robot = load_robot(pkg / "robot.toml")
    assert robot.spec.torso_link == f"torso{HOSTILE}"
    assert robot.joint_names[robot.role_index["l_knee"]] == f"l_knee{HOSTILE}"


def _model(tmp_path: Path) -> Path:
    (tmp_path / "src").mkdir(exist_ok=True)
    return biped_urdf(tmp_path / "src" / "b.urdf")


#: Files a user already has in --out (path -> text).
USER_FILES = {
    "pyproject": {"pyproject.toml": "mine\n"},
    "readme-and-plugin": {"locoframe_robot_b/README.md": "my notes\n",
                          "locoframe_robot_b/plugin.py": "print('mine')\n"},
    "unrelated": {"notes.txt": "keep me\n"},
    "hidden": {".git/HEAD": "ref\n"},
}


@pytest.mark.parametrize("case", sorted(USER_FILES))
def test_a_non_empty_out_is_refused_unless_force(tmp_path, capsys, case) -> None:
    model = _model(tmp_path)
    out = tmp_path / "out"
    for name, text in USER_FILES[case].items():
        (out / name).parent.mkdir(parents=True, exist_ok=True)
        (out / name).write_text(text)
    before = sorted(p.relative_to(out) for p in out.rglob("*"))
    code, err = run_cli(capsys, "robot", "init", model, "--out", out, "--no-verify")
    assert code == 2 and len(err) == 1 and "not empty" in err[0] and "--force" in err[0], err
    assert sorted(p.relative_to(out) for p in out.rglob("*")) == before
    assert all((out / n).read_text() == t for n, t in USER_FILES[case].items())
    code, err = run_cli(capsys, "robot", "init", model, "--out", out, "--no-verify", "--force")
    assert code == 0, err
    assert set(load_toml(out / "locoframe_robot_b" / "robot.toml")) == SPEC_KEYS
    for name, text in USER_FILES[case].items():  # files robot init does not write are kept
        if name not in ("pyproject.toml", "locoframe_robot_b/README.md",
                        "locoframe_robot_b/plugin.py"):
            assert (out / name).read_text() == text


def test_out_that_is_a_file_is_refused(tmp_path, capsys) -> None:
    (tmp_path / "out").write_text("mine\n")
    code, err = run_cli(capsys, "robot", "init", _model(tmp_path), "--out", tmp_path / "out",
                        "--no-verify", "--force")
    assert code == 2 and len(err) == 1 and "is a file; expected a folder" in err[0], err
    assert (tmp_path / "out").read_text() == "mine\n"


@pytest.mark.parametrize("link", ["pyproject.toml", "locoframe_robot_b"])
def test_force_never_writes_through_a_symlink(tmp_path, capsys, link) -> None:
    """``--force`` replaces a symlinked file by the package's own and refuses a symlinked
    package folder; the link's target is untouched either way."""
    target = tmp_path / "target"
    if link == "pyproject.toml":
        target.write_text("theirs\n")
    else:
        target.mkdir()
    out = tmp_path / "out"
    out.mkdir()
    (out / link).symlink_to(target)
    code, err = run_cli(capsys, "robot", "init", _model(tmp_path), "--out", out,
                        "--no-verify", "--force")
    if link == "pyproject.toml":
        assert code == 0, err
        assert target.read_text() == "theirs\n" and not (out / link).is_symlink()
    else:
        assert code == 2 and len(err) == 1 and "symlink" in err[0], err
        assert list(target.iterdir()) == [] and [p.name for p in out.iterdir()] == [link]


@pytest.mark.parametrize("existing", [False, True])
def test_a_failed_write_removes_what_it_created(tmp_path, existing) -> None:
    """A write that fails part-way (here: a licence file that is not there) is one error and
    removes only what this call created: a folder it made is gone, an empty folder that was
    there stays, empty."""
    from locoframe.robot_init import draft, write_package

    out = tmp_path / "a" / "out"
    if existing:
        out.mkdir(parents=True)
    with pytest.raises(ConfigError, match="cannot write the package"):
        write_package(draft(_model(tmp_path)), out, license_file=tmp_path / "missing")
    if existing:
        assert list(out.iterdir()) == []
    else:
        assert not (tmp_path / "a").exists()


needs_mujoco = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                  reason="the search runs on MuJoCo")


@pytest.fixture(scope="module")
def search(tmp_path_factory) -> Path:
    """A tiny finished search on the HOAP-2 (one iteration of four particles, 0.3 s, one of
    them the robust gait, which walks the re-check's 0.5 s)."""
    from locoframe.experiments.gait_search import run_search
    from locoframe.robot import load_robot
    from locoframe.session import resolve_gait

    robust = resolve_gait(load_robot(get_registry().robot_path("hoap2")),
                          "robust-0.75hz")[1].to_vector()
    out = tmp_path_factory.mktemp("search") / "s"
    run_search(out, iterations=1, frequency=0.75, initial=[robust], particles=4,
               horizon_s=0.3, workers=1, seed=3, quiet=True)
    return out


@needs_mujoco
@pytest.mark.parametrize("case", ["out-file", "default-file", "dangling-symlink"])
def test_pick_does_not_replace_a_gait_file_unless_force(search, tmp_path, capsys,
                                                        case) -> None:
    target = tmp_path / "g.toml" if case != "default-file" else search / "picked-0.5s.toml"
    if case == "dangling-symlink":
        target.symlink_to(tmp_path / "nowhere")
    else:
        target.write_text("mine\n")
    args = ["pick", search, "--duration", "0.5", "--top", "4", "--workers", "1"]
    if case != "default-file":
        args += ["--out", target]
    code, err = run_cli(capsys, *args)
    assert code == 2 and len(err) == 1 and "exists" in err[0] and "--force" in err[0], err
    assert os.path.lexists(target)
    if case == "dangling-symlink":
        assert target.is_symlink() and not (tmp_path / "nowhere").exists()
    else:
        assert target.read_text() == "mine\n"
    code, err = run_cli(capsys, *args, "--force")
    assert code == 0, err
    assert not target.is_symlink() and not (tmp_path / "nowhere").exists()
    assert "frequency_hz" in target.read_text()
    target.unlink()


#: Strings that could end a TOML string or line, start a table, set a key or be invalid TOML.
TEXTS = {
    "quote-newline-table": HOSTILE,
    "control-chars": "".join(chr(c) for c in range(0x20)) + "\x7f",
    "backslashes": "\\\\n \\u0041 \\",
    "non-ascii": "Ünïcode ✓ 𝄞 (astral)",
    "brackets-equals": "]]\n[[feet]]\nside = 'x'",
    "triple-quotes": '"""\n\'\'\'',
}


@pytest.mark.parametrize("case", sorted(TEXTS))
def test_toml_text_keeps_any_text_one_value(tmp_path, case) -> None:
    """A key and a value of any text, and a comment: the file holds exactly that one pair."""
    from locoframe.toml_text import toml_comment, toml_pair

    text = TEXTS[case]
    (tmp_path / "a.toml").write_text(f"{toml_comment(text)}\n{toml_pair(text, text)}\n"
                                     f"{toml_pair('k', [text, 1, 2.5, True])}\n")
    assert load_toml(tmp_path / "a.toml") == {text: text, "k": [text, 1, 2.5, True]}


def test_a_gait_name_stays_a_value(tmp_path) -> None:
    """``pick --name`` becomes the gait's name: written as one value, read back as given."""
    from locoframe.controllers.sine_gait import load_gait
    from locoframe.experiments.gait_search import write_gait
    from locoframe.robot import load_robot
    from locoframe.session import resolve_gait

    robot = load_robot(get_registry().robot_path("hoap2"))
    gait = resolve_gait(robot, "robust-0.75hz")[1].model_copy(update={"name": HOSTILE})
    write_gait(tmp_path / "g.toml", gait, HOSTILE)
    assert set(load_toml(tmp_path / "g.toml")) == {"name", "description", "frequency_hz",
                                                  "startup_s", "torso_pitch_rad", "hip_roll",
                                                  "hip_pitch", "knee", "ankle_pitch"}
    assert load_gait(tmp_path / "g.toml").name == HOSTILE


def test_asset_root_must_be_a_folder(tmp_path, capsys) -> None:
    code, err = run_cli(capsys, "robot", "init", _model(tmp_path), "--out", tmp_path / "out",
                        "--no-verify", "--asset-root", tmp_path / "missing")
    assert code == 2 and len(err) == 1, err
    assert f"field 'asset_root': '{tmp_path / 'missing'}' is not a folder" in err[0], err
    assert not (tmp_path / "out").exists()


def test_joints_whose_names_give_one_key_keep_a_role_each(tmp_path) -> None:
    """``arm-1``, ``arm_1`` and ``Arm 1`` all sanitise to ``arm_1``: three roles, not one
    (arms heavy enough that robot init keeps their joints, docs/robots.md §2)."""
    from locoframe.robot_init import draft

    path = _model(tmp_path)
    arms = "".join(
        f'<link name="arm{k}"><inertial><mass value="0.2"/><inertia ixx="1e-6" iyy="1e-6" '
        f'izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link><joint name="{name}" '
        f'type="revolute"><parent link="torso"/><child link="arm{k}"/><axis xyz="0 1 0"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        for k, name in enumerate(["arm-1", "arm_1", "Arm 1"]))
    path.write_text(path.read_text().replace("</robot>", f"{arms}</robot>"))
    roles = draft(path).roles
    assert {r: v["joint"] for r, v in roles.items() if r.startswith("arm")} == {
        "arm_1": "arm-1", "arm_1_2": "arm_1", "arm_1_3": "Arm 1"}
