"""Bad input: one line ``locoframe: error: ...`` naming the file, the field, the bad
value and what was allowed; exit status 2; no traceback; nothing simulated.

Every case runs :func:`locoframe.cli.main` in this process with ``_run`` (where the commands
start their engines) replaced by a stub that fails the test: a case passes only if the error
comes from parsing, the command's config model or the preflight checks. Positive controls
check that the same path lets good input through to ``_run``.
"""

from __future__ import annotations

import argparse
import shutil
import time
from pathlib import Path

import pytest

from locoframe import cli
from locoframe.commands.stability import parse_forces
from locoframe.registry import get_registry

HOAP2 = Path(get_registry().robot_path("hoap2")).parent
BACKENDS = sorted(get_registry().classes("backends"))

#: A complete gait (the starter gait's numbers, shortened); cases change or drop fields.
GAIT = {
    "": {"name": "g", "frequency_hz": 1.0, "startup_s": 0.885, "torso_pitch_rad": 0.349},
    "hip_roll": {"amplitude": 0.0759, "phase": 0.0, "offset": 0.0},
    "hip_pitch": {"amplitude": 0.1243, "phase": 0.1132, "offset": 0.0},
    "knee": {"amplitude": 0.0967, "phase": -2.6162, "offset": 0.4365},
    "ankle_pitch": {"amplitude": 0.1036, "phase": 1.6815, "offset": -0.3142},
}


def gait_toml(**changes: object) -> str:
    """GAIT as TOML; ``knee__phase="nan"`` sets a value (TOML text), ``None`` drops it."""
    sections = {k: dict(v) for k, v in GAIT.items()}
    for key, value in changes.items():
        table, _, field = key.rpartition("__")
        if value is None:
            del sections[table][field]
        else:
            sections[table][field] = value
    lines = []
    for table, fields in sections.items():
        if table:
            lines.append(f"[{table}]")
        lines += [f'{k} = "{v}"' if k == "name" else f"{k} = {v}" for k, v in fields.items()]
    return "\n".join(lines) + "\n"


def robot_copy(root: Path, name: str, file: str, old: str, new: str) -> Path:
    """A copy of the HOAP-2 folder with one replacement in ``file``; its robot.toml."""
    folder = root / name
    shutil.copytree(HOAP2, folder)
    text = (folder / file).read_text()
    assert old in text, (file, old)
    (folder / file).write_text(text.replace(old, new, 1))
    return folder / "robot.toml"


@pytest.fixture(scope="module")
def assets(tmp_path_factory) -> Path:
    """Files the cases point at: a plain file, a folder, robots and gaits with one flaw."""
    root = tmp_path_factory.mktemp("assets")
    (root / "afile").write_text("not a folder\n")
    (root / "adir").mkdir()
    (root / "video.mp4").mkdir()
    (root / "binary.toml").write_bytes(bytes(range(256)))
    (root / "elliptic.toml").write_text('[backend_settings]\ncone = "elliptic"\n'
                                        "friction = 1e12\n")
    mass = 'mass value="0.0208892"'
    for name, file, old, new in [
            ("nan_mass", "hoap2.urdf", mass, 'mass value="nan"'),
            ("zero_mass", "hoap2.urdf", mass, 'mass value="0"'),
            ("neg_mass", "hoap2.urdf", mass, 'mass value="-1"'),
            ("nan_inertia", "hoap2.urdf", 'ixx="0.008602"', 'ixx="nan"'),
            ("nan_limit", "hoap2.urdf", 'upper="1.5708"', 'upper="nan"'),
            ("nan_sole", "robot.toml", "sole_size = [0.094, 0.062]", "sole_size = [nan, 0.062]"),
            ("zero_sole", "robot.toml", "sole_size = [0.094, 0.062]", "sole_size = [0.0, 0.062]"),
            ("nan_kp", "robot.toml", "kp = 300", "kp = nan"),
            ("inf_kd", "robot.toml", "kd = 2.222", "kd = inf"),
            ("good_robot", "robot.toml", "kp = 300", "kp = 300"),
            ("torso_spec", "robot.toml", "[fall]", "[gait]\ntorso_pitch_rad = 100.0\n[fall]")]:
        robot_copy(root, name, file, old, new)
    gaits = {
        "nan_torso": gait_toml(**{"__torso_pitch_rad": "nan"}),
        "torso_100": gait_toml(**{"__torso_pitch_rad": "100.0"}),
        "torso_degrees": gait_toml(**{"__torso_pitch_rad": "-20"}),
        "inf_freq": gait_toml(**{"__frequency_hz": "inf"}),
        "nan_phase": gait_toml(knee__phase="nan"),
        "nan_offset": gait_toml(ankle_pitch__offset="nan"),
        "no_knee_offset": gait_toml(knee__offset=None),
        "no_hip_phase": gait_toml(hip_pitch__phase=None),
        "no_roll_amp": gait_toml(hip_roll__amplitude=None),
        "no_startup": gait_toml(**{"__startup_s": None}),
        "good": gait_toml(),
    }
    for name, text in gaits.items():
        (root / f"{name}.toml").write_text(text)
    return root


