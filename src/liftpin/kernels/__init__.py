"""Numerical kernels for CasADi functions: batched evaluation of SX instruction tapes and the sparse chain rule
that assembles per-node derivatives (native code built once per machine, :mod:`.native`)."""

from liftpin.kernels.native import cache_dir, compiler
from liftpin.kernels.tape import Pattern, Tape

__all__ = ["Pattern", "Tape", "cache_dir", "compiler"]
