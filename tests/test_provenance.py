"""Which code computed a result: the package digest, result.json's provenance and the sweep key that refuses to
mix the results of two versions of liftpin."""

from __future__ import annotations

import shutil
from pathlib import Path

import casadi
import pinocchio

from liftpin import provenance as prov
from liftpin.sweep import population as popmod
from liftpin.sweep.population import load_population

REPO = Path(__file__).resolve().parents[1]


def _copy(tmp_path: Path) -> Path:
    root = tmp_path / "liftpin"
    shutil.copytree(prov.PACKAGE_DIR, root, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    return root


def test_the_digest_follows_every_byte_of_the_package_and_nothing_else(tmp_path) -> None:
    root = _copy(tmp_path)
    base = prov.digest_of(root)
    assert base == prov.code_digest()  # the copy is the installed package
    (root / "__pycache__").mkdir(exist_ok=True)
    (root / "__pycache__" / "x.cpython-311.pyc").write_bytes(b"\x00cache")
    (tmp_path / "outside.txt").write_text("not part of the package")
    assert prov.digest_of(root) == base  # caches and files beside the package do not count
    data = root / "data" / "subjects" / "subject8.toml"
    data.write_bytes(data.read_bytes() + b"\n")  # one byte more in a shipped data file
    changed = prov.digest_of(root)
    assert changed != base
    data.rename(data.with_name("subject9.toml"))  # the same bytes under another name
    assert prov.digest_of(root) not in (base, changed)


def test_provenance_names_the_libraries_that_decide_the_numbers() -> None:
    p = prov.provenance()
    assert p["casadi"] == casadi.__version__ and p["pinocchio"] == pinocchio.__version__
    assert p["code_sha256"] == prov.code_digest() and len(p["code_sha256"]) == 16
    assert isinstance(p["cores"], int) and p["cores"] >= 1


def test_a_code_change_changes_the_sweep_key(tmp_path, monkeypatch) -> None:
    path = tmp_path / "pop.toml"
    task = REPO / "pipelines" / "ayoub1998_sagittal5_16kg.toml"
    path.write_text(f'[sweep]\nname = "t"\ntask = "{task}"\n[population]\nsurvey = "ansur2"\nsamples = 3\nseed = 1\n')
    key = load_population(path).key
    assert load_population(path).key == key  # the same code and file: the same key (a sweep can resume)
    monkeypatch.setattr(popmod, "code_digest", lambda: "0" * 16)
    assert load_population(path).key != key  # another liftpin: another sweep, refused by the results store


KERNELS = """
import json
import casadi as ca
from liftpin.provenance import provenance
x = ca.SX.sym("x")
ca.nlpsol("s", "ipopt", {"x": x, "f": (x - 1) ** 2}, {"ipopt.print_level": 0, "print_time": False,
                                                      "ipopt.sb": "yes"})(x0=0)  # loads MUMPS and its BLAS
print(json.dumps(provenance()))
"""


def _provenance_in_fresh_process(coretype: str | None) -> dict:
    import json
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_CORETYPE"}
    if coretype:
        env["OPENBLAS_CORETYPE"] = coretype
    run = subprocess.run([sys.executable, "-c", KERNELS], check=True, env=env, capture_output=True, text=True)
    return json.loads(run.stdout.strip().splitlines()[-1])


def test_provenance_records_the_blas_kernels_that_ran() -> None:
    """result.json's provenance names the CPU and the kernel of every OpenBLAS loaded (NumPy's, SciPy's, and
    casadi's, which MUMPS uses): the floating-point order that decides which local optimum a solve reaches. The
    record follows the kernel actually loaded: asking OpenBLAS for another (``OPENBLAS_CORETYPE``) changes
    NumPy's entry and leaves casadi's (built for one kernel)."""
    import platform

    import pytest

    if platform.system() != "Linux" or platform.machine() != "x86_64":
        pytest.skip("the kernel names checked are x86_64 OpenBLAS's")
    default = _provenance_in_fresh_process(None)
    assert default["cpu"] and isinstance(default["blas_kernels"], dict)
    numpy_lib = next(n for n in default["blas_kernels"] if "openblas64" in n)
    casadi_lib = next(n for n in default["blas_kernels"] if "casadi" in n)
    asked = "Nehalem" if default["blas_kernels"][numpy_lib].lower() in ("katmai", "prescott") else "Prescott"
    other = _provenance_in_fresh_process(asked)
    assert other["blas_kernels"][numpy_lib] != default["blas_kernels"][numpy_lib], (default, other)
    assert other["blas_kernels"][casadi_lib] == default["blas_kernels"][casadi_lib]
