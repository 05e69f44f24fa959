"""The force grid option, the push direction, and one small real
sweep (MuJoCo) that writes summary.json with its documented keys, success.csv with intervals,
the indicator ranking and a self-contained report.html."""

from __future__ import annotations

import argparse
import itertools
import json
import math
import re
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from locoframe.cli import main
from locoframe.cli import run as cli_run
from locoframe.commands.stability import parse_forces
from locoframe.errors import ConfigError
from locoframe.perturbations.push import RandomPush
from locoframe.registry import get_registry
from locoframe.report import write_report
from locoframe.robot import load_robot

needs_mujoco = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                  reason="the default backend (MuJoCo) is not installed")


# -- --forces --------------------------------------------------------------------------------
def test_force_grid_ranges_are_inclusive_and_exact() -> None:
    grid = parse_forces("0:5:0.1")
    assert len(grid) == 51 and grid[0] == 0.0 and grid[-1] == 5.0
    assert grid[3] == 0.3 and grid[29] == 2.9  # decimal steps: no 0.30000000000000004
    assert parse_forces("0:3:1.5") == [0.0, 1.5, 3.0]
    assert parse_forces("0:1:0.3") == [0.0, 0.3, 0.6, 0.9]  # stop not reached: not added
    assert parse_forces("0.5, 1:2:0.5") == [0.5, 1.0, 1.5, 2.0]
    assert parse_forces("0,0.5,1") == [0.0, 0.5, 1.0]


@pytest.mark.parametrize(("forces", "needle"), [
    ("", "no force levels"), ("1:0:0.5", "stop is below start"), ("0:1:0", "step must be > 0"),
    ("-1:1:1", ">= 0"), ("-1", "greater than or equal to 0"), ("nan", "finite"),
    ("inf", "finite"), ("0:inf:1", "finite"), ("0,0", "distinct"), ("0:1:0.5,1", "distinct"),
    ("0:1", "three parts"), ("a:b:c", "not numbers"), ("0:1000:0.1", "at most 1000"),
])
def test_bad_force_grids_exit_2_with_one_line(forces, needle, capsys, tmp_path) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["stability", "--out", str(tmp_path / "s"), f"--forces={forces}"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and len(err.splitlines()) == 1 and "Traceback" not in err


# -- push direction --------------------------------------------------------------------------
class _Backend:
    """Just what RandomPush uses: a torso link with a given rotation, forces recorded."""

    def __init__(self, rot: np.ndarray):
        self.rot, self.forces = rot, []

    def body_index(self, name: str) -> int:
        return 0

    def link_pose(self, body: int) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros(3), self.rot

    def apply_force(self, body: int, force: np.ndarray) -> None:
        self.forces.append(np.array(force))


def _pushes(direction: str, rot: np.ndarray) -> list[np.ndarray]:
    backend = _Backend(rot)
    push = RandomPush({"force_n": 2.0, "start_s": 0.0, "direction": direction})
    push.reset(np.random.default_rng(7), backend,
               SimpleNamespace(spec=SimpleNamespace(torso_link="torso")))
    for t in np.arange(0.0, 20.0, 0.01):
        push.apply(float(t), backend)
    return [np.array(e["force_n"]) for e in push.log()]


def test_perpendicular_pushes_are_perpendicular_to_the_torso_up_axis() -> None:
    c, s = math.cos(0.3), math.sin(0.3)
    tilted = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])  # rolled by 0.3 rad
    perp = _pushes("perpendicular", tilted)
    horiz = _pushes("horizontal", tilted)
    assert len(perp) == len(horiz) > 5
    for p, h in zip(perp, horiz, strict=True):
        assert np.linalg.norm(p) == pytest.approx(2.0)
        assert p @ tilted[:, 2] == pytest.approx(0.0, abs=1e-12)  # ⟂ the torso's up axis
        assert h[2] == 0.0  # the same angle a: h = 2 (cos a, sin a, 0), p = 2 (cos a, sin a
        np.testing.assert_allclose(p, [h[0], h[1] * c, h[1] * s], atol=1e-12)  # c, sin a s)
    # an upright torso: the two modes push alike (same random numbers)
    upright = _pushes("perpendicular", np.eye(3))
    np.testing.assert_allclose(upright, horiz, atol=1e-12)


