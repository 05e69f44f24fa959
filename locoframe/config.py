"""Reading TOML files and validating them with pydantic, with errors that name file and field."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from locoframe.errors import ConfigError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

M = TypeVar("M", bound=BaseModel)


def load_toml(path: str | Path) -> dict[str, Any]:
    """Parse a TOML file; a missing or malformed file raises :class:`ConfigError`."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError("is a folder; expected a TOML file", file=str(path))
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError as exc:
        raise ConfigError("file not found", file=str(path)) from exc
    except OSError as exc:
        raise ConfigError(f"cannot be read: {exc.strerror or exc}", file=str(path)) from exc
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"not valid TOML: {exc}", file=str(path)) from exc
    except UnicodeDecodeError as exc:  # TOML is UTF-8 text
        raise ConfigError(f"not a TOML file: byte {exc.start} is not UTF-8 text (a binary "
                          "file?)", file=str(path)) from exc


def validate(model: type[M], data: dict[str, Any], *, file: str | Path | None = None,
             context: dict[str, Any] | None = None) -> M:
    """Validate ``data`` as ``model`` (``context``: pydantic's validation context); the
    first error becomes a :class:`ConfigError`.

    The message names the field (dotted path), the bad value and what was expected.
    """
    try:
        return model.model_validate(data, context=context)
    except ValidationError as exc:
        err = exc.errors()[0]
        field = ".".join(str(p) for p in err["loc"]) or None
        value = err.get("input")
        shown = "" if err["type"] == "missing" or isinstance(value, dict) else (
            f" (got {_short(value)})")  # a whole object (a model's own check): not repeated
        allowed = ""
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = "unknown key"
            allowed = f"; allowed: {', '.join(_allowed_keys(model, err['loc'][:-1]))}"
        raise ConfigError(f"{msg}{shown}{allowed}", file=file and str(file),
                          field=field) from None


def _short(value: Any, limit: int = 100) -> str:
    """``repr(value)``, cut to ``limit`` characters."""
    text = repr(value)
    return text if len(text) <= limit else f"{text[:limit - 3]}..."


def _allowed_keys(model: type[BaseModel], loc: tuple) -> list[str]:
    """Keys of the (nested) model at ``loc`` as written in a file (aliases), as far as it can
    be followed."""
    for part in loc:
        field = model.model_fields.get(str(part)) if isinstance(part, str) else None
        sub = getattr(field, "annotation", None) if field else None
        if not (isinstance(sub, type) and issubclass(sub, BaseModel)):
            break
        model = sub
    return sorted(f.alias or name for name, f in model.model_fields.items())


def load_model(model: type[M], path: str | Path, context: dict[str, Any] | None = None) -> M:
    """Load a TOML file and validate it as ``model``."""
    return validate(model, load_toml(path), file=path, context=context)
