"""Step rate of the Gymnasium env (``locoframe/Walk-v0``) against the walk loop, per installed
backend, and the video renderer's cost per frame.

    python benchmarks/bench_gym.py [--backends mujoco,pybullet,dart] [--seconds 2] [--repeats 5]
                                   [--control-dt 0.02]

Per backend, interleaved and repeated, physics steps per CPU second of this process (medians;
the machine is shared and noisy, so only ratios measured side by side mean anything: each
``/walk`` column is the median of the ratios of runs made one right after the other):

* ``walk``: the step loop (:func:`locoframe.run.run`, the ``blocks`` plan) with the sine
  controller and the robot's default gait (the loop of ``locoframe walk`` on the step loop);
* ``env``: ``env.step`` with a zero residual on the same sine gait (the same physics steps as
  ``walk``, step for step), the defaults: ``control_dt`` 0.02 s, no indicators in ``info``;
* ``ind 5``, ``ind 1``: the same with the stability indicators in ``info`` every 5th
  (``indicator_every=5``) or every env step;
* ``abs``: absolute joint targets (``controller=None``) holding the standing posture, defaults;
* ``rec``: the walk loop recording the video's frames (``walk --video``, ``walk --out``).

Target: env / walk >= 0.8. ``render ms/frame``: one 320x240 frame (TinyRenderer,
ground, shadows, overlays; CPU time) rendered from a recording of the walk.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from locoframe.gym import WalkEnv
from locoframe.registry import get_registry
from locoframe.render import PoseRecorder, RenderOptions
from locoframe.render.video import PaneRenderer, Scenes
from locoframe.run import run
from locoframe.session import make_controller, resolve_gait


def walk_rate(env: WalkEnv, seconds: float, *, record: bool = False) -> float:
    """Physics steps per CPU second of the step loop (settling excluded; the ``blocks`` plan),
    sine gait; ``record``:
    with the video's PoseRecorder (30 frames per s, overlays)."""
    _, gait = resolve_gait(env.robot, None)
    ctrl = make_controller("sine", env.robot, gait)
    observers = [PoseRecorder(env.robot, env.backend)] if record else []
    res = run(env.backend, env.robot, ctrl, duration_s=seconds, seed=0, settle_s=0.1,
              observers=observers, stepping="blocks")
    return res.steps / res.cpu_time_s


def env_rate(env: WalkEnv, seconds: float) -> float:
    """Physics steps per CPU second of env.step (resets excluded)."""
    env.reset(seed=0)
    if env.controller is None:  # absolute targets: hold the standing posture
        action = ((env.robot.standing_roles - env._mid) / env._half).astype(np.float32)
    else:  # a zero residual: the walk
        action = np.zeros(env.action_space.shape, np.float32)
    cpu, steps = 0.0, 0
    for _ in range(round(seconds / env.control_dt)):
        k = env._k
        t = time.process_time()
        _, _, terminated, truncated, _ = env.step(action)
        cpu += time.process_time() - t
        steps += env._k - k
        if terminated or truncated:
            env.reset()
    return steps / cpu


def render_ms(backend: str, seconds: float) -> float:
    """CPU ms per 320x240 frame rendered from a recording of the walk."""
    env = WalkEnv(backend, settle_s=0.1)
    try:
        _, gait = resolve_gait(env.robot, None)
        rec = PoseRecorder(env.robot, env.backend)
        run(env.backend, env.robot, make_controller("sine", env.robot, gait),
            duration_s=seconds, seed=0, settle_s=0.1, observers=[rec])
        recording = rec.recording()
    finally:
        env.close()
    scenes = Scenes()
    try:
        pane = PaneRenderer(recording, env.robot, scenes.get(env.robot), RenderOptions())
        pane.frame(0)
        t = time.process_time()
        for i in range(len(recording)):
            pane.frame(i)
        return 1000 * (time.process_time() - t) / len(recording)
    finally:
        scenes.close()


def main() -> None:
    """Print the rates and their ratios per backend."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--backends", default=",".join(sorted(get_registry().classes("backends"))))
    ap.add_argument("--seconds", type=float, default=2.0, help="simulated seconds per sample")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--control-dt", type=float, default=0.02, help="env step, s (default 0.02)")
    args = ap.parse_args()
    kinds = {"env": {"controller": "sine"}, "ind 5": {"controller": "sine", "indicator_every": 5},
             "ind 1": {"controller": "sine", "indicator_every": 1}, "abs": {}}
    print(f"{'backend':<9} {'walk':>7}" + "".join(f" {k:>7} {'/walk':>5}" for k in (*kinds, "rec"))
          + f" {'render ms/frame':>16}   (physics steps per CPU second)")
    for name in args.backends.split(","):
        envs = {k: WalkEnv(name, settle_s=0.1, control_dt=args.control_dt, **kw)
                for k, kw in kinds.items()}
        rates: dict[str, list[float]] = {k: [] for k in ("walk", *kinds, "rec")}
        pairs: dict[str, list[float]] = {k: [] for k in (*kinds, "rec")}
        try:
            for _ in range(args.repeats):  # interleaved: the walk again before each env
                for k, env in envs.items():
                    w = walk_rate(envs["env"], args.seconds)
                    e = env_rate(env, args.seconds)
                    rates["walk"].append(w)
                    rates[k].append(e)
                    pairs[k].append(e / w)
                w = walk_rate(envs["env"], args.seconds)
                e = walk_rate(envs["env"], args.seconds, record=True)
                rates["walk"].append(w)
                rates["rec"].append(e)
                pairs["rec"].append(e / w)
        finally:
            for env in envs.values():
                env.close()
        med = {k: statistics.median(v) for k, v in rates.items()}
        ratio = {k: statistics.median(v) for k, v in pairs.items()}
        ms = render_ms(name, min(args.seconds, 2.0))
        print(f"{name:<9} {med['walk']:7.0f}"
              + "".join(f" {med[k]:7.0f} {ratio[k]:5.2f}" for k in (*kinds, "rec"))
              + f" {ms:16.1f}",
              flush=True)


if __name__ == "__main__":
    main()
