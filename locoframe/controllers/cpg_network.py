"""CPG network structures as data: which joint roles carry an oscillator and how they couple.

A network file is TOML (see ``robots/hoap2/cpg_network.toml``)::

    gamma_r = 15.0                       # network-wide defaults
    gamma_c = 15.0
    nodes = ["l_hip_pitch", "l_knee", ...]

    [groups.knee]                        # optional; a group may override the gains
    nodes = ["l_knee", "r_knee"]
    gamma_r = 20.0

    [node_gains.l_knee]                  # optional per-node override (wins over its group)
    gamma_c = 10.0

    [[edges]]
    src = "l_hip_pitch"
    dst = "l_knee"
    psi_source = "gait"                  # or a number in rad
    beta = 1.0
    bidirectional = true                 # also add dst → src with −ψ

An edge pulls ``dst`` to ``θ_dst − θ_src = ψ`` (the convention of
:mod:`locoframe.controllers.hopf`). With ``psi_source = "gait"``, ψ is ``φ_dst − φ_src`` of the
encoded sine phases, so an oscillator network started on its limit cycle is already locked.
"""

from __future__ import annotations

import difflib
import sys
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from numpy.typing import ArrayLike
from pydantic import BaseModel, ConfigDict, Field, PlainValidator, ValidationError, model_validator

from locoframe.controllers.hopf import FloatArray, HopfParams, IntArray
from locoframe.errors import ConfigError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

Gain = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]


def _gait_or_radians(value: Any) -> float | Literal["gait"]:
    """``"gait"`` or a finite number (rad), as float."""
    if value == "gait":
        return "gait"
    if isinstance(value, (int, float)) and not isinstance(value, bool) and np.isfinite(value):
        return float(value)
    raise ValueError('must be "gait" or a finite number in rad')


PsiSource = Annotated[float | Literal["gait"], PlainValidator(_gait_or_radians)]


class _FieldError(ValueError):
    """A cross-field check that knows which field is wrong."""

    def __init__(self, field: str, message: str):
        super().__init__(message)
        self.field = field


def _unknown(name: str, known: list[str]) -> str:
    close = difflib.get_close_matches(name, known, n=1)
    hint = f". Did you mean {close[0]!r}?" if close else ""
    return f"unknown node {name!r}; the network's nodes are {', '.join(known)}{hint}"


class CpgEdge(BaseModel):
    """One coupling: ``src`` pulls ``dst`` towards ``θ_dst − θ_src = ψ``."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    src: str = Field(description="Role name of the oscillator that pulls.")
    dst: str = Field(description="Role name of the oscillator that is pulled.")
    psi_source: PsiSource = Field(
        "gait",
        description='Desired θ_dst − θ_src: "gait" (φ_dst − φ_src of the sine gait) or rad.',
    )
    beta: Gain = Field(1.0, description="Coupling weight β ≥ 0 in rad/s.")
    bidirectional: bool = Field(False, description="Also add dst → src with −ψ and the same β.")

    def directed(self) -> list[tuple[str, str, float | None, float]]:
        """(src, dst, ψ or None for "gait", β) for this edge and, if bidirectional, its reverse."""
        psi = None if self.psi_source == "gait" else float(self.psi_source)
        out = [(self.src, self.dst, psi, self.beta)]
        if self.bidirectional:
            out.append((self.dst, self.src, None if psi is None else -psi, self.beta))
        return out


class NodeGains(BaseModel):
    """Convergence gains that override the network defaults; None keeps the default."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    gamma_r: Gain | None = Field(None, description="Amplitude gain γ_r (rate 2 γ_r μ²).")
    gamma_c: Gain | None = Field(None, description="Offset gain γ_c in 1/s.")


class CpgGroup(NodeGains):
    """A named set of nodes sharing gains, e.g. the §4.4.1 optimisation groups."""

    nodes: list[str] = Field(min_length=1, description="Role names in this group.")