# -- one small real sweep ----------------------------------------------------------------------
SUMMARY_KEYS = {"backend", "robot", "gait", "controller", "runs_per_level", "forces", "success",
                "success_levels", "indicator_quality"}
ROW_KEYS = {"force_n", "runs", "steps_fraction", "steps_fraction_ci", "no_fall", "no_fall_ci"}


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    status = cli_run(["stability", "--out", str(out), "--forces", "0:3:1.5", "--runs", "4",
                      "--cycles", "2", "--sample-after", "1", "--workers", "2",
                      "--indicators", "cop,com,torso_acc,gyro", "--json"])
    assert status == 0
    return out


@needs_mujoco
def test_small_sweep_writes_the_documented_summary(sweep) -> None:
    for name in ("success.csv", "samples.parquet", "spread.parquet", "indicator_quality.csv",
                 "summary.json", "report.html", "report.md", "report_files/success.png"):
        assert (sweep / name).is_file(), name
    s = json.loads((sweep / "summary.json").read_text())
    assert set(s) >= SUMMARY_KEYS
    default = load_robot(get_registry().robot_path("hoap2")).spec.default_gait
    assert (s["backend"], s["robot"], s["gait"], s["controller"]) == (
        "mujoco", "hoap2", default, "sine")
    assert s["runs_per_level"] == 4 and s["forces"] == [0.0, 1.5, 3.0]
    assert s["push_direction"] == "horizontal" and s["steps_per_run"] == 4
    assert set(s["success_levels"]) == {"0.99", "0.95", "0.9", "0.8", "0.5", "0.25"}
    for row in s["success"]:
        assert set(row) >= ROW_KEYS and row["runs"] == 4
        for key in ("steps_fraction", "no_fall"):
            lo, hi = row[f"{key}_ci"]
            assert 0 <= lo <= row[key] <= hi <= 1
    assert s["success"][0]["no_fall"] == 1.0  # no push: the default gait does not fall
    for key in ("steps_fraction", "no_fall"):  # success does not rise with force here
        curve = [row[key] for row in s["success"]]
        assert all(b <= a for a, b in itertools.pairwise(curve)), (key, curve)
    q = s["indicator_quality"]
    assert len(q) == len({(r["indicator"], r["component"], r["section"]) for r in q}) > 10
    assert [r["rank"] for r in q] == list(range(1, len(q) + 1))
    assert {"spearman_rho", "auc_within_force", "pairs_within_force"} <= set(q[0])
    success = pd.read_csv(sweep / "success.csv")
    assert {"no_fall_lo", "no_fall_hi", "steps_fraction_lo", "steps_fraction_hi"} <= set(success)
    spread = pd.read_parquet(sweep / "spread.parquet")
    assert {"force_n", "std", "std_lo", "std_hi", "n", "runs"} <= set(spread)
    records = [json.loads(p.read_text()) for p in sorted((sweep / "runs").glob("*.json"))]
    assert all(0 <= r["steps_walked"] <= 4 and "pushes" in r for r in records)
    assert any(r["pushes"] > 0 and r["push_s"] > 0 for r in records if r["force_n"] > 0)


@needs_mujoco
def test_report_is_self_contained_and_rewritten_by_the_command(sweep) -> None:
    html = (sweep / "report.html").read_text()
    assert html.count("data:image/png;base64,") >= 5  # success curve + one per indicator
    assert not re.search(r"""(src|href)=["']?(https?:|//|[^"'>]*\.png)""", html)
    assert "Table 5.1" in html and "Indicator ranking" in html and "Pushes" in html
    md = (sweep / "report.md").read_text()
    assert "report_files/success.png" in md
    (sweep / "report.html").unlink()
    assert cli_run(["report", str(sweep), "--json"]) == 0
    assert (sweep / "report.html").is_file()


def test_report_of_a_folder_without_a_sweep_is_an_error(tmp_path) -> None:
    with pytest.raises(ConfigError, match=r"summary\.json"):
        write_report(tmp_path)


