"""CasADi SX functions as instruction tapes, evaluated at many points at once by the native kernel library.

CasADi's own virtual machine interprets an SX function one point at a time: for the 3D node Hessian
(1.77 million instructions) that is about 11 ms a point, and a map over 16 nodes takes 16 times as long. A
:class:`Tape` is the same algorithm (CasADi's instruction list: operation, operands, result register) evaluated
by ``lp_tape_eval`` for all points of a batch together, each instruction once for the whole batch, so the cost
of decoding it is shared: 16 nodes of the 3D Hessian take about 29 ms instead of 200 ms, with the same bits as
CasADi's result (tests/test_kernels.py). No code is generated or compiled per function, which the 3D Hessian
would not allow (gcc ran out of memory on it; split in pieces it took 8.7 minutes at ``-O1``).

A tape is extracted from its function once (about 3.5 µs an instruction, through CasADi's instruction API) and
cached on disk under a key the caller gives (:meth:`Tape.cached`), so that on a hit the SX function itself need
not even be built.
"""

from __future__ import annotations

import hashlib
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from liftpin.exceptions import LiftpinError
from liftpin.kernels import native

OP_CONST, OP_INPUT, OP_OUTPUT = 44, 45, 46
TAPE_FORMAT = 2  # bump when the stored arrays change



def _operation_codes() -> dict[str, int]:
    """The operation codes the installed CasADi gives, probed on one-instruction functions (kernels.c hard-codes
    CasADi's; :func:`check_operation_codes` compares them)."""
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    probes = {"add": x + y, "sub": x - y, "mul": x * y, "div": x / y, "neg": -x, "exp": ca.exp(x),
              "log": ca.log(x), "pow": x**y, "constpow": x**2.5, "sqrt": ca.sqrt(x), "sq": x**2, "twice": 2 * x,
              "sin": ca.sin(x), "cos": ca.cos(x), "tan": ca.tan(x), "asin": ca.asin(x), "acos": ca.acos(x),
              "atan": ca.atan(x), "lt": x < y, "le": x <= y, "eq": x == y, "ne": x != y, "not": ca.logic_not(x),
              "and": ca.logic_and(x, y), "or": ca.logic_or(x, y), "floor": ca.floor(x), "ceil": ca.ceil(x),
              "fmod": ca.fmod(x, y), "fabs": ca.fabs(x), "sign": ca.sign(x), "copysign": ca.copysign(x, y),
              "if_else_zero": ca.if_else(x, y, 0), "erf": ca.erf(x), "fmin": ca.fmin(x, y),
              "fmax": ca.fmax(x, y), "inv": 1 / x, "sinh": ca.sinh(x), "cosh": ca.cosh(x), "tanh": ca.tanh(x),
              "asinh": ca.asinh(x), "acosh": ca.acosh(x), "atanh": ca.atanh(x), "atan2": ca.atan2(x, y),
              "log1p": ca.log1p(x), "expm1": ca.expm1(x), "hypot": ca.hypot(x, y)}
    codes = {}
    for name, expr in probes.items():
        f = ca.Function("probe", [x, y], [expr])
        ops = [f.instruction_id(k) for k in range(f.n_instructions())]
        codes[name] = next(op for op in ops if op not in (OP_CONST, OP_INPUT, OP_OUTPUT))
    return codes


# the codes kernels.c implements (casadi/core/calculus.hpp, CasADi 3.6 to 3.8)
KNOWN_CODES = {"add": 1, "sub": 2, "mul": 3, "div": 4, "neg": 5, "exp": 6, "log": 7, "pow": 8, "constpow": 9,
               "sqrt": 10, "sq": 11, "twice": 12, "sin": 13, "cos": 14, "tan": 15, "asin": 16, "acos": 17,
               "atan": 18, "lt": 19, "le": 20, "eq": 21, "ne": 22, "not": 23, "and": 24, "or": 25, "floor": 26,
               "ceil": 27, "fmod": 28, "fabs": 29, "sign": 30, "copysign": 31, "if_else_zero": 32, "erf": 33,
               "fmin": 34, "fmax": 35, "inv": 36, "sinh": 37, "cosh": 38, "tanh": 39, "asinh": 40, "acosh": 41,
               "atanh": 42, "atan2": 43, "log1p": 93, "expm1": 94, "hypot": 95}
_CHECKED: list[bool] = []
_LOCK = threading.Lock()


def check_operation_codes() -> None:
    """Raise if the installed CasADi numbers its operations differently from kernels.c (checked once)."""
    with _LOCK:
        if _CHECKED:
            return
        found = _operation_codes()
        wrong = {k: v for k, v in found.items() if KNOWN_CODES.get(k) != v}
        if wrong:
            raise LiftpinError(f"CasADi {ca.__version__} numbers these SX operations differently from liftpin's "
                               f"tape evaluator: {wrong}; use solver.backend = 'casadi'")
        _CHECKED.append(True)


