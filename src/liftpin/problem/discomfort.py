"""Joint-limit discomfort of a posture: an optional objective term on the posture at t = T
(``objective.w_end_discomfort``).

The term is the joint-limit part of the joint discomfort function of digital-human posture prediction, defined by
Yang, Marler, Kim, Arora & Abdel-Malek (2004), "Multi-objective optimization for upper body posture prediction",
AIAA 2004-4506 (the origin as stated by Gragg, Howard, Cloutier & Yang 2012, Int. J. Human Factors Modelling and
Simulation 3(3/4):253, abstract), in the form printed in Abdel-Malek & Arora (eds., 2013), *Human Motion
Simulation: Predictive Dynamics*, Academic Press, ch. 3, Eqs. 3.13-3.16 (read in a web copy of the chapter).
J. Yang is a co-author of Zaman et al. (2021), the source of Eq. 9. For each joint of range [qᴸ, qᵁ]:

    QU = (0.5 sin(5 (qᵁ - q)/(qᵁ - qᴸ) + π/2) + 0.5)^100,   QL = (0.5 sin(5 (q - qᴸ)/(qᵁ - qᴸ) + π/2) + 0.5)^100

(the book prints 1.571 for π/2). Each is 1 at its limit, 0.21 at 5 % of the range inside it, 0.0018 at 10 %,
below 1e-6 beyond 15 % and below 1e-9 beyond 20 %: a smooth penalty confined to the last tenth of the range, the
part of the discomfort function that, in the book's words, keeps joints from being "extended to their limits". The
function's other term (the squared distance from a neutral posture, with joint weights given for the Santos upper
body only) is not used: there are no weights for these models' joints.

Two properties of the shape (``cos(2.5 r)^200``, by the half-angle identity): its slope is 0 exactly at the limit
(it is largest about 2.8 % of the range inside), so a posture exactly on a limit is a stationary point of the
term; the hard joint bounds hold the range, and IPOPT's interior start (its ``bound_push``, about 1 % of a range
here) begins every cold run inside it, where the term pushes inward. It also falls again beyond the limit, which
the bounds never let a joint reach. In the sagittal5 model of Ayoub (1998) the hip joint carries the hip and the
spine ranges added together (``skeletons/sagittal5.py``), so its penalty is that of the combined range.

``D(q) = Σ (QU + QL)`` over the joints held, dimensionless (0 for a posture well inside every range; 1 per joint at
a limit). Functions take and return NumPy or CasADi values alike.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

EXPONENT = 100  # the penalty's power (Eqs. 3.14-3.15)
FREQUENCY = 5.0  # the sine's factor on the normalised (dimensionless) distance from the limit


def limit_penalty(r):
    """The penalty ``(0.5 sin(5 r + π/2) + 0.5)^100`` of a joint at normalised distance ``r`` from one limit
    (``r`` = distance / range, 0 at the limit, 1 at the other limit)."""
    sin = ca.sin if isinstance(r, (ca.SX, ca.MX, ca.DM)) else np.sin
    return (0.5 * sin(FREQUENCY * r + math.pi / 2) + 0.5) ** EXPONENT


def joint_discomfort(q, lower: float, upper: float):
    """``QU + QL`` of one joint at angle ``q`` [rad] with range ``[lower, upper]`` [rad]: 1 at either limit."""
    span = upper - lower
    if not (math.isfinite(span) and span > 0):
        raise ValueError(f"a joint range needs finite limits with upper > lower (got [{lower}, {upper}])")
    return limit_penalty((upper - q) / span) + limit_penalty((q - lower) / span)


def discomfort(q, lower: np.ndarray, upper: np.ndarray):
    """``D = Σ (QU + QL)`` of the posture ``q`` [rad] over joints with ranges ``lower``/``upper`` [rad]; a CasADi
    expression for a CasADi ``q``, else a float."""
    terms = [joint_discomfort(q[i], float(lo), float(hi)) for i, (lo, hi) in enumerate(zip(lower, upper,
                                                                                           strict=True))]
    if isinstance(q, (ca.SX, ca.MX, ca.DM)):
        return ca.sum1(ca.vertcat(*terms)) if terms else ca.SX(0)
    return float(np.sum(terms))