# -- several sweeps side by side (part 5) ----------------------------------------------------
@needs_mujoco
def test_sweeps_side_by_side(sweep, tmp_path) -> None:
    """Two sweeps (the default gait and ``starter``, one with another force grid): one column
    each in the success-level tables and rankings, the differing setting named."""
    from locoframe.report_compare import compare, load_sweeps

    other = tmp_path / "starter"
    assert cli_run(["stability", "--out", str(other), "--forces", "0:2:2", "--runs", "3",
                    "--cycles", "2", "--sample-after", "1", "--workers", "1", "--gait",
                    "starter", "--indicators", "cop,com", "--json"]) == 0
    out = tmp_path / "cmp"
    assert cli_run(["report", str(sweep), str(other), "--out", str(out), "--json"]) == 0
    data = json.loads((out / "comparison.json").read_text())
    sweeps = load_sweeps([sweep, other])
    labels = [s["label"] for s in sweeps]
    assert len(set(labels)) == 2 and "starter" in labels[1]
    assert data == json.loads(json.dumps(compare(sweeps)))
    assert data["differ"] == ["forces", "runs_per_level"]  # same robot, cycles, push, seed
    for measure in ("steps", "no_fall"):
        table = data["success_levels"][measure]
        assert set(table) == {"0.99", "0.95", "0.9", "0.8", "0.5", "0.25"}
        for level, row in table.items():
            assert set(row) == set(labels)
            for lab, s in zip(labels, sweeps, strict=True):  # each column is its own summary's
                key = "success_levels" if measure == "steps" else "success_levels_no_fall"
                assert row[lab]["force_n"] == s[key][level]
    for lab, s in zip(labels, sweeps, strict=True):
        want = [(r["indicator"], r["component"]) for r in s["indicator_quality"][:10]]
        assert [(r["indicator"], r["component"]) for r in data["rankings"][lab]] == want
    common = {(c["indicator"], c["component"], c["section"]) for c in data["top_in_every_sweep"]}
    for s in sweeps:
        top = {(r["indicator"], r["component"], r["section"]) for r in
               s["indicator_quality"][:10]}
        assert common <= top
    html = (out / "comparison.html").read_text()
    assert "Warning: the sweeps differ in forces, runs_per_level" in html
    assert (out / "comparison_files" / "success.png").is_file()


def test_comparison_input_errors(tmp_path) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    with pytest.raises(ConfigError, match="needs --out"):
        cli_run(["report", str(tmp_path / "a"), str(tmp_path / "b")])
    with pytest.raises(ConfigError, match=r"summary\.json") as exc:
        cli_run(["report", str(tmp_path / "a"), str(tmp_path / "b"), "--out",
                 str(tmp_path / "c")])
    assert str(tmp_path / "a") in str(exc.value)
    assert not (tmp_path / "c").exists()  # nothing written before the inputs are checked
    with pytest.raises(ConfigError, match="--out is for comparing"):
        cli_run(["report", str(tmp_path / "a"), "--out", str(tmp_path / "c")])


# -- the feedback gain grid (part 4, small) ----------------------------------------------------
def test_gain_grid_parse() -> None:
    from locoframe.experiments.gain_grid import parse_gain_grid

    gl, gf = parse_gain_grid("0.001:0.01:0.0025,0.001:0.02:0.0025")
    assert gl == [0.001, 0.0035, 0.006, 0.0085] and len(gf) == 8 and gf[-1] == 0.0185
    assert parse_gain_grid("0,0.01") == ([0.0], [0.01])
    for bad, needle in (("0.01", "two items"), ("0:1:0,0", "step must be > 0"),
                        ("-1,0", ">= 0"), ("a,0", "not numbers"), ("0,nan", "finite")):
        with pytest.raises(argparse.ArgumentTypeError, match=re.escape(needle)):
            parse_gain_grid(bad)


def test_mcnemar_and_paired_bootstrap_closed_forms() -> None:
    from locoframe.analysis.success import mcnemar_exact, paired_bootstrap_diff

    assert mcnemar_exact(0, 5) == pytest.approx(2 / 32)  # 2 P(X <= 0), X ~ Bin(5, 1/2)
    assert mcnemar_exact(1, 9) == pytest.approx(2 * 11 / 1024)
    assert mcnemar_exact(4, 4) == 1.0 and mcnemar_exact(0, 0) == 1.0
    a, b = [1.0, 0.5, 0.25, 1.0], [1.0, 1.0, 0.5, 1.0]
    diff, (lo, hi) = paired_bootstrap_diff(a, b, [0, 0, 1, 1])
    assert diff == pytest.approx(0.1875) and 0 <= lo <= diff <= hi <= 0.5
    assert paired_bootstrap_diff(a, a, [0, 0, 1, 1]) == (0.0, (0.0, 0.0))