F = "field '{}'"  # how a message names a field
#: (id, argv, --config file content or None, substrings of the message). In argv and the
#: substrings, {a} is the assets folder, {tmp} a fresh folder, {cfg} the config file.
CASES = [
    # durations
    ("walk duration nan", ["walk", "--duration", "nan"], None,
     [F.format("duration"), "finite number", "nan"]),
    ("walk duration inf", ["walk", "--duration", "inf"], None, [F.format("duration"), "inf"]),
    ("stand duration <= 0", ["stand", "--duration", "0"], None,
     [F.format("duration"), "greater than 0", "got 0.0"]),
    ("stand duration > cap", ["stand", "--duration", "1e6"], None,
     [F.format("duration"), "less than or equal to 3600"]),
    ("search duration nan", ["search", "--out", "{tmp}/o", "--duration", "nan"], None,
     [F.format("duration"), "finite"]),
    ("compare duration inf", ["compare", "--duration", "inf"], None, [F.format("duration")]),
    ("cpg-plot duration nan", ["cpg-plot", "--out", "{tmp}/o", "--duration", "nan"], None,
     [F.format("duration")]),
    ("config duration nan", ["walk", "--config", "{cfg}"], "duration = nan\n",
     ["file {cfg}", F.format("duration"), "finite number", "nan"]),
    ("duration not a number", ["walk", "--duration", "abc"], None,
     ["argument --duration", "invalid float value: 'abc'", "locoframe walk --help"]),
    # forces
    ("push inf", ["walk", "--push", "inf"], None, [F.format("push"), "finite", "inf"]),
    ("push < 0", ["walk", "--push", "-1"], None, [F.format("push"), "greater than or equal to 0"]),
    ("push never starts", ["walk", "--push", "3", "--duration", "4"], None,
     [F.format("push"), "no push can start within the walk (4.0 s, duration)",
      "pushes start at 5 s", "allowed: duration > 5 s"]),
    ("push never starts (config)", ["walk", "--config", "{cfg}", "--duration", "5"],
     "push = 3.0\n", ["file {cfg}", F.format("push"), "(5.0 s, duration)"]),
    ("forces nan", ["stability", "--out", "{tmp}/o", "--forces", "0,nan"], None,
     [F.format("forces.1"), "finite", "nan"]),
    ("forces < 0", ["stability", "--out", "{tmp}/o", "--forces=-0.5"], None,
     [F.format("forces.0"), "greater than or equal to 0", "-0.5"]),
    ("forces empty", ["stability", "--out", "{tmp}/o", "--forces", ""], None,
     ["argument --forces", "no force levels given"]),
    ("forces only commas", ["stability", "--out", "{tmp}/o", "--forces", ","], None,
     ["argument --forces", "'' in ','", "not a number"]),
    ("forces repeated", ["stability", "--out", "{tmp}/o", "--forces", "0,1,1"], None,
     [F.format("forces"), "distinct", "repeated: 1.0", "[0.0, 1.0, 1.0]"]),
    ("forces not numbers", ["stability", "--out", "{tmp}/o", "--forces", "0,x"], None,
     ["argument --forces", "'x' in '0,x' is not a number"]),
    # sampling, cycles, runs
    ("sample-after nan", ["walk", "--sample-after", "nan"], None,
     [F.format("sample_after"), "finite"]),
    ("sample-after < 0", ["walk", "--sample-after", "-1"], None,
     [F.format("sample_after"), "greater than or equal to 0"]),
    ("sample-after inf", ["stability", "--out", "{tmp}/o", "--forces", "1", "--sample-after",
                          "inf"], None, [F.format("sample_after"), "inf"]),
    ("sample-after past the walk", ["walk", "--out", "{tmp}/o", "--duration", "3"], None,
     [F.format("sample_after"), "5.0 s is not before the end of the walk (3.0 s",
      "nothing would be sampled"]),
    ("cycles past the run cap", ["stability", "--out", "{tmp}/o", "--forces", "1", "--cycles",
                                 "17000"], None,
     [F.format("cycles"), "17000 cycles at", "s of start-up make a", "cap is 3600 s",
      "at most"]),
    ("cycles past the static cap", ["stability", "--out", "{tmp}/o", "--forces", "1",
                                    "--cycles", "100000"], None,
     [F.format("cycles"), "less than or equal to 18000"]),
    ("cycles 0", ["stability", "--out", "{tmp}/o", "--forces", "1", "--cycles", "0"], None,
     [F.format("cycles"), "greater than or equal to 1"]),
    ("max-cycles past the cap", ["walk", "--max-cycles", "100000000"], None,
     [F.format("max_cycles"), "less than or equal to 18000", "100000000"]),
    ("max-cycles 0", ["walk", "--max-cycles", "0"], None, [F.format("max_cycles")]),
    ("runs 0", ["stability", "--out", "{tmp}/o", "--forces", "1", "--runs", "0"], None,
     [F.format("runs"), "greater than or equal to 1"]),
    ("search frequency nan", ["search", "--out", "{tmp}/o", "--frequency", "nan"], None,
     [F.format("frequency"), "finite"]),
    ("search frequency 0", ["search", "--out", "{tmp}/o", "--frequency", "0"], None,
     [F.format("frequency"), "greater than 0"]),
    # the engine's settings: timestep, friction, contact
    ("timestep 0", ["stand", "--config", "{cfg}"], "[backend_settings]\ntimestep = 0.0\n",
     ["file {cfg}", F.format("backend_settings.timestep"), "greater than or equal to",
      "got 0.0"]),
    ("timestep < 0", ["walk", "--config", "{cfg}"], "[backend_settings]\ntimestep = -1e-3\n",
     ["file {cfg}", F.format("backend_settings.timestep"), "-0.001"]),
    ("timestep huge", ["check", "--config", "{cfg}"], "[backend_settings]\ntimestep = 0.5\n",
     ["file {cfg}", F.format("backend_settings.timestep"), "less than or equal to 0.02",
      "0.5"]),
    ("timestep nan", ["search", "--out", "{tmp}/o", "--config", "{cfg}"],
     "[backend_settings]\ntimestep = nan\n",
     ["file {cfg}", F.format("backend_settings.timestep"), "finite"]),
    ("friction nan", ["walk", "--config", "{cfg}"], "[backend_settings]\nfriction = nan\n",
     ["file {cfg}", F.format("backend_settings.friction"), "backend 'mujoco'", "nan"]),
    ("friction < 0", ["stability", "--out", "{tmp}/o", "--forces", "1", "--config", "{cfg}"],
     "[backend_settings]\nfriction = -1.0\n",
     ["file {cfg}", F.format("backend_settings.friction"), "greater than or equal to 0"]),
    ("solref inf", ["stand", "--config", "{cfg}"],
     "[backend_settings]\nsolref_timeconst = inf\n",
     ["file {cfg}", F.format("backend_settings.solref_timeconst"), "inf"]),
    ("solimp out of range", ["stand", "--config", "{cfg}"],
     "[backend_settings]\nsolimp = [2.0, 0.95, 0.001, 0.5, 2.0]\n",
     ["file {cfg}", F.format("backend_settings.solimp"), "0 < dmin <= dmax < 1"]),
    ("solimp nan", ["stand", "--config", "{cfg}"],
     "[backend_settings]\nsolimp = [0.9, 0.95, nan, 0.5, 2.0]\n",
     ["file {cfg}", F.format("backend_settings.solimp.2"), "finite"]),
    ("friction beyond the pyramidal cone", ["stand", "--config", "{cfg}"],
     "[backend_settings]\nfriction = 1e12\n",
     ["file {cfg}", F.format("backend_settings.friction"), "pyramidal cone",
      "allowed: 0 <= friction <= 2", 'cone = "elliptic"', "got 1000000000000.0"]),
    ("friction beyond the pyramidal cone (walk)", ["walk", "--config", "{cfg}"],
     '[backend_settings]\nfriction = 2.5\ncone = "pyramidal"\n',
     ["file {cfg}", F.format("backend_settings.friction"), "got 2.5"]),
    ("unknown engine setting", ["stand", "--config", "{cfg}"],
     "[backend_settings]\nfrction = 1.0\n",
     ["file {cfg}", F.format("backend_settings.frction"), "unknown key", "allowed: cone, "]),
    pytest.param("pybullet contact stiffness nan", ["stand", "--config", "{cfg}"],
                 'backend = "pybullet"\n[backend_settings]\ncontact_stiffness = nan\n'
                 "contact_damping = 1.0\n",
                 ["file {cfg}", F.format("backend_settings.contact_stiffness"), "finite"],
                 marks=pytest.mark.skipif("pybullet" not in BACKENDS, reason="no pybullet"),
                 id="pybullet contact stiffness nan"),
    pytest.param("dart contact erp nan", ["stand", "--config", "{cfg}"],
                 'backend = "dart"\n[backend_settings]\ncontact_erp = nan\n',
                 ["file {cfg}", F.format("backend_settings.contact_erp"), "finite"],
                 marks=pytest.mark.skipif("dart" not in BACKENDS, reason="no dart"),
                 id="dart contact erp nan"),
    # gains
    ("cpg feedback gains nan", ["walk", "--controller", "cpg", "--feedback-gains", "nan,0"],
     None, [F.format("feedback_gains.0"), "finite", "nan"]),
    ("feedback gains for sine", ["walk", "--feedback-gains", "0.1,0"], None,
     [F.format("feedback_gains"), "controller 'sine' has no parameter 'feedback_gains'",
      "(0.1, 0.0)", "its parameters: (none)"]),
    ("feedback gains not numbers", ["walk", "--feedback-gains", "a,b"], None,
     ["argument --feedback-gains", "expected two numbers"]),
    ("cpg gamma nan", ["walk", "--config", "{cfg}"],
     'controller = "cpg"\n[controller_params]\ngamma_r = {knee = nan}\n',
     ["file {cfg}", F.format("controller_params.gamma_r.knee"), "controller 'cpg'", "finite"]),
    ("cpg gamma < 0", ["stability", "--out", "{tmp}/o", "--forces", "1", "--config", "{cfg}"],
     'controller = "cpg"\n[controller_params]\ngamma_c = {knee = -1.0}\n',
     ["file {cfg}", F.format("controller_params.gamma_c.knee"), "greater than or equal to 0"]),
    ("cpg unknown gain group", ["walk", "--config", "{cfg}"],
     'controller = "cpg"\n[controller_params]\ngamma_r = {kne = 1.0}\n',
     ["cpg_network.toml", F.format("gamma_r.kne"), "neither a group"]),
    ("cpg form unknown", ["walk", "--controller", "cpg", "--form", "polar"], None,
     [F.format("form"), "controller 'cpg'", "'cartesian' or 'phase'", "polar"]),
    ("robot kp nan", ["walk", "--robot", "{a}/nan_kp/robot.toml"], None,
     ["file {a}/nan_kp/robot.toml", F.format("joints.torso_pitch.kp"), "finite", "nan"]),
    ("robot kd inf", ["stand", "--robot", "{a}/inf_kd/robot.toml"], None,
     ["file {a}/inf_kd/robot.toml", F.format("joints.torso_pitch.kd"), "inf"]),
    # the URDF and the robot spec
    ("urdf mass nan", ["stand", "--robot", "{a}/nan_mass/robot.toml"], None,
     ["file {a}/nan_mass/robot.toml", F.format("model"), "{a}/nan_mass/hoap2.urdf",
      "link 'neck'", "<mass value>", "finite number > 0 kg", "got nan"]),
    ("urdf mass 0", ["walk", "--robot", "{a}/zero_mass/robot.toml"], None,
     ["{a}/zero_mass/hoap2.urdf", "link 'neck'", "<mass value>", "got 0.0"]),
    ("urdf mass < 0", ["check", "--robot", "{a}/neg_mass/robot.toml"], None,
     ["{a}/neg_mass/hoap2.urdf", "<mass value>", "got -1.0"]),
    ("urdf inertia nan", ["stand", "--robot", "{a}/nan_inertia/robot.toml"], None,
     ["{a}/nan_inertia/hoap2.urdf", "<inertia>", "finite", "nan"]),
    ("urdf joint limit nan", ["stand", "--robot", "{a}/nan_limit/robot.toml"], None,
     ["{a}/nan_limit/hoap2.urdf", "<limit upper>", "got nan"]),
    ("sole size nan", ["stand", "--robot", "{a}/nan_sole/robot.toml"], None,
     ["file {a}/nan_sole/robot.toml", F.format("feet.0.sole_size.0"), "finite", "nan"]),
    ("sole size 0", ["compare", "--robot", "{a}/zero_sole/robot.toml"], None,
     ["file {a}/zero_sole/robot.toml", F.format("feet.0.sole_size.0"), "greater than 0"]),
    # gait fields
    ("gait torso pitch nan", ["walk", "--gait", "{a}/nan_torso.toml"], None,
     ["file {a}/nan_torso.toml", F.format("torso_pitch_rad"), "finite", "nan"]),
    ("gait torso pitch 100 rad", ["walk", "--gait", "{a}/torso_100.toml"], None,
     ["file {a}/torso_100.toml", F.format("torso_pitch_rad"), "outside [-1.5708, 1.5708] rad",
      "got 100.0"]),
    ("gait torso pitch in degrees", ["stability", "--out", "{tmp}/o", "--forces", "1",
                                     "--gait", "{a}/torso_degrees.toml"], None,
     ["file {a}/torso_degrees.toml", F.format("torso_pitch_rad"), "got -20"]),
    ("robot's gait torso pitch 100 rad", ["search", "--out", "{tmp}/o", "--robot",
                                          "{a}/torso_spec/robot.toml"], None,
     ["file {a}/torso_spec/robot.toml", F.format("gait.torso_pitch_rad"), "±1.5708 rad",
      "got 100.0"]),
    ("gait frequency inf", ["stability", "--out", "{tmp}/o", "--forces", "1", "--gait",
                            "{a}/inf_freq.toml"], None,
     ["file {a}/inf_freq.toml", F.format("frequency_hz"), "inf"]),
    ("gait phase nan", ["cpg-plot", "--out", "{tmp}/o", "--gait", "{a}/nan_phase.toml"], None,
     ["file {a}/nan_phase.toml", F.format("knee.phase"), "nan"]),
    ("gait offset nan", ["compare", "--gait", "{a}/nan_offset.toml"], None,
     ["file {a}/nan_offset.toml", F.format("ankle_pitch.offset"), "nan"]),
    ("gait knee offset missing", ["walk", "--gait", "{a}/no_knee_offset.toml"], None,
     ["file {a}/no_knee_offset.toml", F.format("knee.offset"), "Field required"]),
    ("gait hip phase missing", ["walk", "--gait", "{a}/no_hip_phase.toml"], None,
     ["file {a}/no_hip_phase.toml", F.format("hip_pitch.phase"), "Field required"]),
    ("gait roll amplitude missing", ["walk", "--gait", "{a}/no_roll_amp.toml"], None,
     ["file {a}/no_roll_amp.toml", F.format("hip_roll.amplitude"), "Field required"]),
    ("gait startup missing", ["walk", "--gait", "{a}/no_startup.toml"], None,
     ["file {a}/no_startup.toml", F.format("startup_s"), "Field required"]),
    # --out, --config
    ("walk out is a file", ["walk", "--out", "{a}/afile"], None,
     [F.format("out"), "'{a}/afile' is a file", "expected a folder"]),
    ("walk out under a file", ["walk", "--out", "{a}/afile/sub"], None,
     [F.format("out"), "cannot create the folder '{a}/afile/sub'", "'{a}/afile' is a file"]),
    ("cpg-plot out is a file", ["cpg-plot", "--out", "{a}/afile"], None,
     [F.format("out"), "is a file"]),
    ("search out is a file", ["search", "--out", "{a}/afile"], None, [F.format("out")]),
    ("stability out under a file", ["stability", "--out", "{a}/afile/x/y", "--forces", "1"],
     None, [F.format("out"), "cannot create"]),
    ("config out is a file", ["walk", "--config", "{cfg}"], 'out = "{a}/afile"\n',
     ["file {cfg}", F.format("out"), "is a file"]),
    ("config is a folder", ["walk", "--config", "{a}/adir"], None,
     ["file {a}/adir", "is a folder; expected a TOML file"]),
    ("config is a folder (plugins)", ["plugins", "--config", "{a}/adir"], None,
     ["file {a}/adir", "is a folder"]),
    ("config missing", ["stand", "--config", "{a}/nope.toml"], None,
     ["file {a}/nope.toml", "file not found"]),
    ("config not TOML", ["stand", "--config", "{cfg}"], "duration = [\n",
     ["file {cfg}", "not valid TOML"]),
    ("config binary", ["stand", "--config", "{a}/binary.toml"], None,
     ["file {a}/binary.toml", "not a TOML file", "is not UTF-8 text"]),
    ("gait file binary", ["walk", "--gait", "{a}/binary.toml"], None,
     ["file {a}/binary.toml", "not a TOML file"]),
    # --video
    ("walk video is a folder", ["walk", "--duration", "1", "--video", "{a}/video.mp4"], None,
     [F.format("video"), "'{a}/video.mp4' is a folder", "expected the video file"]),
    ("walk video under a file", ["walk", "--duration", "1", "--video", "{a}/afile/v.gif"], None,
     [F.format("video"), "cannot create the video '{a}/afile/v.gif'", "'{a}/afile' is a file"]),
    ("render video is a folder", ["render", "{a}/adir", "--video", "{a}/video.mp4"], None,
     [F.format("video"), "is a folder"]),
    # cpg-plot --kick
    ("kick unknown role", ["cpg-plot", "--out", "{tmp}/o", "--kick", "l_hip_pich,1,0.5"], None,
     [F.format("kick"), "unknown oscillator role 'l_hip_pich'", "l_knee",
      "Did you mean 'l_hip_pitch'?"]),
    ("kick not a number", ["cpg-plot", "--out", "{tmp}/o", "--kick", "l_knee,x,0.5"], None,
     ["argument --kick", "expected 'role,time_s,dphi'", "'l_knee,x,0.5'"]),
    ("kick time nan", ["cpg-plot", "--out", "{tmp}/o", "--kick", "l_knee,nan,0.5"], None,
     [F.format("kick.1"), "finite"]),
    ("kick after the plot", ["cpg-plot", "--out", "{tmp}/o", "--kick", "l_knee,50,0.5"], None,
     [F.format("kick"), "kick time 50.0 s is not within the plot (0 to 10.0 s"]),
    ("kick role in config", ["cpg-plot", "--out", "{tmp}/o", "--config", "{cfg}"],
     'kick = ["foot", 1.0, 0.5]\n', ["file {cfg}", F.format("kick"), "'foot'"]),
    # compare --backends
    ("compare unknown backend", ["compare", "--backends", "mujoco,bulet"], None,
     [F.format("backends"), "unknown backend 'bulet'", "known: ", "Did you mean 'pybullet'?"]),
    ("compare backend twice", ["compare", "--backends", "mujoco,mujoco"], None,
     [F.format("backends"), "'mujoco' listed twice"]),
    ("compare no backend", ["compare", "--backends", ","], None,
     [F.format("backends"), "at least 1 item"]),
    ("search unknown backend", ["search", "--out", "{tmp}/o", "--backends", "mujoco,bulet"],
     None, [F.format("backends"), "unknown backend 'bulet'"]),
    ("search unknown initial gait", ["search", "--out", "{tmp}/o", "--initial-gaits",
                                     "starter,strter"], None,
     [F.format("initial_gaits"), "unknown gait 'strter'", "Did you mean 'starter'?"]),
    ("transfer unknown gait", ["transfer", "--gaits", "starter,nope"], None,
     [F.format("gaits"), "unknown gait 'nope'"]),
    ("transfer backend twice", ["transfer", "--gaits", "starter", "--backends", "dart,dart"],
     None, [F.format("backends"), "'dart' listed twice"]),
    ("transfer duration nan", ["transfer", "--gaits", "starter", "--duration", "nan"], None,
     [F.format("duration"), "finite"]),
    # keys the command does not use
    ("stand: walk key", ["stand", "--config", "{cfg}"], "push = 3.0\n",
     ["file {cfg}", F.format("push"), "unknown key",
      "allowed: backend, backend_settings, duration, json, robot"]),
    ("walk: stability key", ["walk", "--config", "{cfg}"], "forces = [1.0]\n",
     ["file {cfg}", F.format("forces"), "unknown key", "allowed: backend, "]),
    ("compare: engine settings", ["compare", "--config", "{cfg}"],
     "[backend_settings]\nfriction = 1.0\n",
     ["file {cfg}", F.format("backend_settings"), "unknown key",
      "allowed: backends, controller, duration, gait, json, robot, seed"]),
    ("cpg-plot: controller", ["cpg-plot", "--out", "{tmp}/o", "--config", "{cfg}"],
     'controller = "sine"\n', ["file {cfg}", F.format("controller"), "unknown key"]),
    ("plugins: robot", ["plugins", "--config", "{cfg}"], 'robot = "hoap2"\n',
     ["file {cfg}", F.format("robot"), "allowed: json"]),
    ("check: misspelt", ["check", "--config", "{cfg}"], 'robto = "hoap2"\n',
     ["file {cfg}", F.format("robto"), "allowed: backend, backend_settings, json, robot"]),
    # names
    ("unknown robot", ["walk", "--robot", "hoap3"], None,
     [F.format("robot"), "unknown robot 'hoap3'"]),
    ("unknown gait in config", ["walk", "--config", "{cfg}"], 'gait = "strter"\n',
     ["file {cfg}", F.format("gait"), "Did you mean 'starter'?"]),
    ("unknown indicator", ["walk", "--out", "{tmp}/o", "--indicators", "cop,zmpp"], None,
     [F.format("indicators"), "unknown indicator 'zmpp'"]),
    ("robot check unknown robot", ["robot", "check", "UNKNOWN"], None,
     [F.format("target"), "unknown robot 'UNKNOWN'", "known: hoap2, talos, toddlerbot"]),
    ("robot check unknown backend", ["robot", "check", "hoap2", "--backends", "bulet"], None,
     [F.format("backends"), "unknown backend 'bulet'"]),
    ("robot check broken spec", ["robot", "check", "{a}/nan_kp/robot.toml"], None,
     ["file {a}/nan_kp/robot.toml", F.format("joints.torso_pitch.kp")]),
    ("report --out is a file", ["report", "{a}/adir", "{a}/adir", "--out", "{a}/afile"], None,
     [F.format("out"), "is a file"]),
]


