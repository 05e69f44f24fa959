"""The velocity-limited servo on MuJoCo: a torque-limited velocity motor (locoframe.servo).

The law: the velocity command v* = clip(P (q* - q), ±v_max) at the step's start is reached
within ±tau_max; after the step either q̇ = v* or the torque is at its limit pushing toward v*.
PyBullet and DART have such motors as constraints; MuJoCo's actuators are forces, so the law
is met by an active set over the step (docs/servo_and_gaits.md §11):

1. every actuator is a velocity actuator of gain kv, unclamped, integrated implicitly
   (implicitfast): its force is kv (v* - q̇) at the step's end, so q̇ ends within
   tau_max / kv of v* (kv is bounded: MuJoCo screens the explicit acceleration kv v* / I
   against 1e10 before the implicit solve, and the HOAP-2's wrist has I = 6e-6 kg m²);
2. a joint whose force came out beyond ±tau_max becomes a motor of force ±tau_max (the sign
   of its force), a motor joint whose velocity passed v* becomes a velocity joint again, and
   the step is taken again from the saved state, until neither happens or the passes run
   out; a step whose torques then break the limit is counted (``unresolved``).

A MuJoCo force range would clamp on the force at the step's start instead: a light link
(the HOAP-2's wrist, 6e-6 kg m²) pushed with 9 N m for one step reaches thousands of rad/s.
"""

from __future__ import annotations

import mujoco
import numpy as np

from locoframe.servo import velocity_command

UNLIMITED_N = 1e9
#: Steps at most; in the second half of them a pass only adds motors, and
#: after MAX_PASSES the step stands.
MAX_PASSES = 16
_STATE = mujoco.mjtState.mjSTATE_INTEGRATION


class VelocityServo:
    """Steps ``data`` with the velocity-limited law on actuators 0..n-1 (one per role)."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, qadr: np.ndarray,
                 dadr: np.ndarray, kv: float, gain: float, v_max: np.ndarray,
                 tau_max: np.ndarray):
        self.m, self.d = model, data
        self._qadr, self._dadr = qadr, dadr
        self.kv, self.gain, self.v_max, self.tau_max = kv, gain, v_max, tau_max
        self._state = np.empty(mujoco.mj_stateSize(model, _STATE))
        self.tau = np.zeros(len(qadr))  # torques of the step just taken
        self.v_cmd = np.zeros(len(qadr))  # velocity commands of the step just taken
        self.passes = 0  # mj_step calls of the step just taken
        self.unresolved = 0  # steps whose passes ran out (a joint's torque beyond its limit)

    @staticmethod
    def configure(act: mujoco.MjsActuator, kv: float) -> None:
        """Make a spec actuator the unclamped velocity actuator of gain ``kv``."""
        act.set_to_velocity(kv=kv)
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_FALSE
        # a clamped force has no implicit derivative: the actuator's range is made wide, and
        # the backend lifts the joint's actfrcrange (the URDF effort) too
        act.forcerange = [-UNLIMITED_N, UNLIMITED_N]

    def _modes(self, motor: np.ndarray, push: np.ndarray) -> None:
        m, n = self.m, len(self._qadr)
        m.actuator_gainprm[:n, 0] = np.where(motor, 1.0, self.kv)
        m.actuator_biasprm[:n, 2] = np.where(motor, 0.0, -self.kv)
        self.d.ctrl[:n] = np.where(motor, push, self.v_cmd)

    def step(self, q_target: np.ndarray) -> None:
        """One ``mj_step`` under the law (re-taken while a velocity joint saturates)."""
        m, d = self.m, self.d
        self.v_cmd = velocity_command(q_target, d.qpos[self._qadr], self.gain, self.v_max)
        n = len(self._qadr)
        motor = np.zeros(n, dtype=bool)
        push = np.zeros(n)
        mujoco.mj_getState(m, d, self._state, _STATE)
        for k in range(MAX_PASSES):
            if k:
                mujoco.mj_setState(m, d, self._state, _STATE)
            self._modes(motor, push)
            mujoco.mj_step(m, d)
            gap = self.v_cmd - d.qvel[self._dadr]
            tau = np.where(motor, push, self.kv * gap)
            over = ~motor & (np.abs(tau) > self.tau_max)
            # a motor whose velocity passed v* needed less than tau_max: released in the
            # first half of the passes only, so that the motors only grow after it
            passed = motor & (np.sign(gap) != np.sign(push)) & (k < MAX_PASSES // 2)
            if not (over.any() or passed.any()):
                break
            motor = (motor | over) & ~passed
            push = np.where(over, np.sign(tau) * self.tau_max, push)
        if np.any(np.abs(tau) > self.tau_max) or k == MAX_PASSES - 1:
            self.unresolved += 1  # the step stands; its torques break the limit: counted
        self.tau = tau
        self.passes = k + 1