class CpgNetwork(BaseModel):
    """Oscillator nodes (joint roles), their couplings and convergence gains."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    nodes: list[str] = Field(min_length=1, description="Joint role names, one oscillator each.")
    edges: list[CpgEdge] = Field(default_factory=list, description="Couplings between nodes.")
    gamma_r: Gain = Field(15.0, description="Default amplitude gain γ_r (thesis: 15).")
    gamma_c: Gain = Field(15.0, description="Default offset gain γ_c in 1/s (thesis: 15).")
    groups: dict[str, CpgGroup] = Field(
        default_factory=dict, description="Named node groups with shared gain overrides."
    )
    node_gains: dict[str, NodeGains] = Field(
        default_factory=dict, description="Per-node gain overrides; win over the node's group."
    )

    @model_validator(mode="after")
    def _check_names(self) -> CpgNetwork:
        seen: dict[str, int] = {}
        for i, name in enumerate(self.nodes):
            if name in seen:
                raise _FieldError(
                    f"nodes[{i}]", f"duplicate node {name!r} (also nodes[{seen[name]}])"
                )
            seen[name] = i
        self._check_edges()
        self._check_gain_names()
        return self

    def _check_edges(self) -> None:
        pairs: dict[tuple[str, str], int] = {}
        for k, edge in enumerate(self.edges):
            for end in ("src", "dst"):
                if getattr(edge, end) not in self.nodes:
                    raise _FieldError(f"edges[{k}].{end}", _unknown(getattr(edge, end), self.nodes))
            if edge.src == edge.dst:
                raise _FieldError(f"edges[{k}].dst", f"self-coupling {edge.src!r} → itself")
            for src, dst, _, _ in edge.directed():
                if (src, dst) in pairs:
                    other = pairs[src, dst]
                    raise _FieldError(
                        f"edges[{k}]", f"coupling {src} → {dst} also given by edges[{other}]"
                    )
                pairs[src, dst] = k

    def _check_gain_names(self) -> None:
        owner: dict[str, str] = {}
        for gname, group in self.groups.items():
            for i, name in enumerate(group.nodes):
                where = f"groups.{gname}.nodes[{i}]"
                if name not in self.nodes:
                    raise _FieldError(where, _unknown(name, self.nodes))
                if name in owner:
                    raise _FieldError(where, f"node {name!r} is also in group {owner[name]!r}")
                owner[name] = gname
        for name in self.node_gains:
            if name not in self.nodes:
                raise _FieldError(f"node_gains.{name}", _unknown(name, self.nodes))

    # --- loading -------------------------------------------------------------------------------

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, file: str | None = None) -> CpgNetwork:
        """Validate ``data``; problems raise :class:`ConfigError` naming ``file`` and the field."""
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            raise _config_error(exc, file) from None

    @classmethod
    def from_toml(cls, path: str | Path) -> CpgNetwork:
        """Load a network file; a missing file, bad TOML or bad value raises ConfigError."""
        path = Path(path)
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ConfigError("no such file", file=str(path)) from None
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError(f"not valid TOML: {exc}", file=str(path)) from None
        return cls.from_dict(data, file=str(path))

    # --- use -----------------------------------------------------------------------------------

    def check_roles(self, available: Iterable[str], *, file: str | None = None) -> None:
        """Raise ConfigError if a node is not among the robot's ``available`` role names."""
        known = sorted(available)
        for i, name in enumerate(self.nodes):
            if name not in known:
                close = difflib.get_close_matches(name, known, n=1)
                hint = f". Did you mean {close[0]!r}?" if close else ""
                raise ConfigError(
                    f"{name!r} is not a joint role of the robot; available: "
                    f"{', '.join(known) or '(none)'}{hint}",
                    file=file, field=f"nodes[{i}]",
                )

    def index(self, name: str) -> int:
        """Oscillator index of role ``name``."""
        return self.nodes.index(name)

    def node_values(self, values: Mapping[str, float] | ArrayLike, what: str) -> FloatArray:
        """(N,) values in node order from a role → value mapping (extra roles ignored) or (N,)."""
        if isinstance(values, Mapping):
            missing = [n for n in self.nodes if n not in values]
            if missing:
                raise ConfigError(f"no value for node(s) {', '.join(missing)}", field=what)
            return np.array([float(values[n]) for n in self.nodes])
        arr = np.asarray(values, dtype=np.float64)
        if arr.shape != (len(self.nodes),):
            raise ConfigError(
                f"expected shape ({len(self.nodes)},) in node order, got {arr.shape}", field=what
            )
        return arr

    def edge_arrays(
        self, phase: Mapping[str, float] | ArrayLike | None = None
    ) -> tuple[IntArray, IntArray, FloatArray, FloatArray]:
        """(E,) src, dst, ψ, β of all directed edges; ``phase`` (sine phases) resolves "gait"."""
        rows = [d for edge in self.edges for d in edge.directed()]
        phi = None if phase is None else self.node_values(phase, "phase")
        src = np.array([self.index(s) for s, _, _, _ in rows], dtype=np.intp)
        dst = np.array([self.index(d) for _, d, _, _ in rows], dtype=np.intp)
        psi = np.empty(len(rows))
        for k, (_, _, value, _) in enumerate(rows):
            if value is None:
                if phi is None:
                    raise ConfigError('psi_source = "gait" needs the gait phases', field="phase")
                value = phi[dst[k]] - phi[src[k]]
            psi[k] = value
        beta = np.array([b for _, _, _, b in rows], dtype=np.float64)
        return src, dst, psi, beta

    def gains(self) -> tuple[FloatArray, FloatArray]:
        """(N,) γ_r and (N,) γ_c: node override, else group override, else network default."""
        group_of = {n: g for g in self.groups.values() for n in g.nodes}
        out = np.empty((2, len(self.nodes)))
        for i, name in enumerate(self.nodes):
            for row, attr in enumerate(("gamma_r", "gamma_c")):
                value = getattr(self, attr)
                for source in (group_of.get(name), self.node_gains.get(name)):
                    if source is not None and getattr(source, attr) is not None:
                        value = getattr(source, attr)
                out[row, i] = value
        return out[0], out[1]

    def hopf_params(
        self,
        *,
        amplitude: Mapping[str, float] | ArrayLike,
        phase: Mapping[str, float] | ArrayLike,
        offset: Mapping[str, float] | ArrayLike,
        frequency: float,
    ) -> HopfParams:
        """Encode the sine gait ``A sin(2π f t + φ) + C`` on this network.

        ``amplitude``, ``phase``, ``offset``: rad, by role or (N,) in node order; f in Hz.
        """
        src, dst, psi, beta = self.edge_arrays(phase)
        gamma_r, gamma_c = self.gains()
        return HopfParams.from_sine(
            self.node_values(amplitude, "amplitude"), self.node_values(phase, "phase"),
            self.node_values(offset, "offset"), frequency, src=src, dst=dst, beta=beta, psi=psi,
            gamma_r=gamma_r, gamma_c=gamma_c,
        )


