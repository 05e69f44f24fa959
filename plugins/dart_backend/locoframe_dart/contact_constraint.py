"""DART's contact constraint parameters (ERP, CFM, error allowance), reached with ctypes."""

from __future__ import annotations

import ctypes
from typing import ClassVar

from locoframe.errors import ModelLoadError
from locoframe_dart.engine import dartpy


class _ContactConstraintGlobals:
    """DART's contact ERP / CFM / error allowance: process-wide statics of
    ``dart::constraint::ContactConstraint`` that dartpy does not bind. They are set through the
    (exported, public) C++ static setters in dartpy's own shared object with ctypes."""

    _PREFIX: ClassVar[str] = "_ZN4dart10constraint17ContactConstraint"
    _NAMES: ClassVar[dict[str, tuple[str, str]]] = {
        "erp": ("26setErrorReductionParameterEd", "26getErrorReductionParameterEv"),
        "cfm": ("24setConstraintForceMixingEd", "24getConstraintForceMixingEv"),
        "allowance": ("17setErrorAllowanceEd", "17getErrorAllowanceEv")}

    def __init__(self) -> None:
        self._fns: dict | None = None
        self.active: tuple[float, float, float] | None = None  # (erp, cfm, allowance) in effect

    def _load(self) -> dict:
        if self._fns is None:
            try:
                lib = ctypes.CDLL(dartpy.__file__)  # the already-loaded module: same statics
                fns = {}
                for key, (setter, getter) in self._NAMES.items():
                    fset = getattr(lib, self._PREFIX + setter)
                    fset.restype, fset.argtypes = None, [ctypes.c_double]
                    fget = getattr(lib, self._PREFIX + getter)
                    fget.restype, fget.argtypes = ctypes.c_double, []
                    fns[key] = (fset, fget)
            except (OSError, AttributeError) as exc:
                raise ModelLoadError(f"dartpy {dartpy.__version__}: cannot reach DART's "
                                     f"ContactConstraint parameters ({exc}); this backend is "
                                     "tested with dartpy 6.20") from exc
            self._fns = fns
        return self._fns

    def get(self) -> dict[str, float]:
        """The values now in effect."""
        return {k: float(fget()) for k, (_, fget) in self._load().items()}

    def apply(self, values: tuple[float, float, float]) -> None:
        """Set (erp, cfm, allowance) for every DART world of this process."""
        fns = self._load()
        for key, value in zip(("erp", "cfm", "allowance"), values, strict=True):
            fns[key][0](value)
            if fns[key][1]() != value:
                raise ModelLoadError(f"DART did not accept contact {key} = {value}")
        self.active = values


_CONTACT = _ContactConstraintGlobals()