def _ids(case) -> str:
    return case.id if hasattr(case, "id") else case[0]


@pytest.fixture
def no_simulation(monkeypatch):
    """Fail the test if the command gets as far as running (``cli._run``)."""
    reached = []

    def stub(args, cfg, json_out):
        reached.append(args.command)
        return 0

    monkeypatch.setattr(cli, "_run", stub)
    return reached


def _fill(text: str, a: Path, tmp: Path, cfg: Path) -> str:
    return text.replace("{a}", str(a)).replace("{tmp}", str(tmp)).replace("{cfg}", str(cfg))


@pytest.mark.parametrize(("name", "argv", "config", "needles"), CASES, ids=[_ids(c) for c in CASES])
def test_bad_input_is_one_line_exit_2_nothing_run(name, argv, config, needles, assets, tmp_path,
                                                  capsys, no_simulation) -> None:
    cfg = tmp_path / "case.toml"
    if config is not None:
        cfg.write_text(_fill(config, assets, tmp_path, cfg))
    argv = [_fill(a, assets, tmp_path, cfg) for a in argv]
    started = time.perf_counter()
    with pytest.raises(SystemExit) as exit_:
        cli.main(argv)
    elapsed = time.perf_counter() - started
    out, err = capsys.readouterr()
    assert exit_.value.code == 2, err
    assert no_simulation == [], "the command started"
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("locoframe: error: "), err
    assert "Traceback" not in err and out == ""
    for needle in needles:
        assert _fill(needle, assets, tmp_path, cfg) in lines[0]
    assert not (tmp_path / "o").exists(), "an output folder was created"
    assert elapsed < 2.0, f"took {elapsed:.2f} s: something heavy ran"


