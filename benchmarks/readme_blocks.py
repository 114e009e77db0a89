"""The generated blocks of README.md: text between ``<!-- NAME:start -->`` and ``<!-- NAME:end -->`` that a script
in ``benchmarks/`` rewrites (results, cmc, checks, sensitivity, calibration, sweep). One reader and one writer, so
every script refuses missing markers the same way and never touches the text around its block; and the commit
stamp the blocks carry. Writers take an exclusive lock on the README, so that scripts run side by side (``make
readme``'s two lanes) never lose each other's block."""

from __future__ import annotations

import fcntl
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
README = REPO / "README.md"


def tree_commit() -> str:
    """The short commit of the tree a measurement runs on, ``+changes`` when ``src/`` has uncommitted changes
    (``unknown`` outside git). Take it before measuring."""
    try:
        text = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=no", "src"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return text + ("+changes" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def machine() -> str:
    """The CPU model and core count of this machine, for a block's header ("AMD EPYC, 2 cores"): results differ
    between machines at the level of local optima (README, "Reproducibility across machines")."""
    import os

    from liftpin.provenance import cpu_model

    return f"{cpu_model()}, {os.cpu_count()} cores"


def markers(name: str) -> tuple[str, str]:
    """The start and end markers of block ``name``."""
    return f"<!-- {name}:start -->", f"<!-- {name}:end -->"


def _body(text: str, name: str, readme: Path) -> str:
    """The body of block ``name`` in ``text`` (the contents of ``readme``); SystemExit naming the block when its
    markers are missing, doubled or out of order."""
    start, end = markers(name)
    if text.count(start) != 1 or text.count(end) != 1 or text.index(start) > text.index(end):
        raise SystemExit(f"{readme}: needs the markers {start} ... {end} exactly once; README.md left unchanged")
    return text.split(start, 1)[1].split(end, 1)[0]


def read_block(name: str, readme: Path = README) -> str:
    """The current body of block ``name`` (between its markers); SystemExit naming the block when absent."""
    return _body(readme.read_text(encoding="utf-8"), name, readme)


def write_block(name: str, body: str, readme: Path = README) -> None:
    """Replace the body of block ``name`` by ``body`` (markers kept, one newline around it), under an exclusive
    lock on ``readme`` (read, replace and write as one step against other writers)."""
    with readme.open("r+", encoding="utf-8") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)  # released when the file closes
        text = handle.read()
        _body(text, name, readme)  # refuses a missing or doubled block before anything is written
        start, end = markers(name)
        head, rest = text.split(start, 1)
        _, tail = rest.split(end, 1)
        handle.seek(0)
        handle.write(f"{head}{start}\n{body.strip(chr(10))}\n{end}{tail}")
        handle.truncate()