@needs_mujoco
def test_a_small_gain_grid_runs_paired_sweeps(tmp_path) -> None:
    from locoframe.experiments.gain_grid import run_gain_grid
    from locoframe.report import write_report

    kw = {"gains_l": [0.0], "gains_f": [0.01], "forces": [2.0], "runs": 2, "cycles": 1,
          "start_s": 1.0, "indicators": ["com"], "executor": "serial"}
    g = run_gain_grid(tmp_path, **kw)
    assert run_gain_grid(tmp_path, **kw)["pairs"] == g["pairs"]  # the same grid resumes
    write_report(tmp_path)  # as `locoframe stability --feedback-grid` does after the grid
    assert [(p["gamma_l"], p["gamma_f"]) for p in g["pairs"]] == [(0.0, 0.01)]
    pair = g["pairs"][0]
    assert pair["paired_runs"] == 2 and 0 <= pair["mcnemar_p"] <= 1
    assert set(pair["success_levels"]) == {"0.99", "0.95", "0.9"}
    open_loop = json.loads((tmp_path / "open_loop" / "runs" / "f000-r00000.json").read_text())
    fb = json.loads((tmp_path / "gl0_gf0.01" / "runs" / "f000-r00000.json").read_text())
    assert open_loop["seed"] == fb["seed"]  # the same seeds, so the same pushes
    html = (tmp_path / "report.html").read_text()
    assert "gain grid" in html and html.count("data:image/png;base64,") == 3


@needs_mujoco
def test_sweep_records_poses_for_rendering_afterwards(tmp_path) -> None:
    """``--record-poses``: every run's frames beside its record, the frames of the same run
    in the step loop (the sweep runs it through the open-loop runner), rendered afterwards."""
    from locoframe.controllers.sine import SineController
    from locoframe.execution import run_seed
    from locoframe.render import PoseRecorder, load_recording
    from locoframe.run import run
    from locoframe.session import Session, resolve_gait

    out = tmp_path / "sweep"
    assert cli_run(["stability", "--out", str(out), "--forces", "0,4", "--runs", "2",
                    "--cycles", "2", "--sample-after", "1", "--workers", "1",
                    "--indicators", "cop", "--record-poses", "--json"]) == 0
    records = [json.loads(p.read_text()) for p in sorted((out / "runs").glob("*.json"))]
    assert len(records) == 4
    spec = json.loads((out / "config.json").read_text())
    assert spec["record_poses"] is True
    with Session("mujoco", "hoap2") as s:
        name, gait = resolve_gait(s.robot, None)
        for r in records:
            rec = load_recording(out / "runs" / f"{r['run_id']}.poses.npz")
            steps = round(r["sim_time_s"] / 0.001)  # frame i at step round(i / (30 dt))
            assert len(rec) == sum(1 for i in range(1000) if round(i / 30 / 0.001) < steps)
            assert rec.meta["force_n"] == r["force_n"] and rec.meta["gait"] == name
            ref = PoseRecorder(s.robot, s.backend)
            push = RandomPush({"force_n": r["force_n"], "start_s": 1.0})
            run(s.backend, s.robot, SineController({"gait": gait}),
                duration_s=r["sim_time_s"], seed=run_seed(0, r["force_index"], r["run"]),
                perturbations=[push], observers=[ref])
            want = ref.recording()
            for key in ("base_pos", "q", "cop", "push_force"):
                np.testing.assert_array_equal(getattr(rec, key), getattr(want, key)[:len(rec)])
    video = tmp_path / "run.mp4"
    first = out / "runs" / f"{records[0]['run_id']}.poses.npz"
    assert cli_run(["render", str(first), "--video", str(video), "--json"]) == 0
    assert video.stat().st_size > 1000
    with pytest.raises(ConfigError, match="feedback-grid"):
        cli_run(["stability", "--out", str(tmp_path / "g"), "--forces", "0", "--controller",
                 "cpg", "--feedback-grid", "0.01,0.01", "--record-poses"])
