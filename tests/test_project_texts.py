"""The project's texts say what is true, never what changed: no history in tracked files.

Comments, docstrings, docs, benchmarks, robot READMEs and test names explain what the code
does and why. A phrase that dates a text (a work session or an issue number named, "no
longer", "older folders still resume") is a defect: state the rule instead ("absent means
horizontal: folders written without this key resume"). The scan reads every tracked
``*.md``, ``*.py`` and ``*.toml`` file of the git checkout (``git ls-files``); outside a
checkout it is skipped.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
THIS = Path(__file__).resolve()

#: (name, pattern): phrases that tell history. Kept narrow, so that "the earlier of two times",
#: "a gait used to move the robot" or ``Session`` stay legitimate.
HISTORY = [
    ("a session", r"\b(this|that|previous|earlier|last|next|later|another|three|two|several)"
                  r" sessions?\b|\bsession's (code|ranges?|work)\b"),
    ("an issue number", r"\bissues? #?\d+"),
    ("older folders", r"\bolder (folders?|versions?|runs?|code|commits?|stores?)\b"),
    ("no longer", r"\bno longer\b"),
    ("used to", r"\bused to (be|overwrite|collide|fail|pass|have|run in)\b"),
    ("previously", r"\b(previously|formerly)\b"),
    ("previous version", r"\bprevious (sessions?|versions?|commits?|code|ranges?)\b"),
    ("earlier version", r"(\ban|\bthe|'s) earlier (sessions?|versions?|commits?|code|column"
                        r"|name|push|measurements?|probe|ranges?)\b"
                        r"|\bearlier (versions|measurements)\b"),
    ("got faster", r"\bgot (faster|slower|better|worse)\b"),
    ("before this work", r"\bbefore (this|the|issue \d+'s) (session|change|fix|commit|work)\b"),
    ("marked new", r"(?<!\w)\(new\)"),
]
PATTERNS = [(name, re.compile(rx, re.IGNORECASE)) for name, rx in HISTORY]


def history_phrases(text: str) -> list[tuple[int, str, str]]:
    """Every (line number, phrase name, line) of ``text`` that tells history."""
    return [(no, name, line.strip()) for no, line in enumerate(text.splitlines(), 1)
            for name, rx in PATTERNS if rx.search(line)]


@pytest.mark.parametrize("text", [
    "in brackets, the previous " "session's ranges", "issue " "12 part 5", "(issue " "11: 60 s)",
    "absent means horizontal: older folders still resume", "the earlier column name",
    "visual geometry no longer collides", "the sine loop got faster this " "session",
    "earlier " "session", "resumed over three sessions", "Previously the store was flat",
    "the copy used to overwrite the first", "under the earlier push (2.72 N)",
    "the check's earlier push", "before issue " "8's work", "Earlier measurements on a biped",
    "`robot gait` (new)", "kept for earlier versions' readers",
])
def test_history_is_flagged(text: str) -> None:
    assert history_phrases(text), text


@pytest.mark.parametrize("text", [
    "the earlier of two times", "A small gait used to move the robot", "Session(name, robot)",
    "a session of their own (start_new_session=True)", "@pytest.mark.skip(scope='session')",
    "no push before this controller time, s", "issues show N", "a new run directory",
    "than the previous step", "flat(new)", "the ZMP is earlier than the CoP", "longer than 60 s",
])
def test_plain_text_is_not_flagged(text: str) -> None:
    assert not history_phrases(text), history_phrases(text)


def tracked_texts() -> list[Path]:
    """The tracked ``*.md``, ``*.py`` and ``*.toml`` files of the checkout, this file left out."""
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    out = subprocess.run(["git", "ls-files", "-z", "--", "*.md", "*.py", "*.toml"], cwd=ROOT,
                         capture_output=True, text=True)
    if out.returncode != 0:
        pytest.skip(f"git ls-files failed: {out.stderr.strip()}")
    paths = [ROOT / p for p in out.stdout.split("\0") if p]
    return [p for p in paths if p.resolve() != THIS and p.is_file()]


def test_tracked_texts_tell_no_history() -> None:
    hits = [f"{p.relative_to(ROOT)}:{no}: [{name}] {line}"
            for p in tracked_texts()
            for no, name, line in history_phrases(p.read_text(encoding="utf-8", errors="replace"))]
    assert not hits, "history in the project's texts (say what is true now):\n" + "\n".join(hits)
