"""Video of any run: ``walk --video`` writes a playable MP4 on every installed engine (read back
with imageio: frame count and size), a recorded run renders later (``render``, side by side,
GIF), the renderer poses the robot where the engine had it, the overlays land where the camera
puts them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from locoframe.registry import get_registry
from locoframe.render import PoseRecorder, RenderOptions, load_recording
from locoframe.render.camera import Camera, CameraSpec
from locoframe.run import run
from locoframe.session import Session, make_controller, resolve_gait

if "tiny" not in get_registry().classes("renderers"):  # the default renderer (TinyRenderer)
    pytest.skip("the tiny renderer (locoframe-pybullet) is not installed", allow_module_level=True)
imageio = pytest.importorskip("imageio.v2")
pytest.importorskip("imageio_ffmpeg")

BACKENDS = sorted(get_registry().classes("backends"))


@pytest.mark.parametrize("backend", BACKENDS)
def test_walk_video_is_a_playable_mp4(backend: str, tmp_path: Path) -> None:
    """``locoframe walk --duration 2 --video out.mp4`` (the command line's own entry, run in
    this process to spare the tests an interpreter start per engine)."""
    from locoframe.cli import run

    video = tmp_path / "out.mp4"
    assert run(["walk", "--backend", backend, "--duration", "2", "--video", str(video)]) == 0
    reader = imageio.get_reader(str(video), format="FFMPEG")
    try:
        meta = reader.get_meta_data()
        assert meta["codec"] == "h264" and meta["size"] == (320, 240)
        assert meta["fps"] == pytest.approx(30.0)
        assert reader.count_frames() == 60  # 2 s at 30 frames per s
        frame = reader.get_data(30)
    finally:
        reader.close()
    assert frame.shape == (240, 320, 3) and frame.std() > 10  # a picture, not a blank


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, object]:
    """A 0.5 s walk on the first installed engine, recorded and saved like ``walk --out``."""
    folder = tmp_path_factory.mktemp("run")
    with Session(BACKENDS[0], "hoap2") as s:
        _, sine = resolve_gait(s.robot, None)
        recorder = PoseRecorder(s.robot, s.backend, fps=30)
        run(s.backend, s.robot, make_controller("sine", s.robot, sine),
            duration_s=0.5, seed=0, settle_s=0.2, observers=[recorder])
        rec = recorder.recording()
    rec.save(folder / "poses.npz")
    return folder, rec


def test_recording_round_trip(recorded) -> None:
    folder, rec = recorded
    back = load_recording(folder)
    assert len(back) == len(rec) == 15  # frames at t = 0, 1/30, ..., < 0.5 s
    frames = np.arange(len(back)) / 30  # each frame at the step nearest to it
    assert np.abs(back.t - frames).max() <= rec.meta["dt"] / 2 + 1e-12
    for key in ("base_pos", "q", "link_pos", "cop", "zmp", "cmp", "support_xy",
                "support_start"):
        np.testing.assert_array_equal(getattr(back, key), getattr(rec, key))
    assert back.meta["backend"] == BACKENDS[0] and back.meta["robot"] == "hoap2"
    assert np.isfinite(back.cop).all() and len(back.hull(0)) >= 3  # standing on two feet


def test_renderer_poses_the_robot_where_the_engine_had_it(recorded) -> None:
    """The PyBullet scene posed from root pose and joint angles puts every recorded link frame
    where the engine reported it."""
    from locoframe.render.video import recording_robot

    _, rec = recorded
    robot = recording_robot(rec)
    renderer = get_registry().get("renderers", "tiny")()
    scene = renderer.scene(robot)
    try:
        names = rec.meta["body_names"]
        for i in (0, len(rec) - 1):
            scene.pose(rec.q[i], rec.base_pos[i], rec.base_quat[i])
            for b, name in enumerate(names):
                pos, rot = scene.link_frame(name)
                np.testing.assert_allclose(pos, rec.link_pos[i, b], atol=1e-5)
                np.testing.assert_allclose(rot, rec.link_rot[i, b], atol=1e-5)
    finally:
        scene.close()


def test_camera_projects_its_target_to_the_centre() -> None:
    cam = Camera(CameraSpec(), 320, 240, heading=0.3, scale=0.3)
    cam.move(np.array([1.0, -2.0]))
    px, front = cam.project(cam.target)
    assert front.all()
    np.testing.assert_allclose(px[0], [160.0, 120.0], atol=1e-9)
    _, behind = cam.project(cam.eye + (cam.eye - cam.target))
    assert not behind.any()


def test_render_command_side_by_side_gif(recorded, tmp_path: Path) -> None:
    from locoframe.cli import run

    folder, _ = recorded
    gif = tmp_path / "both.gif"
    assert run(["render", str(folder), str(folder / "poses.npz"), "--video", str(gif),
                "--video-size", "160x120"]) == 0
    reader = imageio.get_reader(str(gif))
    try:
        frames = [f for f in reader]
    finally:
        reader.close()
    assert len(frames) == 8  # 15 frames at 30 per s, every 2nd (GIFs at most 25 per s)
    assert frames[0].shape[:2] == (120, 320)  # two 160 x 120 panes


def test_video_options_are_checked() -> None:
    from locoframe.cli import run
    from locoframe.errors import ConfigError

    with pytest.raises(ConfigError, match="even"):
        RenderOptions(width=321)
    with pytest.raises(ConfigError, match=r"video.*\.mp4"):
        run(["walk", "--video", "a.avi"])
    with pytest.raises(ConfigError, match="video_size"):
        run(["walk", "--video", "a.mp4", "--video-size", "320x241"])
    with pytest.raises(ConfigError, match="--video"):
        run(["walk", "--side-by-side", ",".join(BACKENDS * 2)])


_MASKS = """
import json, os, sys
os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported
from locoframe.errors import ConfigError
from locoframe.render import load_recording
from locoframe.render.camera import Camera, CameraSpec
from locoframe.render.video import Scenes, recording_robot
rec = load_recording(sys.argv[1])
robot = recording_robot(rec)
scenes = Scenes("mujoco")
tiny_scenes = Scenes("tiny")
try:
    mj = scenes.get(robot)
    out = []
    tiny = tiny_scenes.get(robot)
    for i in (0, len(rec) - 1):
        cam = Camera(CameraSpec(), 320, 240, heading=0.4, scale=robot.standing_base_height())
        cam.move(rec.base_pos[i][:2])
        for s in (tiny, mj):
            s.pose(rec.q[i], rec.base_pos[i], rec.base_quat[i])
        a, b = tiny.image(320, 240, cam)[1], mj.image(320, 240, cam)[1]
        out.append({"iou": float((a & b).sum() / (a | b).sum()), "area": float(b.mean())})
    print(json.dumps(out))
