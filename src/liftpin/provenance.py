"""Which code, libraries and machine computed a result.

:func:`provenance` goes into every ``result.json`` (key ``provenance``), and :func:`code_digest` with the solver
libraries' versions into a population sweep's key, so that a sweep resumed after a code change is refused
instead of mixing results of two versions of liftpin.

The code digest is the SHA-256 of every file of the installed ``liftpin`` package (sources and the data files
shipped in it: populations, subjects, strength tables), by path relative to the package and content, caches
(``__pycache__``, ``*.pyc``) left out. It changes with any edit of the package, a comment too, and never with
anything outside it (pipelines, tests, README).
"""

from __future__ import annotations

import functools
import hashlib
import os
import platform
from importlib import metadata
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def _package_files(root: Path) -> list[Path]:
    return sorted(p for p in root.rglob("*") if p.is_file() and "__pycache__" not in p.parts
                  and p.suffix not in (".pyc", ".pyo"))


def digest_of(root: Path) -> str:
    """SHA-256 [hex, 16 digits] of the files under ``root`` (relative path and bytes of each, in sorted order)."""
    h = hashlib.sha256()
    for path in _package_files(root):
        h.update(path.relative_to(root).as_posix().encode() + b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]


@functools.cache
def code_digest() -> str:
    """:func:`digest_of` the installed liftpin package (computed once per process)."""
    return digest_of(PACKAGE_DIR)


def library_versions() -> dict[str, str]:
    """Versions of liftpin and of the libraries that decide its numbers (CasADi with its IPOPT, Pinocchio,
    NumPy)."""
    import casadi
    import numpy
    import pinocchio

    try:
        own = metadata.version("liftpin")
    except metadata.PackageNotFoundError:  # pragma: no cover (run from a source tree without an install)
        own = "not installed"
    return {"liftpin": own, "casadi": casadi.__version__, "pinocchio": pinocchio.__version__,
            "numpy": numpy.__version__}


def cpu_model() -> str:
    """The CPU's model name (Linux ``/proc/cpuinfo``; elsewhere what :mod:`platform` says)."""
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def mapped_casadi_openblas() -> set[str]:
    """The paths of casadi's bundled OpenBLAS copies mapped into this process (``libcasadi-tp-openblas*``; read
    from ``/proc/self/maps``, empty where there is none, or off Linux)."""
    try:
        with open("/proc/self/maps", encoding="utf-8") as maps:
            return {line.split(maxsplit=5)[5].strip() for line in maps
                    if "libcasadi-tp-openblas" in line and len(line.split(maxsplit=5)) == 6}
    except OSError:  # not Linux
        return set()


def blas_kernels() -> dict[str, str]:
    """The kernel each OpenBLAS library loaded in this process runs, by file name: NumPy's and SciPy's choose it
    by CPU at load time (or as ``OPENBLAS_CORETYPE`` says), casadi's (which MUMPS uses) is built for one. The same
    tree and wheels give different optima on machines whose kernels differ, since the floating-point sums
    differ (README, "Reproducibility across machines")."""
    import ctypes

    from threadpoolctl import threadpool_info

    out = {Path(lib["filepath"]).name: str(lib.get("architecture")) for lib in threadpool_info()
           if lib.get("internal_api") == "openblas"}
    for path in sorted(mapped_casadi_openblas()):
        try:
            name = ctypes.CDLL(path).openblas_get_corename
        except (OSError, AttributeError):
            continue
        name.restype = ctypes.c_char_p
        out[Path(path).name] = name().decode()
    return out


def provenance() -> dict[str, object]:
    """The ``provenance`` entry of ``result.json``: library versions, the code digest, Python, the machine
    (architecture, CPU model, core count) and the OpenBLAS kernels loaded (:func:`blas_kernels`)."""
    return {**library_versions(), "code_sha256": code_digest(), "python": platform.python_version(),
            "machine": platform.machine(), "cpu": cpu_model(), "cores": os.cpu_count(),
            "blas_kernels": blas_kernels()}
