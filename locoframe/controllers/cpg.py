"""The CPG controller (thesis ch. 4, §5.5): the sine gait encoded on a Hopf oscillator network.

One oscillator per node of the robot's network file (``robots/<robot>/cpg_network.toml``), each
encoding its role's sine ``A sin(ω t + φ) + C`` of :meth:`SineGait.role_sines`
(:mod:`locoframe.controllers.hopf`, eq. 4.12 corrected: docs/physics.md §1.2). Every other role
(torso pitch, arms, neck, and any gait role without an oscillator) behaves exactly as in
:class:`SineController`.

Start (``start``):

- ``"limit_cycle"`` (default): the sine controller's start-up ramp from the standing posture to
  the sines' t = 0 values over ``startup_s``, then the oscillators, placed exactly on their limit
  cycle at the end of the ramp, run at ``τ = t − startup_s``. The targets are the sine
  controller's up to the integrator's error (phase form + Euler: exact up to rounding).
- ``"posture"`` (§4.4.1): the oscillators start at t = 0 from the measured posture ``q0``:
  amplitude ``r0`` (r = 0 is an equilibrium of 4.2, see :meth:`HopfNetwork.start_of_locomotion`)
  and offset ``c = q0 − r0 sin φ``, so that the output starts exactly at ``q0``; r then grows
  to μ at rate ≈ γ_r μ² and c converges to C at rate γ_c. The roles without an oscillator still
  ramp over ``startup_s``. ``gamma_r``/``gamma_c`` override the network's gains per group
  (HOAP-2: ``lateral``, ``hip_pitch``, ``ankle_pitch``, ``knee``) or per node, in either mode.

Load feedback (§5.5, eq. 5.8 and corrected 5.9, docs/physics.md §1.3): from ``obs.foot_loads`` only,
ε_l, ε_f = :func:`~locoframe.analysis.load_sensors.load_errors` (both feet, W = robot weight),
optionally low-passed with time
constant ``feedback_filter_s``, and the learned ankle offsets ``C_l`` (added to the offset target
C of both ankle-roll oscillators) and ``C_f`` (both ankle-pitch oscillators) follow
``C_{k+1} = C_k + s γ (Δt ε_k + T_d (ε_k − ε_{k−1}))`` with ``γ = feedback_gains`` and
s = ``FEEDBACK_SIGN`` = +1 in the role convention: a positive ankle-roll angle (foot about +x)
presses the foot's right edge and moves the load right (ε_l ↓); a positive ankle-pitch angle
leans the body back and moves the load back (ε_f ↓). Verified on MuJoCo in
``tests/controllers/test_cpg_controller.py`` (the reversed sign makes the robot fall). On the
MuJoCo HOAP-2 the sagittal rocking about the ankles is lightly damped: unfiltered ε with
γ_f ≳ 0.05, or any T_d ≳ 0.1 s (the print's reading is T_d = 1 s), makes it grow; γ = (0.1, 0.1),
T_d = 0 and a 0.5 s filter centre the load of a static posture within ~4 s.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np
from pydantic import Field

from locoframe.backend import GRAVITY as G
from locoframe.controller import Controller, ControllerParams, Observation
from locoframe.controllers import cpg_kernel as kernel
from locoframe.controllers.cpg_network import CpgNetwork, Gain
from locoframe.controllers.hopf import (
    CartesianHopfNetwork,
    HopfNetwork,
    HopfParams,
    PhaseHopfNetwork,
)
from locoframe.controllers.sine import role_arrays
from locoframe.controllers.sine_gait import SineGait
from locoframe.errors import ConfigError
from locoframe.robot import Robot

if TYPE_CHECKING:
    from locoframe.servo import TargetFilter

FORMS: dict[str, type[HopfNetwork]] = {"cartesian": CartesianHopfNetwork,
                                       "phase": PhaseHopfNetwork}
#: Roles whose offset target learns from (ε_l, ε_f), and the sign of the law (role convention).
FEEDBACK_ROLES = (("l_ankle_roll", "r_ankle_roll"), ("l_ankle_pitch", "r_ankle_pitch"))
FEEDBACK_SIGN = np.array([1.0, 1.0])
PHASE_ROLE = "l_hip_roll"  # gait phase reference (s = 0.25 at its minimum)


class CpgParams(ControllerParams):
    """Parameters of the CPG controller."""

    gait: SineGait = Field(description="the encoded sine gait (usually read from a gait file)")
    network: str | None = Field(None, description="network TOML; None: the robot's "
                                "cpg_network (relative paths: cwd, else the robot folder)")
    form: Literal["cartesian", "phase"] = Field(
        "phase", description="4.2/4.6 (default: Euler is exact on its limit cycle) or 4.10/4.11 "
        "(Cartesian: Euler settles at r = μ + Δt ω²/(4 γ_r μ), several mrad too wide)")
    integrator: Literal["euler", "rk4"] = Field("euler", description="thesis: Euler at 1 ms")
    start: Literal["limit_cycle", "posture"] = Field(
        "limit_cycle", description="sine ramp then the limit cycle, or §4.4.1 from the posture")
    r0: float = Field(0.01, ge=0, description="posture start: initial amplitude, rad")
    gamma_r: dict[str, Gain] = Field(default_factory=dict,
                                     description="group or node -> γ_r override (>= 0)")
    gamma_c: dict[str, Gain] = Field(default_factory=dict,
                                     description="group or node -> γ_c override, 1/s (>= 0)")
    offset_trim: dict[str, float] = Field(
        default_factory=dict, description="role -> added to the gait's offset, rad")
    leg_phase: float | None = Field(
        None, ge=0, le=math.pi, description="ψ_lr = φ_right − φ_left, rad: on the edges between "
        "the legs and in the initial phases (thesis §4.4.1; None: the gait's, π)")
    leg_coupling: Gain | None = Field(
        None, description="β_lr: weight of the edges between the legs (None: the network's)")
    leg_internal_coupling: Gain | None = Field(
        None, description="β_inter: weight of every edge within a leg (thesis §4.4.1: 50; "
        "None: the network's)")
    feedback_gains: tuple[float, float] = Field(
        (0.0, 0.0), description="(γ_l, γ_f) of corrected eq. 5.9, rad per unit ε per s")
    feedback_td: float = Field(0.0, ge=0, description="T_d of corrected eq. 5.9, s")
    feedback_filter_s: float = Field(
        0.0, ge=0, description="time constant of a first-order low-pass on ε, s (0: none)")


class CpgController(Controller):
    """Joint targets from a Hopf oscillator network encoding the sine gait."""

    name = "cpg"
    Params = CpgParams
    params: CpgParams

    # --- set-up --------------------------------------------------------------------------------

    def reset(self, robot: Robot, rng: np.random.Generator, *, dt: float,
              q0: np.ndarray) -> None:
        """Load the network, encode the gait and place the oscillators; ``q0`` (n,) role conv."""
        p = self.params
        gait = p.gait
        amp, phase, offset = role_arrays(robot, gait, q0)  # exactly the sine controller's
        for role, trim in p.offset_trim.items():
            if role not in robot.role_index:
                raise ConfigError(f"{role!r} is not a joint role of {robot.name!r}",
                                  field=f"offset_trim.{role}")
            offset[robot.role_index[role]] += trim
        net, file = self._load_network(robot)
        idx = np.array([robot.role_index[r] for r in net.nodes], dtype=np.intp)
        self.nodes: tuple[str, ...] = tuple(net.nodes)
        self._phase_node = self.nodes.index(PHASE_ROLE) if PHASE_ROLE in self.nodes else None
        self._net = self._build(net, file, amp[idx], phase[idx], offset[idx], q0[idx])
        self._idx, self._omega, self._phi0 = idx, gait.omega, phase[idx]
        self._q0 = np.array(q0, dtype=float)
        self._startup = gait.startup_s
        self._start = amp * np.sin(phase) + offset  # the sine controller's ramp end
        self._t_on = self._startup if p.start == "limit_cycle" else 0.0
        # roles outside the network: the sine controller's open-loop values
        sine = np.setdiff1d(np.flatnonzero(amp), idx)
        self._sine_idx, self._sine = sine, (amp[sine], phase[sine], offset[sine])
        self._hold = offset.copy()
        self._setup_feedback(robot, dt)
        self._t, self._dt = 0.0, dt
        self._n = len(offset)
        # the phase form with Euler runs each step after the ramp in one compiled call
        self._fused = p.form == "phase" and p.integrator == "euler"
        self._kargs = (kernel.CpgKernelArgs.build(
            self._hold, sine, *self._sine[:2], idx, self._fb_targets, self._fb,
            *self._net.kernel_arrays()).arrays()  # type: ignore[attr-defined]
            if self._fused else ())
        self._no_loads = np.zeros((2, 4))
        self._role_q = np.empty(self._n)  # step_filtered's role targets

    def _load_network(self, robot: Robot) -> tuple[CpgNetwork, str]:
        path = network_path(robot, self.params.network)
        net = CpgNetwork.from_toml(path)
        net.check_roles(robot.roles, file=str(path))
        return net, str(path)

    def _build(self, net: CpgNetwork, file: str, amp: np.ndarray, phase: np.ndarray,
               offset: np.ndarray, q0: np.ndarray) -> HopfNetwork:
        """The network (N oscillators); amp, phase, offset, q0 (N,) in node order."""
        p = self.params
        hp = net.hopf_params(amplitude=amp, phase=phase, offset=offset,
                             frequency=p.gait.frequency_hz)
        gr, gc = hp.gamma_r.copy(), hp.gamma_c.copy()
        for gains, over, what in ((gr, p.gamma_r, "gamma_r"), (gc, p.gamma_c, "gamma_c")):
            for key in sorted(over, key=lambda k: k in net.nodes):  # groups first, then nodes
                if key in net.groups:
                    gains[[net.index(m) for m in net.groups[key].nodes]] = over[key]
                elif key in net.nodes:
                    gains[net.index(key)] = over[key]
                else:
                    raise ConfigError(f"{key!r} is neither a group ({', '.join(net.groups)}) "
                                      "nor a node of the network", file=file,
                                      field=f"{what}.{key}")
        hp = dataclasses.replace(hp, gamma_r=gr, gamma_c=gc)
        hp, phase = self._leg_coupling(net, hp, phase)
        cls = FORMS[p.form]
        if p.start == "limit_cycle":
            return cls(hp, phase, integrator=p.integrator)
        c0 = q0 - p.r0 * np.sin(phase)  # output = c + r sin φ starts exactly at q0
        return cls.start_of_locomotion(hp, c0, phase, r0=p.r0, integrator=p.integrator)

    def _leg_coupling(self, net: CpgNetwork, hp: HopfParams, phase: np.ndarray
                      ) -> tuple[HopfParams, np.ndarray]:
        """``leg_phase``, ``leg_coupling``, ``leg_internal_coupling`` applied: edges between
        an ``l_`` and an ``r_`` node get ψ = ±ψ_lr (left to right: +) and β_lr, the others
        β_inter; each right node starts at its left counterpart's phase + ψ_lr (the phases
        within a leg are the gait's)."""
        p = self.params
        if p.leg_phase is None and p.leg_coupling is None and p.leg_internal_coupling is None:
            return hp, phase
        side = np.array([n[:2] for n in net.nodes])
        across = side[hp.src] != side[hp.dst]
        psi, beta, phase = hp.psi.copy(), hp.beta.copy(), phase.copy()
        if p.leg_phase is not None:
            sign = np.where(side[hp.src] == "l_", 1.0, -1.0)
            psi[across] = (sign * p.leg_phase)[across]
            for i, node in enumerate(net.nodes):
                if node.startswith("r_") and "l_" + node[2:] in net.nodes:
                    phase[i] = phase[net.index("l_" + node[2:])] + p.leg_phase
        if p.leg_coupling is not None:
            beta[across] = p.leg_coupling
        if p.leg_internal_coupling is not None:
            beta[~across] = p.leg_internal_coupling
        return dataclasses.replace(hp, psi=psi, beta=beta), phase

    def _setup_feedback(self, robot: Robot, dt: float) -> None:
        gains = np.asarray(self.params.feedback_gains, dtype=float)
        self._fb_on = bool(np.any(gains != 0.0))
        self._fb_gain = FEEDBACK_SIGN * gains
        self._fb_gain_list = self._fb_gain.tolist()
        self._fb_rows: list[np.ndarray] = []
        for axis, roles in enumerate(FEEDBACK_ROLES):
            have = [self.nodes.index(r) for r in roles if r in self.nodes]
            if self._fb_on and gains[axis] != 0.0 and len(have) != len(roles):
                raise ConfigError(f"feedback needs oscillators for {', '.join(roles)}",
                                  field="feedback_gains")
            self._fb_rows.append(np.array(have, dtype=np.intp))
        self._C0 = self._net.offset_target
        # per learned offset: (node index, its C0) of the oscillators it moves (Python scalars:
        # four scalar writes a step beat any array update, docs/timing.md §3)
        self._fb_targets = [[(int(i), float(self._C0[i])) for i in rows]
                            for rows in self._fb_rows]
        self._weight = robot.mass * G
        # learned offsets (C_l, C_f), ε and the previous ε, shared with the compiled path
        self._fb = kernel.new_feedback_state(self._fb_gain, self.params.feedback_td,
                                             self.params.feedback_filter_s, self._weight)

    # --- running -------------------------------------------------------------------------------

    def step(self, t: float, obs: Observation | None) -> np.ndarray:
        """Targets (n,) for time t; reads ``obs.foot_loads`` only when feedback is on.

        After the ramp, one network step of the phase form with Euler is one compiled call
        (:func:`~locoframe.controllers.cpg_kernel.cpg_step`, the same bits as
        :meth:`_step_python`); the other cases take :meth:`_step_python`."""
        h = self._fused_step(t)
        if h is not None:
            fb = self._fb_on and obs is not None
            q = np.empty(self._n)
            self._after_kernel(h, kernel.cpg_step(
                self._omega * (t - self._startup), h, fb, q,
                obs.foot_loads if fb else self._no_loads, *self._kargs))
            return q
        return self._step_python(t, obs)

    def step_filtered(self, t: float, obs: Observation, targets: TargetFilter) -> np.ndarray:
        """:meth:`step` and the target filter: after the ramp (phase form, Euler) one compiled
        call for both (:func:`~locoframe.controllers.cpg_kernel.cpg_step_filtered`, the same
        bits as the two calls)."""
        h = self._fused_step(t)
        if h is not None:
            fb = self._fb_on and obs is not None
            limits, qj = targets.kernel_arrays
            self._after_kernel(h, kernel.cpg_step_filtered(
                self._omega * (t - self._startup), h, fb, self._role_q,
                obs.foot_loads if fb else self._no_loads, *self._kargs, limits, qj))
            return qj
        return targets(self._step_python(t, obs))

    def _fused_step(self, t: float) -> float | None:
        """The network time step h to time ``t`` when one compiled call takes it (after the
        ramp, phase form with Euler, exactly one step: no sub-steps), else None."""
        if not (self._fused and t >= self._startup and t >= self._t_on):
            return None
        h = t - self._t_on - self._net.time
        if h > 0.0 and h / self._dt - 1e-9 <= 1.0:
            self._t = t
            return h
        return None

    def _after_kernel(self, h: float, bad: int) -> None:
        """The network's clock advanced by ``h`` after a compiled step; a non-finite learnt
        offset (``bad`` >= 0, its index) is an error naming it."""
        if bad >= 0:
            value = float(self._fb[kernel.FB_BAD])
            raise ConfigError(f"must be finite, got {value!r}", field=f"C[{bad}]")
        self._net.time += h

    def _step_python(self, t: float, obs: Observation | None) -> np.ndarray:
        """:meth:`step` in numpy and Python floats: every form and integrator, sub-steps
        when ``t`` jumped ahead; the reference of the compiled path."""
        self._t = t
        if t < self._startup:
            q = self._q0 + (t / self._startup) * (self._start - self._q0)
        else:
            q = self._hold.copy()
            if self._sine_idx.size:
                a, phi, _ = self._sine
                q[self._sine_idx] += a * np.sin(self._omega * (t - self._startup) + phi)
        if t >= self._t_on:
            tau = t - self._t_on
            h = tau - self._net.time
            if self._fb_on and obs is not None:
                self._feedback(obs, h)
            if h > 0.0:
                n = max(1, math.ceil(h / self._dt - 1e-9))  # sub-steps if t jumped ahead
                for _ in range(n - 1):
                    self._net.step(h / n)
                self._net.step_into(h / n, q, self._idx)  # the last, with the outputs
            else:
                q[self._idx] = self._net.outputs()
        return q

    def _feedback(self, obs: Observation, h: float) -> None:
        """Corrected eq. 5.9 on the learned ankle offsets (C_l, C_f) from eq. 5.8's ε.

        Scalar arithmetic (it runs every step); :func:`~locoframe.analysis.load_sensors.
        load_errors` is the reference it is tested against."""
        loads = obs.foot_loads
        (l1, l2, l3, l4), (r1, r2, r3, r4) = loads.tolist()  # per foot: FL, FR, BL, BR
        s1, s2, s3, s4 = l1 + r1, l2 + r2, l3 + r3, l4 + r4  # both feet
        w = self._weight
        eps = ((s1 + s3 - s2 - s4) / w, (s1 + s2 - s3 - s4) / w)  # eq. 5.8: (ε_l, ε_f)
        fb = self._fb
        has_prev = fb[kernel.FB_HAS_PREV] != 0.0
        prev = (tuple(fb[kernel.FB_PREV:kernel.FB_PREV + 2].tolist()) if has_prev else eps)
        tau, td = self.params.feedback_filter_s, self.params.feedback_td
        if tau > 0.0 and has_prev:  # backward-Euler low-pass
            a = h / (tau + h)
            eps = (prev[0] + a * (eps[0] - prev[0]), prev[1] + a * (eps[1] - prev[1]))
        g, net = self._fb_gain_list, self._net
        for axis in (0, 1):
            learned = float(fb[kernel.FB_LEARNED + axis]) + g[axis] * (
                h * eps[axis] + td * (eps[axis] - prev[axis]))
            fb[kernel.FB_LEARNED + axis] = learned
            for node, c0 in self._fb_targets[axis]:
                net.set_offset_target_at(node, c0 + learned)
        fb[kernel.FB_EPS:kernel.FB_EPS + 2] = eps
        fb[kernel.FB_PREV:kernel.FB_PREV + 2] = eps
        fb[kernel.FB_HAS_PREV] = 1.0

    # --- inspection ----------------------------------------------------------------------------

    @property
    def start_time(self) -> float:
        """Controller time at which the oscillators start (startup_s, or 0 from the posture), s."""
        return self._t_on

    @property
    def network(self) -> HopfNetwork:
        """The oscillator network (nodes in :attr:`nodes` order); e.g. for phase kicks."""
        return self._net

    def state(self) -> dict[str, float]:
        """``<node>.r``, ``<node>.phase`` (sine phase φ, rad), ``<node>.c`` per oscillator, and
        ``feedback.C_l``, ``feedback.C_f`` (learned offsets, rad), ``feedback.eps_l/eps_f``."""
        r, phi, c = self._net.amplitudes(), self._net.phases(), self._net.offsets()
        out: dict[str, float] = {}
        for k, node in enumerate(self.nodes):
            out[f"{node}.r"], out[f"{node}.phase"], out[f"{node}.c"] = r[k], phi[k], c[k]
        fb = self._fb.tolist()
        out["feedback.C_l"], out["feedback.C_f"] = fb[kernel.FB_LEARNED:kernel.FB_LEARNED + 2]
        out["feedback.eps_l"], out["feedback.eps_f"] = fb[kernel.FB_EPS:kernel.FB_EPS + 2]
        return {k: float(v) for k, v in out.items()}

    def phase(self) -> float:
        """s from the l_hip_roll oscillator (its clock before it starts or while r ≈ 0)."""
        k = self._phase_node  # the sampler asks every step: one oscillator's values read
        if k is None or self._t < self._t_on or self._net.amplitude_at(k) < 1e-9:
            phi0 = self._phi0[k] if k is not None else -math.pi / 2
            phi = self._omega * (self._t - self._t_on) + phi0
        else:
            phi = self._net.phase_at(k)
        return ((phi + math.pi / 2) / (2 * math.pi) + 0.25) % 1.0

    def describe(self) -> dict:
        """Name, the full gait and the other parameters."""
        return {"controller": self.name, "gait": self.params.gait.model_dump(),
                "params": self.params.model_dump(exclude={"gait"})}


def network_path(robot: Robot, network: str | None) -> Path:
    """The network file: ``network`` (relative: the working directory, else the robot
    folder) or the robot's ``cpg_network`` (relative to its folder)."""
    name = network or robot.spec.cpg_network
    if name is None:
        raise ConfigError(f"robot {robot.name!r} has no cpg_network: give a network file "
                          "with --network FILE (walk) or network = \"FILE\" in a --config "
                          "file, or set cpg_network in the robot.toml (locoframe robot "
                          "init drafts one)", file=str(robot.spec_path), field="cpg_network")
    path = Path(name)
    if not path.is_absolute() and (network is None or not path.exists()):
        path = robot.directory / path
    return path
