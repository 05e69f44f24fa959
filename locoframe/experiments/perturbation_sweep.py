"""The perturbations of a stability sweep (docs/stability.md §5): one swept by level, others
fixed (``--set NAME.level=X`` or ``--set NAME.FIELD=X``).

The sweep's level axis is the swept perturbation's ``level`` field (``Perturbation.level``, in
its ``unit``); ``push`` is the thesis' random pushes, whose levels are forces (N). The spec
records ``perturbation`` (absent: push, so sweep folders written without it resume as the push
sweeps they are), ``perturbation_params`` (its other fields) and ``fixed`` (name -> params of
each perturbation held fixed). Everything is validated here, before anything is simulated: an
unknown name or field, or a bad value, is one :class:`~locoframe.errors.ConfigError`.
"""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from locoframe.errors import ConfigError
from locoframe.perturbation import Perturbation
from locoframe.registry import get_registry

PUSH = "push"


def perturbation_class(name: str) -> type[Perturbation]:
    """The registered perturbation ``name`` (aliases too) that a sweep can vary (has a
    ``level``)."""
    cls = get_registry().get("perturbations", name)
    if cls.level is None:
        raise ConfigError(f"perturbation {name!r} has no level to sweep or set",
                          field="perturbation")
    return cls


def parse_set(items: list[str]) -> dict[str, dict[str, Any]]:
    """``--set`` items ``NAME.FIELD=VALUE`` (FIELD ``level``: the perturbation's level field)
    -> name -> {field: value}; values are numbers where they parse as such."""
    out: dict[str, dict[str, Any]] = {}
    for item in items:
        key, eq, value = item.partition("=")
        name, dot, field = key.strip().rpartition(".")
        if not (eq and dot and name and field):
            raise ConfigError(f"--set {item!r}: expected NAME.FIELD=VALUE, e.g. "
                              "sensor-noise.level=0.05", field="set")
        cls = perturbation_class(name)
        field = cls.level if field == "level" else field
        out.setdefault(cls.name, {})[field] = _number(value.strip())
    return out


def _number(text: str) -> Any:
    try:
        return int(text)
    except ValueError:
        try:
            return float(text)
        except ValueError:
            return text


def sweep_spec(perturbation: str, levels: list[float],
               params: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The spec keys of a sweep of ``perturbation`` over ``levels``, ``params`` (from
    :func:`parse_set`) giving the swept one's other fields and the fixed ones; every
    perturbation built once per level to validate it. Empty for a plain push sweep."""
    cls = perturbation_class(perturbation)
    own = dict(params.get(cls.name, {}))
    if cls.level in own:
        raise ConfigError(f"--set {cls.name}.level: {cls.name!r} is the swept perturbation; "
                          "its levels are --levels", field="set")
    fixed = {n: p for n, p in params.items() if n != cls.name}
    for name, p in fixed.items():
        other = perturbation_class(name)
        if other.level not in p:
            raise ConfigError(f"--set {name}: a fixed perturbation needs its level "
                              f"({name}.level=X, {other.unit})", field="set")
        _build(other, p)
    for level in levels:
        _build(cls, {**own, cls.level: level})
    spec: dict[str, Any] = {}
    if cls.name != PUSH or own:
        spec["perturbation"] = cls.name
    if own:
        spec["perturbation_params"] = own
    if fixed:
        spec["fixed"] = fixed
    return spec


def _build(cls: type[Perturbation], params: dict[str, Any]) -> Perturbation:
    try:
        return cls(params)
    except ValidationError as exc:
        err = exc.errors()[0]
        where = ".".join(str(x) for x in err["loc"])
        raise ConfigError(f"perturbation {cls.name!r}: {where} = {err.get('input')!r}: "
                          f"{err['msg']}", field=f"{cls.name}.{where}") from None


def run_perturbations(spec: dict[str, Any], level: float) -> list[Perturbation]:
    """The perturbations of one run at ``level``: the swept one first, then the fixed ones.
    Push sweeps push from ``start_s`` in ``push_direction``, as the thesis' sweep does."""
    name = spec.get("perturbation", PUSH)
    cls = perturbation_class(name)
    own = dict(spec.get("perturbation_params", {}))
    if cls.name == PUSH:
        own = {"start_s": spec["start_s"],
               "direction": spec.get("push_direction", "horizontal"), **own}
    out = [_build(cls, {**own, cls.level: level})]
    for other, params in spec.get("fixed", {}).items():
        ocls = perturbation_class(other)
        if ocls.name == PUSH:
            params = {"start_s": spec["start_s"], **params}
        out.append(_build(ocls, params))
    return out


def level_unit(spec: dict[str, Any]) -> tuple[str, str]:
    """The swept perturbation's name and its level's unit."""
    cls = perturbation_class(spec.get("perturbation", PUSH))
    return cls.name, cls.unit


def harsher(spec: dict[str, Any]) -> int:
    """+1 where a higher level of the swept perturbation is harsher, −1 where a lower one is."""
    return perturbation_class(spec.get("perturbation", PUSH)).harsher


def success_levels_along(levels: list[float], sign: int, *curves: Any) -> list[dict[str, Any]]:
    """:func:`~locoframe.analysis.success.success_levels` read in the direction of harshness
    (``sign`` −1: from the highest level down), levels reported as given."""
    from locoframe.analysis.success import success_levels

    out = success_levels([sign * x for x in levels], *curves)
    if sign == 1:
        return out

    def flip(v: float | None) -> float | None:
        return None if v is None else -v

    return [{**d, "force_n": flip(d["force_n"]), "force_ci": [flip(v) for v in d["force_ci"]],
             "last_at_or_above": flip(d["last_at_or_above"])} for d in out]
