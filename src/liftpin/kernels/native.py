"""The native kernel library (``kernels.c``): built once per machine with the system C compiler, cached on disk by
the digest of its source, the compiler and the CPU, and loaded through ctypes.

The cache folder is ``$LIFTPIN_CACHE`` or ``~/.cache/liftpin`` (shared with the tapes of
:mod:`liftpin.kernels.tape`). Building takes about a second; a missing compiler is reported by name.
"""

from __future__ import annotations

import ctypes
import functools
import hashlib
import os
import platform
import shutil
import subprocess
from pathlib import Path

from liftpin.exceptions import LiftpinError

SOURCES = (Path(__file__).with_name("kernels.c"), Path(__file__).with_name("kkt.c"))
ABI_VERSION = 7  # lp_abi_version() of kernels.c
FLAGS = ("-O3", "-march=native", "-fPIC", "-shared", "-fno-fast-math", "-ffp-contract=off")


def cache_dir() -> Path:
    """Where compiled code is cached: ``$LIFTPIN_CACHE`` or ``~/.cache/liftpin``."""
    return Path(os.environ.get("LIFTPIN_CACHE", Path.home() / ".cache" / "liftpin"))


def compiler() -> str | None:
    """The C compiler found on PATH (``$CC``, gcc, cc or clang), or None."""
    for cc in (os.environ.get("CC"), "gcc", "cc", "clang"):
        if cc and shutil.which(cc):
            return cc
    return None


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


P = ctypes.c_void_p
I64 = ctypes.c_int64


def _casadi_lapack() -> Path:
    """casadi's bundled OpenBLAS (with LAPACK), the file its MUMPS and IPOPT load (``.so.0``): the KKT solver
    links to the same one, so that it shares its single-thread setting and its one kernel."""
    import casadi

    folder = Path(casadi.__file__).parent
    for name in ("libcasadi-tp-openblas.so.0", "libcasadi-tp-openblas.so", "libcasadi-tp-openblas.dylib"):
        if (folder / name).is_file():
            return folder / name
    raise LiftpinError(f"casadi's OpenBLAS (libcasadi-tp-openblas) was not found in {folder}")


@functools.cache
def library_path() -> Path:
    """The kernel library's file (built into the cache on first use)."""
    cc = compiler()
    if cc is None:
        raise LiftpinError("liftpin's native kernels need a C compiler (gcc, cc or clang) on PATH, or $CC")
    lapack = _casadi_lapack()
    source = b"".join(p.read_bytes() for p in SOURCES)
    link = (f"-L{lapack.parent}", f"-l:{lapack.name}", f"-Wl,-rpath,{lapack.parent}", "-lm")
    key = hashlib.sha256(source + " ".join((cc, *FLAGS, *link, _cpu(), platform.machine())).encode()).hexdigest()[:20]
    folder = cache_dir()
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"kernels_{key}.so"
    if not path.is_file():
        partial = folder / f"kernels_{key}.{os.getpid()}.so"
        run = subprocess.run([cc, *FLAGS, *(str(p) for p in SOURCES), "-o", str(partial), *link],
                             capture_output=True, text=True)
        if run.returncode != 0:
            raise LiftpinError(f"building liftpin's native kernels with {cc} failed: {run.stderr[-2000:]}")
        partial.replace(path)
    return path


@functools.cache
def library() -> ctypes.CDLL:
    """The loaded kernel library (built into the cache on first use)."""
    path = library_path()
    lib = ctypes.CDLL(str(path))
    if lib.lp_abi_version() != ABI_VERSION:
        raise LiftpinError(f"the cached kernel library {path} is of another version; delete it to rebuild")
    lib.lp_tape_eval.restype = ctypes.c_int
    lib.lp_tape_eval.argtypes = [I64, P, P, P, P, P, I64, P, P, P]
    lib.lp_scatter.restype = None
    lib.lp_scatter.argtypes = [I64, P, P, P, P, P]
    lib.lp_hess_assemble.restype = None
    lib.lp_hess_assemble.argtypes = [I64, I64, I64, P, P, P, P, P, P, I64, P]
    lib.lp_gather_clear.restype = None
    lib.lp_gather_clear.argtypes = [I64, P, P, P]
    return lib


def ptr(array) -> int:
    """The data pointer of a C-contiguous NumPy array (for the ctypes calls)."""
    return array.ctypes.data