@pytest.mark.parametrize("argv", [
    ["plugins"], ["stand"], ["walk"], ["check"], ["cpg-plot", "--out", "{tmp}/o"],
    ["search", "--out", "{tmp}/o"], ["stability", "--out", "{tmp}/o", "--forces", "0,0.5,1"],
    ["compare"], ["compare", "--backends", ",".join(BACKENDS)], ["transfer", "--gaits", "starter"],
    ["search", "--out", "{tmp}/o", "--backends", ",".join(BACKENDS), "--initial-gaits",
     "starter,{a}/good.toml"],
    ["walk", "--controller", "cpg", "--feedback-gains", "0.1,0.2", "--out", "{tmp}/o",
     "--duration", "6", "--form", "phase"],
    ["cpg-plot", "--out", "{tmp}/o", "--kick", "l_knee,2,0.5", "--gait", "{a}/good.toml"],
    ["stand", "--config", "{cfg}"],
    ["walk", "--push", "3", "--duration", "5.5"], ["walk", "--video", "{tmp}/new/w.gif"],
    ["robot", "check", "hoap2"], ["robot", "check", "{a}/good_robot/robot.toml"],
    ["stand", "--config", "{a}/elliptic.toml"],
], ids=lambda a: " ".join(a[:3]))
def test_good_input_gets_through(argv, assets, tmp_path, capsys, no_simulation) -> None:
    """The same checks let good input through to the run (no false alarms)."""
    cfg = tmp_path / "case.toml"
    cfg.write_text('duration = 1.0\n[backend_settings]\ntimestep = 0.002\nfriction = 0.8\n')
    argv = [_fill(a, assets, tmp_path, cfg) for a in argv]
    with pytest.raises(SystemExit) as exit_:
        cli.main(argv)
    assert exit_.value.code == 0, capsys.readouterr().err
    assert no_simulation == [argv[0]]


