"""docs/tutorial.md, run: its commands at small sizes, their printed keys against the page's.

Each command of the tutorial is a ``<!-- tutorial: NAME -->`` marker, a ``console`` block with
one ``$ locoframe ...`` line and a ``json`` block with the object it prints. The test runs the
command as written (in ``tmp_path``, the model path made absolute, ``$SPEC`` replaced by the spec
``robot init`` reported) with the sizes in ``SMALL`` put in, and compares keys: the same keys at
the top level and, recursively, in every object the page shows with keys (``{}`` on the page
stands for keys that depend on the engine or the robot and is not compared).
"""

from __future__ import annotations

import json
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
TUTORIAL = REPO / "docs" / "tutorial.md"
LOCOFRAME = Path(sys.executable).with_name("locoframe")

BLOCK = re.compile(
    r"<!-- tutorial: (?P<name>[\w-]+) -->\s*```console\n\$ (?P<command>[^\n]+)\n```\s*"
    r"```json\n(?P<output>.*?)\n```",
    re.DOTALL,
)

# Options replaced (or added) per command so that the suite runs in seconds.
SMALL: dict[str, dict[str, str]] = {
    "init": {},
    "check": {"--backends": "mujoco"},
    "gait": {"--particles": "4", "--iterations": "1", "--top": "2", "--duration": "3",
             "--workers": "1"},
    "walk": {"--duration": "2"},
    "stability": {"--forces": "0,0.05", "--runs": "2", "--cycles": "2", "--sample-after": "1",
                  "--workers": "1"},
    "report": {},
}
ENGINES = ("mujoco", "pybullet", "dart")


def tutorial_blocks() -> dict[str, tuple[list[str], dict]]:
    """The page's commands (as argument lists) and example outputs, by marker name."""
    blocks = {}
    for match in BLOCK.finditer(TUTORIAL.read_text(encoding="utf-8")):
        blocks[match["name"]] = (shlex.split(match["command"]), json.loads(match["output"]))
    return blocks


def key_differences(shown: dict, printed: dict, where: str = "") -> list[str]:
    """Keys the page shows but the command did not print, and the reverse, recursively."""
    problems = [f"{where}{k}: on the page, not printed" for k in shown.keys() - printed.keys()]
    problems += [f"{where}{k}: printed, not on the page" for k in printed.keys() - shown.keys()]
    for key in shown.keys() & printed.keys():
        if isinstance(shown[key], dict) and shown[key] and isinstance(printed[key], dict):
            problems += key_differences(shown[key], printed[key], f"{where}{key}.")
    return problems


def small(argv: list[str], sizes: dict[str, str], spec: str | None, **swap: str) -> list[str]:
    """``argv`` with the sizes put in, ``$SPEC`` replaced and options swapped (``backend=``)."""
    options = {f"--{k}": v for k, v in swap.items()} | sizes
    out = [spec if a == "$SPEC" and spec else str(REPO / a) if a.startswith("robots/") else a
           for a in argv]
    for option, value in options.items():
        if option in out:
            out[out.index(option) + 1] = value
        else:
            out += [option, value]
    return out


def run_json(argv: list[str], cwd: Path) -> dict:
    """Run one ``locoframe ...`` line of the page with its own ``--json``; its object."""
    assert argv[0] == "locoframe" and "--json" in argv, argv
    done = subprocess.run([str(LOCOFRAME), *argv[1:]], cwd=cwd, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, (argv, done.stderr[-2000:])
    return json.loads(done.stdout)


def test_the_page_marks_every_command():
    blocks = tutorial_blocks()
    assert list(blocks) == list(SMALL)
    assert tutorial_spec().endswith("/robot.toml")


def tutorial_spec() -> str:
    """The spec path the page sets (``$ SPEC=...``)."""
    return re.search(r"^\$ SPEC=(\S+)$", TUTORIAL.read_text(encoding="utf-8"), re.M)[1]


@pytest.mark.slow
def test_tutorial_commands_print_the_keys_it_shows(tmp_path):
    blocks = tutorial_blocks()
    problems: list[str] = []

    def check(name: str, printed: dict, label: str = "") -> None:
        problems.extend(f"{label or name}: {p}" for p in key_differences(blocks[name][1], printed))

    argv, _ = blocks["init"]
    init = run_json(small(argv, SMALL["init"], None), tmp_path)
    check("init", init)
    spec = init["spec"]
    assert spec == tutorial_spec(), "robot init writes the spec where the page says"
    for name in ("check", "gait"):
        check(name, run_json(small(blocks[name][0], SMALL[name], spec), tmp_path))
    sweeps = []
    for engine in ENGINES:
        walk = run_json(small(blocks["walk"][0], SMALL["walk"], spec, backend=engine), tmp_path)
        check("walk", walk, f"walk on {engine}")
        assert walk["backend"] == engine
        out = f"runs/{engine}"
        argv = small(blocks["stability"][0], SMALL["stability"], spec, backend=engine, out=out)
        check("stability", run_json(argv, tmp_path), f"stability on {engine}")
        sweeps.append(out)
    argv, _ = blocks["report"]
    assert argv[2:5] == sweeps, "the report compares the three sweeps the page runs"
    report = run_json(argv, tmp_path)
    check("report", report)
    assert (tmp_path / report["html"]).is_file()
    assert not problems, "\n".join(problems)
