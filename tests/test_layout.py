"""The data flow one way: config → body → dynamics → problem → solve → solution → results/plots/report/export.
Parsed from the imports of each module: no stage imports a later one, and the writers never reach into the
problem (they read a Solution and files)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "liftpin"
STAGES = {  # module (or package) -> stage number
    "exceptions": 0, "config": 0, "outputs": 0, "task": 0, "subject": 0, "experiment": 0, "constraint_words": 0,
    "provenance": 0,  # which code and libraries computed a result
    "anthropometry": 1, "skeletons": 1, "urdf": 1, "model": 1, "strength": 1, "reports": 1,
    "dynamics": 2,
    "kernels": 2,  # native numerical kernels: instruction tapes, sparse assembly, the KKT solver
    "problem": 3,
    "progress": 3,  # the IPOPT iteration callback
    "solution": 4, "solve": 5, "folder": 5, "static_ends": 5,
    "results": 6, "plots": 6, "report": 6, "export": 6, "opensim_tools": 6, "muscles": 7, "calibrate": 7, "sweep": 7,
    "cli": 8,
}
STAGES["api"] = 7  # liftpin.load_task / predict / write
WRITERS = ("results", "plots", "report", "export")
# allowed on purpose: the configuration checks a model name against the registry of skeletons
EXCEPTIONS = {("task", "skeletons")}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("liftpin."):
            out.add(node.module.split(".")[1])
        elif isinstance(node, ast.ImportFrom) and node.module == "liftpin":
            out.update(alias.name if alias.name in STAGES else "api" for alias in node.names)
        elif isinstance(node, ast.Import):
            out.update(a.name.split(".")[1] for a in node.names if a.name.startswith("liftpin."))
    return out


def _modules() -> list[tuple[str, Path]]:
    out = []
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC)
        if rel.name == "__init__.py" and len(rel.parts) == 1:
            continue  # the package's public API (liftpin.load_task/predict/write) spans the stages
        out.append((rel.parts[0].removesuffix(".py"), path))
    return out


@pytest.mark.parametrize("stage,path", _modules(), ids=lambda v: str(v))
def test_no_module_imports_a_later_stage(stage: str, path: Path) -> None:
    assert stage in STAGES, f"{path}: add its stage to STAGES"
    for imported in _imports(path):
        if (stage, imported) in EXCEPTIONS or (imported == "opensim_tools" and stage in ("export", "report")):
            continue
        assert imported in STAGES, (path, imported)
        assert STAGES[imported] <= STAGES[stage] or imported == stage, (
            f"{path.relative_to(SRC)} ({stage}) imports {imported}, a later stage")


def test_writers_never_import_the_problem_or_the_solver() -> None:
    for stage, path in _modules():
        if stage in WRITERS:
            bad = _imports(path) & {"problem", "solve", "dynamics"}
            assert not bad, f"{path.relative_to(SRC)} imports {bad}"
