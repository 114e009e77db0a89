"""``benchmarks/readme_blocks.py``: a block is replaced between its markers and nothing else changes; writers
running side by side (``make readme``'s two lanes) never lose each other's block."""

from __future__ import annotations

import multiprocessing
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))

import readme_blocks  # noqa: E402

TEXT = "intro\n<!-- a:start -->\nold a\n<!-- a:end -->\nmiddle\n<!-- b:start -->\nold b\n<!-- b:end -->\nend\n"


def _writer(name: str, path: str, rounds: int) -> None:
    for k in range(rounds):
        readme_blocks.write_block(name, f"{name} {k}\n" + "x" * 20000, Path(path))


def test_write_block_replaces_only_its_block(tmp_path) -> None:
    readme = tmp_path / "README.md"
    readme.write_text(TEXT)
    readme_blocks.write_block("a", "new a\n\n", readme)
    assert readme.read_text() == TEXT.replace("old a", "new a")
    assert readme_blocks.read_block("a", readme) == "\nnew a\n"
    readme.write_text(TEXT.replace("<!-- b:end -->\n", ""))
    with pytest.raises(SystemExit, match="b:start"):
        readme_blocks.write_block("b", "new b", readme)
    assert readme.read_text() == TEXT.replace("<!-- b:end -->\n", "")  # left unchanged


def test_side_by_side_writers_keep_both_blocks(tmp_path) -> None:
    readme = tmp_path / "README.md"
    readme.write_text(TEXT)
    ctx = multiprocessing.get_context("spawn")
    procs = [ctx.Process(target=_writer, args=(name, str(readme), 200)) for name in ("a", "b")]
    for p in procs:
        p.start()
    for p in procs:
        p.join(120)
        assert p.exitcode == 0
    text = readme.read_text()
    assert text.startswith("intro\n") and text.endswith("end\n") and "\nmiddle\n" in text
    assert readme_blocks.read_block("a", readme).startswith("\na 199\n")
    assert readme_blocks.read_block("b", readme).startswith("\nb 199\n")