def _loc(loc: tuple[int | str, ...]) -> str:
    """('edges', 3, 'beta') → 'edges[3].beta'."""
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _config_error(exc: ValidationError, file: str | None) -> ConfigError:
    """One ConfigError for a pydantic error: field of the first problem, all problems listed."""
    problems = []
    fields = []
    for err in exc.errors():
        cause = (err.get("ctx") or {}).get("error")
        if isinstance(cause, _FieldError):
            fields.append(cause.field)
            problems.append(str(cause))
            continue
        field = _loc(err["loc"])
        fields.append(field)
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = f"unknown key; allowed: {', '.join(_allowed_keys(err['loc']))}"
        problems.append(f"{msg} (got {err['input']!r})")
    message = problems[0]
    if len(problems) > 1:
        rest = zip(fields[1:], problems[1:], strict=True)
        message += "; also: " + "; ".join(f"{f}: {p}" for f, p in rest)
    return ConfigError(message, file=file, field=fields[0])


def _allowed_keys(loc: tuple[int | str, ...]) -> list[str]:
    """Field names of the model at ``loc`` (the parent of an unknown key)."""
    model: type[BaseModel] = CpgNetwork
    parts = list(loc[:-1])
    if parts[:1] == ["edges"]:
        model = CpgEdge
    elif parts[:1] == ["groups"]:
        model = CpgGroup
    elif parts[:1] == ["node_gains"]:
        model = NodeGains
    return list(model.model_fields)
