"""Writing TOML text by hand (with comments) from values that may hold any text.

Names that locoframe writes into a TOML file (a robot's joint and link names, a model's name,
a gait's name) come from files a user was given, so every string goes through one escaping
routine (TOML 1.0 basic strings), every key is a bare key or quoted the same way, and comments
are kept to one line: a name holding ``"``, a newline, ``]`` or ``=`` stays one value and adds
no key.
"""

from __future__ import annotations

import math
import re
from typing import Any

_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")
_SHORT = {"\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r", '"': '\\"',
          "\\": "\\\\"}


def _escape_char(c: str, *, comment: bool = False) -> str:
    code = ord(c)
    if 0xD800 <= code <= 0xDFFF:  # a lone surrogate (an undecodable file name) is no character
        return "\ufffd"
    if code < 0x20 or code == 0x7F:
        if comment and c == "\t":
            return c
        return _SHORT.get(c) or f"\\u{code:04x}"
    if not comment and c in _SHORT:
        return _SHORT[c]
    return c


def toml_string(text: str) -> str:
    """``text`` as a TOML basic string (quoted, every special character escaped)."""
    return '"' + "".join(_escape_char(c) for c in text) + '"'


def toml_comment(text: str) -> str:
    """``text`` as one ``#`` comment line: control characters (newlines too) escaped."""
    return "# " + "".join(_escape_char(c, comment=True) for c in text)


def toml_key(key: str) -> str:
    """A bare key if ``key`` is one, else ``key`` quoted."""
    return key if _BARE_KEY.fullmatch(key) else toml_string(key)


def toml_value(v: Any) -> str:
    """A TOML value: string, bool, int, finite float or a list of them."""
    if isinstance(v, str):
        return toml_string(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
        return repr(v)
    raise TypeError(f"no TOML value for {type(v).__name__}")


def toml_pair(key: str, value: Any) -> str:
    """One ``key = value`` line."""
    return f"{toml_key(key)} = {toml_value(value)}"


_TABLE_LINE = re.compile(r"\s*\[")
_KEY_LINE = re.compile(r"\s*(?:[A-Za-z0-9_-]+|\"[^\"]*\")\s*=")


def with_top_level_pair(text: str, key: str, value: Any) -> str:
    """``text`` (a TOML file's) with ``key = value`` in its root table: the line of ``key``
    there replaced, or a line added after the root table's last ``key = ...`` line. Comments
    and every other line are kept as they are. The caller parses the result to confirm it (a
    multi-line value in the root table can mislead this line-wise edit)."""
    lines = text.splitlines(keepends=True)
    end = next((i for i, line in enumerate(lines) if _TABLE_LINE.match(line)), len(lines))
    pair = toml_pair(key, value) + "\n"
    own = re.compile(rf"\s*{re.escape(toml_key(key))}\s*=")
    for i in range(end):
        if own.match(lines[i]):
            lines[i] = pair
            return "".join(lines)
    last = max((i for i in range(end) if _KEY_LINE.match(lines[i])), default=-1)
    if last >= 0 and not lines[last].endswith("\n"):
        lines[last] += "\n"
    lines.insert(last + 1, pair)
    return "".join(lines)
