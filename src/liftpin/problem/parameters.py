"""The subject's numbers as parameters of the symbolic problem, so that one compiled problem serves every person.

Everything that differs between two people of the same model (segment lengths and joint placements, masses,
centres of mass, inertias, strength peaks, foot dimensions, body weight) enters the node function as a named
symbol of :class:`SubjectParameters` instead of a number baked into the expression graph. The node function's
input is ``[z; theta]``: the node variables and then the parameter vector, whose values ride in the constant part
``b`` of the node map ``z_k = A_k x + b_k``. The node function's algorithm, hence its derivatives' instruction
tapes and their cache key (:mod:`liftpin.kernels.tape`, :func:`liftpin.problem.assembly.function_digest`), is then
the same for every subject of one *structure*: model, sex and age group (they choose the strength-curve rows), and
the task.

Entries that are exactly zero stay structural zeros (a joint offset along one axis only, a diagonal inertia):
they are zero for every subject of a model because the skeleton puts them there, and keeping them out of the
graph keeps the derivatives as sparse as with baked-in numbers (values within :data:`ROUND_OFF_ZERO` of zero count
as zero). Should a subject have a zero where another has a
number, the two simply get different code (and different cache keys); results are right either way.

With ``enabled=False`` every request returns the number itself: the problem is built with the subject baked in,
as before (used to check that both give the same answers).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from liftpin.exceptions import LiftpinError

# |value| below this is round-off of a zero (7e-18 m where two scaled lengths cancel, -1e-12 m for the standing
# height of a 3D foot) and stays a structural zero [SI units: m, kg, kg·m², N·m; every real entry of a human
# model is many orders above it]
ROUND_OFF_ZERO = 1e-9


class SubjectParameters:
    """A registry of named subject-dependent numbers and the SX symbols that stand for them.

    The order of registration is the order of the parameter vector; it follows the model's joints and frames and
    the flavour's code, so two subjects of one structure get the same order.
    """

    def __init__(self, enabled: bool = True) -> None:
        self.enabled = enabled
        self._symbols: list[ca.SX] = []
        self._values: list[float] = []
        self._names: list[str] = []
        self._by_name: dict[str, ca.SX] = {}
        self._frozen = False

    def freeze(self) -> None:
        """No new parameter after this (the node function's input is fixed); a late one is a programming error."""
        self._frozen = True

    def scalar(self, name: str, value: float) -> ca.SX | float:
        """The symbol of ``name`` (registered with ``value`` on first use), or ``value`` itself when disabled or
        zero."""
        value = float(value)
        if not self.enabled:
            return value
        if abs(value) < ROUND_OFF_ZERO:
            return 0.0
        if name in self._by_name:
            return self._by_name[name]
        if self._frozen:
            raise LiftpinError(f"subject parameter {name!r} registered after the node function was built")
        sym = ca.SX.sym(f"theta_{len(self._symbols)}")
        self._symbols.append(sym)
        self._values.append(value)
        self._names.append(name)
        self._by_name[name] = sym
        return sym

    def vector(self, name: str, values) -> ca.SX:
        """A column of :meth:`scalar` entries ``name[i]`` (zeros stay structural zeros)."""
        arr = np.asarray(values, dtype=float).ravel()
        return ca.vertcat(*[ca.SX(self.scalar(f"{name}[{i}]", v)) for i, v in enumerate(arr)])

    def symmetric(self, name: str, matrix) -> ca.SX:
        """A symmetric 3x3 matrix (an inertia) from its six distinct entries."""
        m = np.asarray(matrix, dtype=float)
        e = {(i, j): ca.SX(self.scalar(f"{name}[{i}{j}]", m[i, j])) for i in range(3) for j in range(i, 3)}
        return ca.vertcat(*[ca.horzcat(*[e[(min(i, j), max(i, j))] for j in range(3)]) for i in range(3)])

    @property
    def sx(self) -> ca.SX:
        """The parameter vector [n] (a column of symbols; empty when disabled)."""
        return ca.vertcat(*self._symbols) if self._symbols else ca.SX(0, 1)

    @property
    def values(self) -> np.ndarray:
        """The subject's values of :attr:`sx`."""
        return np.array(self._values, dtype=float)

    @property
    def names(self) -> list[str]:
        return list(self._names)

    def __len__(self) -> int:
        return len(self._symbols)

    def bind(self, expr):
        """``expr`` with every parameter replaced by the subject's value (for expressions used on their own, outside
        the node function, e.g. a posture search of this subject)."""
        if not self._symbols:
            return expr
        if isinstance(expr, (list, tuple)):
            return ca.substitute([ca.SX(e) for e in expr], [self.sx], [ca.SX(ca.DM(self.values))])
        return ca.substitute(ca.SX(expr), self.sx, ca.SX(ca.DM(self.values)))

    def number(self, value) -> float:
        """The subject's value of a scalar that may be a parameter expression (e.g. a capsule radius)."""
        if isinstance(value, (int, float)):
            return float(value)
        return float(ca.evalf(self.bind(ca.SX(value))))