@dataclass(frozen=True)
class Pattern:
    """A sparsity pattern in CasADi's compressed-column form: shape, column pointers, row indices."""

    nrow: int
    ncol: int
    colind: np.ndarray
    row: np.ndarray

    @classmethod
    def of(cls, sp: ca.Sparsity) -> Pattern:
        return cls(sp.size1(), sp.size2(), np.array(sp.colind(), dtype=np.int64),
                   np.array(sp.row(), dtype=np.int64))

    @property
    def nnz(self) -> int:
        return len(self.row)

    def triplets(self) -> tuple[np.ndarray, np.ndarray]:
        """(row, column) of every non-zero, in storage order."""
        col = np.repeat(np.arange(self.ncol), np.diff(self.colind))
        return self.row.copy(), col


class Tape:
    """The instruction tape of an SX function (see the module docstring)."""

    def __init__(self, name: str, op: np.ndarray, a: np.ndarray, b: np.ndarray, o: np.ndarray,
                 consts: np.ndarray, n_reg: int, in_patterns: Sequence[Pattern],
                 out_patterns: Sequence[Pattern]) -> None:
        self.name = name
        self.op, self.a, self.b, self.o = op, a, b, o
        self.consts, self.n_reg = consts, n_reg
        self.in_patterns, self.out_patterns = list(in_patterns), list(out_patterns)
        self.in_offsets = np.cumsum([0] + [p.nnz for p in self.in_patterns])
        self.out_offsets = np.cumsum([0] + [p.nnz for p in self.out_patterns])
        self._work: dict[int, np.ndarray] = {}
        self.op, self.a, self.b, self.o, self.consts = (np.ascontiguousarray(v) for v in (op, a, b, o, consts))
        written = np.zeros(int(self.out_offsets[-1]), bool)
        written[self.b[self.op == OP_OUTPUT]] = True
        self._all_written = bool(written.all())  # else unwritten outputs are structural zeros: start from 0
        self._static = (len(self.op), self.op.ctypes.data, self.a.ctypes.data, self.b.ctypes.data,
                        self.o.ctypes.data, self.consts.ctypes.data)

    @property
    def n_instructions(self) -> int:
        return len(self.op)

    # --- making one -----------------------------------------------------------------------------------------
    @classmethod
    def of(cls, fn: ca.Function) -> Tape:
        """The tape of the SX function ``fn`` (every input and output, in their order)."""
        check_operation_codes()
        if not fn.is_a("SXFunction"):
            raise LiftpinError(f"a tape needs an SX function; {fn.name()} is a {fn.class_name()}")
        n = fn.n_instructions()
        op = np.empty(n, np.uint8)
        a = np.zeros(n, np.int32)
        b = np.zeros(n, np.int32)
        o = np.zeros(n, np.int32)
        consts: list[float] = []
        in_off = np.cumsum([0] + [fn.nnz_in(i) for i in range(fn.n_in())])
        out_off = np.cumsum([0] + [fn.nnz_out(i) for i in range(fn.n_out())])
        ident, inputs, outputs, constant = fn.instruction_id, fn.instruction_input, fn.instruction_output, \
            fn.instruction_constant
        for k in range(n):
            code = ident(k)
            op[k] = code
            if code == OP_INPUT:
                i_in, nz = inputs(k)
                a[k], o[k] = in_off[i_in] + nz, outputs(k)[0]
            elif code == OP_OUTPUT:
                i_out, nz = outputs(k)
                a[k], b[k] = inputs(k)[0], out_off[i_out] + nz
            elif code == OP_CONST:
                a[k], o[k] = len(consts), outputs(k)[0]
                consts.append(constant(k))
            else:
                args = inputs(k)
                o[k] = outputs(k)[0]
                a[k] = args[0]
                b[k] = args[1] if len(args) > 1 else 0
        n_reg = int(max(o.max(initial=0), a[op != OP_INPUT].max(initial=0)) + 1)
        return cls(fn.name(), op, a, b, o, np.array(consts, dtype=float), n_reg,
                   [Pattern.of(fn.sparsity_in(i)) for i in range(fn.n_in())],
                   [Pattern.of(fn.sparsity_out(i)) for i in range(fn.n_out())])

    @classmethod
    def cached(cls, key: Sequence[str], build: Callable[[], ca.Function]) -> Tape:
        """The tape stored under ``key`` (any strings that identify the function: e.g. the digest of the node
        function it is derived from and what is derived), or, on a miss, the tape of ``build()``, stored."""
        from liftpin.kernels.native import cache_dir

        digest = hashlib.sha256("\0".join([f"tape{TAPE_FORMAT}", ca.__version__, *key]).encode()).hexdigest()[:24]
        folder = cache_dir() / "tapes"
        path = folder / f"{digest}.npz"
        if path.is_file():
            try:
                return cls.load(path)
            except (OSError, ValueError, KeyError):
                pass  # a damaged file: rebuild it
        tape = cls.of(build())
        folder.mkdir(parents=True, exist_ok=True)
        tape.save(path)
        return tape

    def save(self, path) -> None:
        """Write the tape to ``path`` (.npz), atomically."""
        import os

        def pattern_arrays(prefix: str, patterns: list[Pattern]) -> dict[str, np.ndarray]:
            out = {f"{prefix}_shape": np.array([[p.nrow, p.ncol] for p in patterns], dtype=np.int64).reshape(-1, 2)}
            for i, p in enumerate(patterns):
                out[f"{prefix}{i}_colind"], out[f"{prefix}{i}_row"] = p.colind, p.row
            return out

        partial = f"{path}.{os.getpid()}.npz"
        np.savez(partial, op=self.op, a=self.a, b=self.b, o=self.o, consts=self.consts,
                 meta=np.array([self.n_reg], dtype=np.int64), name=np.array(self.name),
                 **pattern_arrays("in", self.in_patterns), **pattern_arrays("out", self.out_patterns))
        os.replace(partial, path)

    @classmethod
    def load(cls, path) -> Tape:
        with np.load(path) as d:
            def patterns(prefix: str) -> list[Pattern]:
                shapes = d[f"{prefix}_shape"]
                return [Pattern(int(r), int(c), d[f"{prefix}{i}_colind"], d[f"{prefix}{i}_row"])
                        for i, (r, c) in enumerate(shapes)]

            return cls(str(d["name"]), d["op"], d["a"], d["b"], d["o"], d["consts"], int(d["meta"][0]),
                       patterns("in"), patterns("out"))

    # --- evaluating ------------------------------------------------------------------------------------------
    def run(self, x: np.ndarray) -> np.ndarray:
        """Evaluate at ``m`` points the inputs ``x`` [total input non-zeros x m] (C-contiguous, every input's
        non-zeros one after the other); all outputs [total output non-zeros x m] (:attr:`out_offsets`)."""
        m = x.shape[1]
        y = (np.empty if self._all_written else np.zeros)((int(self.out_offsets[-1]), m))
        work = self._work.get(m)
        if work is None:
            work = self._work[m] = np.empty(self.n_reg * m)
            while len(self._work) > 4:  # a few batch sizes in use at once
                self._work.pop(next(iter(self._work)))
        status = native.library().lp_tape_eval(*self._static, m, x.ctypes.data, y.ctypes.data, work.ctypes.data)
        if status:
            raise LiftpinError(f"tape {self.name}: operation code {status - 1} is not implemented")
        return y

    def __call__(self, *inputs: np.ndarray) -> list[np.ndarray]:
        """Evaluate at ``m`` points: input ``i`` as [nnz_in(i) x m] (or [nnz_in(i)]: the same at every point;
        a scalar for a 1-entry input), outputs as [nnz_out(j) x m] arrays (non-zeros in CasADi's storage order,
        the points along the last axis)."""
        m = next((np.shape(v)[1] for v in inputs if np.ndim(v) == 2), 1)
        if len(inputs) == 1 and np.ndim(inputs[0]) == 2 and inputs[0].flags.c_contiguous \
                and inputs[0].dtype == float and inputs[0].shape[0] == self.in_offsets[-1]:
            x = inputs[0]
        else:
            x = np.empty((int(self.in_offsets[-1]), m))
            for i, value in enumerate(inputs):
                lo, hi = self.in_offsets[i], self.in_offsets[i + 1]
                value = np.asarray(value, dtype=float)
                x[lo:hi] = value if value.ndim == 2 else value.reshape(-1, 1)
        y = (np.empty if self._all_written else np.zeros)((int(self.out_offsets[-1]), m))
        work = self._work.get(m)
        if work is None:
            work = self._work[m] = np.empty(self.n_reg * m)
            while len(self._work) > 4:  # a few batch sizes in use at once
                self._work.pop(next(iter(self._work)))
        status = native.library().lp_tape_eval(*self._static, m, x.ctypes.data, y.ctypes.data, work.ctypes.data)
        if status:
            raise LiftpinError(f"tape {self.name}: operation code {status - 1} is not implemented")
        return [y[self.out_offsets[j]:self.out_offsets[j + 1]] for j in range(len(self.out_patterns))]
