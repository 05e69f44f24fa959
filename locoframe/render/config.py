"""The video options of the command line (``walk --video``, ``render``), as pydantic types for
the commands' config models: checked before anything is simulated."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

from pydantic import AfterValidator, BeforeValidator

from locoframe.render.video import VIDEO_SUFFIXES


def _video_file(value: str) -> str:
    if Path(value).suffix.lower() not in VIDEO_SUFFIXES:
        raise ValueError(f"{value!r} is not a video file name; allowed: a name ending in "
                         f"{' or '.join(VIDEO_SUFFIXES)}")
    return value


def _size_text(value: Any) -> Any:
    """``"320x240"`` (the flag's form) or ``[320, 240]`` (a config file's)."""
    if isinstance(value, str):
        try:
            w, h = (int(t) for t in value.lower().split("x"))
        except ValueError:
            raise ValueError(f"{value!r} is not a size; expected WIDTHxHEIGHT in pixels, "
                             "e.g. 320x240") from None
        return (w, h)
    return value


def _even_size(value: tuple[int, int]) -> tuple[int, int]:
    for v in value:
        if not (16 <= v <= 4096 and v % 2 == 0):
            raise ValueError(f"{value[0]}x{value[1]}: each side must be an even number of "
                             "pixels from 16 to 4096 (H.264 needs even sizes)")
    return value


#: A video file name: ``.mp4`` (H.264) or ``.gif``.
VideoFile = Annotated[str, AfterValidator(_video_file)]
#: A pane size in pixels, ``WIDTHxHEIGHT``.
VideoSize = Annotated[tuple[int, int], BeforeValidator(_size_text), AfterValidator(_even_size)]