@pytest.mark.parametrize(("text", "levels"), [
    ("0", [0.0]), ("0,0.5,1", [0.0, 0.5, 1.0]), (" 1 , 2 ", [1.0, 2.0]), ("1,1", [1.0, 1.0]),
    ("nan", [pytest.approx(float("nan"), nan_ok=True)]),
])
def test_parse_forces(text, levels) -> None:
    """Text to numbers only: finite, >= 0 and distinct are the model's (tested above)."""
    assert parse_forces(text) == levels


@pytest.mark.parametrize(("text", "needle"), [
    ("", "no force levels"), ("  ", "no force levels"), ("1,,2", "'' in '1,,2'"),
    ("1;2", "'1;2' in '1;2'"),
])
def test_parse_forces_rejects(text, needle) -> None:
    with pytest.raises(argparse.ArgumentTypeError) as info:
        parse_forces(text)
    assert needle in str(info.value)


def test_compare_backend_not_installed(monkeypatch, capsys, no_simulation) -> None:
    """A known engine whose plugin is missing names the package to install."""
    import importlib.metadata as md

    from locoframe import preflight
    from locoframe.registry import Registry

    reg = Registry(load_entry_points=False)  # the installed plugins but DART's
    reg.add_entry_points(ep for ep in md.entry_points(group="locoframe")
                         if not ep.dist or ep.dist.name != "locoframe-dart")
    monkeypatch.setattr(preflight, "get_registry", lambda: reg)
    with pytest.raises(SystemExit) as exit_:
        cli.main(["compare", "--backends", "mujoco,dart"])
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and no_simulation == []
    assert err.count("\n") == 1 and err.startswith("locoframe: error: field 'backends': ")
    assert "backend 'dart' is not available" in err and "locoframe-dart" in err