except ConfigError as exc:
    print(json.dumps({"skip": str(exc)}))
finally:
    scenes.close()
    tiny_scenes.close()
"""


@pytest.mark.slow
@pytest.mark.skipif("mujoco" not in BACKENDS, reason="MuJoCo is not installed")
def test_mujoco_renderer_shows_the_robot_where_tinyrenderer_does(recorded, tmp_path) -> None:
    """``--renderer mujoco`` (EGL): the robot's pixels under the same camera cover the same
    region as TinyRenderer's (two renderers, one pose and camera), and the command writes a
    playable video. In a fresh process: MUJOCO_GL must be set before mujoco is imported."""
    import json
    import subprocess
    import sys

    import imageio.v2 as imageio

    folder, _ = recorded
    res = subprocess.run([sys.executable, "-c", _MASKS, str(folder)], capture_output=True,
                         text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    data = json.loads(res.stdout.strip().splitlines()[-1])
    if isinstance(data, dict):
        pytest.skip(f"no EGL here: {data['skip']}")
    for frame in data:
        assert 0.01 < frame["area"] < 0.5, frame  # the robot fills part of the picture
        assert frame["iou"] > 0.7, frame  # the same silhouette
    video = tmp_path / "mj.mp4"
    res = subprocess.run([sys.executable, "-m", "locoframe", "render", str(folder),
                          "--video", str(video), "--renderer", "mujoco", "--json"],
                         capture_output=True, text=True, timeout=300,
                         env={k: v for k, v in __import__("os").environ.items()
                              if k != "MUJOCO_GL"})
    assert res.returncode == 0, res.stderr[-2000:]
    reader = imageio.get_reader(video)
    try:
        assert reader.count_frames() == 15
    finally:
        reader.close()


def test_renderers_are_plugins_listed_and_chosen_by_name(recorded) -> None:
    """Each registered renderer is a :class:`locoframe.renderer.Renderer` from a plugin (the
    core imports no engine), ``plugins --json`` lists it, and ``--renderer`` picks it."""
    from locoframe.render.video import Scenes, recording_robot
    from locoframe.renderer import Renderer
    from locoframe.session import plugin_table

    found = get_registry().classes("renderers")
    assert "tiny" in found and all(issubclass(c, Renderer) for c in found.values())
    assert not found["tiny"].__module__.startswith("locoframe.")  # the PyBullet plugin's
    assert "tiny" in {row["name"] for row in plugin_table()["renderers"]}
    _, rec = recorded
    scenes = Scenes("tiny")
    try:
        assert type(scenes.get(recording_robot(rec))).__module__ == found["tiny"].__module__
    finally:
        scenes.close()


def test_a_renderer_not_installed_is_one_line_and_exit_2(recorded, tmp_path: Path) -> None:
    """An unknown renderer names the registered ones; a known one whose plugin is absent names
    the package to install. Both exit with status 2 before anything is drawn."""
    import subprocess
    import sys

    from locoframe.errors import EngineNotInstalledError
    from locoframe.registry import Registry

    bare = Registry(load_entry_points=False)  # only the built-ins: no engine plugin
    with pytest.raises(EngineNotInstalledError, match=r"renderer 'tiny' is not available.*"
                                                      r"locoframe-pybullet"):
        bare.get("renderers", "tiny")
    folder, _ = recorded
    video = tmp_path / "v.mp4"
    res = subprocess.run([sys.executable, "-m", "locoframe", "render", str(folder), "--video",
                          str(video), "--renderer", "nosuch"], capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 2, res.stderr
    assert res.stderr.strip().splitlines() == [
        f"locoframe: error: unknown renderer 'nosuch'; known: "
        f"{', '.join(sorted(get_registry().classes('renderers')))}"]
    assert not video.exists()



def test_a_misspelt_renderer_without_a_video_is_still_exit_2(tmp_path: Path) -> None:
    """``walk --renderer`` without ``--video`` imports no renderer but still checks its name
    among the registered ones: one line, exit 2, nothing simulated or written."""
    import subprocess
    import sys

    out = tmp_path / "w"
    res = subprocess.run([sys.executable, "-m", "locoframe", "walk", "--duration", "0.1",
                          "--renderer", "nosuch", "--out", str(out)], capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 2, res.stderr
    assert res.stderr.strip().splitlines() == [
        f"locoframe: error: unknown renderer 'nosuch'; known: "
        f"{', '.join(sorted(get_registry().classes('renderers')))}"]
    assert not out.exists()
