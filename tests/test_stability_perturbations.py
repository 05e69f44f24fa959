"""``locoframe stability --perturbation NAME --levels SPEC`` (docs/stability.md §5): the sweep
per level of any perturbation, fixed ones with ``--set``, push sweeps as before, bad input one
line and exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from locoframe.errors import ConfigError
from locoframe.experiments.perturbation_sweep import parse_set, run_perturbations, sweep_spec
from locoframe.experiments.stability import run_stability

SMALL = {"runs": 1, "workers": 1, "start_s": 0.5, "cycles": 1, "frequency_hz": None}


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "locoframe", *args], capture_output=True,
                          text=True, timeout=600)


def test_slope_sweep_falls_with_the_level_and_names_it(tmp_path) -> None:
    s = run_stability(tmp_path, forces=[0.0, 15.0], perturbation="slope", **SMALL)
    assert (s["perturbation"], s["level_unit"], s["levels"]) == ("slope", "deg", [0.0, 15.0])
    falls = [r["falls"] for r in s["success"]]
    assert falls == [0, 1]
    cfg = json.loads((tmp_path / "config.json").read_text())
    assert cfg["perturbation"] == "slope"


def test_push_sweeps_keep_their_spec() -> None:
    """--perturbation push --levels is --forces: no new key, so stored folders resume."""
    assert sweep_spec("push", [0.0, 1.0], {}) == {}
    assert sweep_spec("random-push", [1.0], {}) == {}  # the alias
    spec = {"start_s": 5.0, **sweep_spec("push", [3.0], {})}
    (p,) = run_perturbations(spec, 3.0)
    assert (p.name, p.params.force_n, p.params.start_s) == ("push", 3.0, 5.0)


def test_fixed_perturbations_with_set() -> None:
    params = parse_set(["sensor-noise.level=0.05", "terrain.spacing_m=0.1"])
    assert params == {"sensor-noise": {"sd": 0.05}, "terrain": {"spacing_m": 0.1}}
    spec = {"start_s": 5.0, **sweep_spec("terrain", [0.0, 0.02],
                                         {k: v for k, v in params.items()})}
    assert spec["fixed"] == {"sensor-noise": {"sd": 0.05}}
    swept, noise = run_perturbations(spec, 0.02)
    assert (swept.params.height_m, swept.params.spacing_m, noise.params.sd) == (0.02, 0.1, 0.05)


@pytest.mark.parametrize(("items", "match"), [
    (["sensor-noise=0.1"], "NAME.FIELD=VALUE"),
    (["wind.level=1"], "wind"),
    (["sensor-noise.sd=2"], "sd"),
    (["friction.level=0.5", "friction.spacing_m=1"], "spacing_m"),
])
def test_bad_set_is_refused(items, match) -> None:
    with pytest.raises(ConfigError, match=match):
        sweep_spec("terrain", [0.0], parse_set(items))


def test_cli_bad_input_is_one_line_exit_2(tmp_path) -> None:
    for args in (["--perturbation", "slope", "--levels", "0,90"],
                 ["--perturbation", "slope", "--forces", "0,1"],
                 ["--forces", "0,1", "--levels", "0,1"],
                 ["--perturbation", "slope", "--levels", "0,5", "--set", "slope.level=3"]):
        out = cli("stability", "--out", str(tmp_path / "x"), "--runs", "1", *args)
        assert out.returncode == 2, (args, out.stderr)
        assert len(out.stderr.strip().splitlines()) == 1, out.stderr
        assert not (tmp_path / "x" / "runs").exists()


def test_descending_levels_and_friction_success_levels(tmp_path) -> None:
    from locoframe.commands.stability import parse_forces

    assert parse_forces("1.0:0.2:-0.2") == [1.0, 0.8, 0.6, 0.4, 0.2]
    from locoframe.experiments.perturbation_sweep import success_levels_along

    # success 1, 1, 0.5, 0 as μ falls 1.0 → 0.1: the 0.9 level is reached down to μ = 0.5
    (d,) = success_levels_along([1.0, 0.5, 0.2, 0.1], -1, [1.0, 1.0, 0.5, 0.0], None, None,
                                [0.9])
    assert d["force_n"] == 0.5
