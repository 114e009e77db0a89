"""Static postures at the start and end of a lift: the joints at a range limit and whether the task forces them
there, and the least-static-effort end (issue 11).

A joint on its range limit at t = 0 or t = T is either needed there by the task (the box cannot be held at its
place otherwise: out of reach, too weak, off balance) or chosen by the lift's objective among postures that would
also do. :func:`range_bounds` tells which, for every joint within :data:`AT_BOUND_RAD` of a limit, by asking how far
inside that limit the joint can be held while a *static* posture still holds the box (``room_deg``):

- the static posture holds the box, with the solution's hand loads, at its start or end place, subject to every
  node constraint of that instant (strength, balance, toe strength, clearance, trunk inclination; in 3D the feet
  on their places and the hands on the box, with the ground-reaction split free) and, in 3D, the task's left-right
  symmetry, with every other joint within its range (:class:`StaticHold`);
- the room is tested at :data:`FORCED_MARGIN_RAD`, then at :data:`ROOM_CAP_RAD` (a room of 30° means "at least
  30°"), then found by bisection to :data:`RESOLUTION_RAD`, each time from the predicted posture moved inside the
  limit (and, in 2D, from the least-violation posture of :mod:`liftpin.problem.diagnosis`, which also names what
  stops the joint further inside: strength of which joint, balance, reach, ...);
- less room than :data:`FORCED_MARGIN_RAD`: **forced** by the task; more: the objective's **choice** (the end could
  be held off the limit; the lift's objective, which costs the effort of the motion up to t = T and nothing
  after it, put the joint there).

With ``motion.end_range_margin_deg`` the end posture is held that far inside every range by the task: a joint on
that narrowed bound at t = T is listed too (``task_margin_deg``), forced by the task, and not tested.

Only the independent joints of the flavour are tested (an eliminated joint, such as the sagittal10 pelvis tilt, is
reported with ``forced = None``). The static posture is a necessary condition of the lift, not the lift: "choice"
says that the start or end could be held off the limit, not that the whole lift would be as good.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

AT_BOUND_RAD = np.radians(0.5)  # a joint this close to a limit is "at" it (the README's tables use the same)
FORCED_MARGIN_RAD = np.radians(5.0)  # a joint that cannot be held this far inside its limit is forced there
RESOLUTION_RAD = np.radians(1.0)  # of the room inside the limit (bisection)
ROOM_CAP_RAD = np.radians(30.0)  # the room is searched up to this far inside the limit ("at least 30°")
OPTS = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes"}
EDGE = ("a posture within the diagnosis's tolerance exists (0.1 % of a strength, 0.1 mm), none strictly "
        "inside every limit")
PULL_WEIGHT = 1e-2  # static effort + this x |q - q_predicted|^2 [1/rad^2]: the posture nearest the prediction


TRANSLATIONS = ("pelvis_tx", "pelvis_ty", "pelvis_tz")


def joints_at_bounds(q: np.ndarray, joints, inset_rad: float = 0.0) -> list[dict]:
    """The rotational joints of ``joints`` (skeleton joints with ``name``, ``lower``, ``upper`` [rad]) whose angle
    in ``q`` [rad, one value per joint, in that order] is within :data:`AT_BOUND_RAD` of a limit, or, with
    ``inset_rad`` > 0, of the bound that far inside it (``motion.end_range_margin_deg``): name, which limit
    ("lower"/"upper"), the angle and the range limit [deg]. Translations (a ``prismatic`` joint, or one named in
    :data:`TRANSLATIONS`) are skipped; the pelvis rotations (``pelvis_tilt`` too) are not."""
    out = []
    for value, joint in zip(q, joints, strict=True):
        if getattr(joint, "kind", "revolute") == "prismatic" or joint.name in TRANSLATIONS:
            continue
        d_lo, d_hi = abs(value - (joint.lower + inset_rad)), abs(value - (joint.upper - inset_rad))
        if min(d_lo, d_hi) <= AT_BOUND_RAD:
            side = "lower" if d_lo < d_hi else "upper"
            out.append({"joint": joint.name, "limit": side, "angle_deg": float(np.degrees(value)),
                        "limit_deg": float(np.degrees(joint.lower if side == "lower" else joint.upper))})
    return out


class StaticHold:
    """The static posture problem of one instant (``s`` 0 or 1) of ``prob``: the independent joints and the
    flavour's extra channels (the 3D ground-reaction split) as variables, the node rows of that instant with the
    box at its place (``margins``: the node margins of :meth:`LiftProblem.bounds_at`, as the lift's own nodes
    have them), the 3D symmetry rows, and the static effort plus ``pull`` × |q − ``pull_to``|² [1/rad²] as the
    objective. ``loads`` [N] are the hand loads; ``q_seed``/``u_seed`` the starting point; ``lo``/``hi`` [rad]
    the joint ranges (default: the problem's bounds at that instant, fixed postures included); ``max_iter`` IPOPT's
    iteration limit (a posture not found within it counts as not found).
    :meth:`of_solution` builds the one of a solved lift."""

    def __init__(self, prob, s: float, loads: np.ndarray, q_seed: np.ndarray, u_seed: np.ndarray, *,
                 pull: float = PULL_WEIGHT, pull_to: np.ndarray | None = None, margins: bool = False,
                 lo: np.ndarray | None = None, hi: np.ndarray | None = None, max_iter: int = 150) -> None:
        fl, task = prob.flavour, prob.task
        self.prob, self.s, self.n = prob, s, fl.n
        n = fl.n
        self.q_pred, self.u_pred = np.asarray(q_seed, dtype=float), np.asarray(u_seed, dtype=float)
        self.w = ca.SX.sym("w", n + fl.n_channels)
        q, u = self.w[:n], self.w[n:]
        z = ca.vertcat(q, ca.SX.zeros(2 * n), u, ca.DM(loads), 1.0, 1.0, fl.params.values)
        g_node, o = prob.node_function(z)
        loc = task.start if s == 0.0 else task.end
        centre = fl.params.bind(fl.box_centre_of(fl.q_full(q)))
        place = [centre[0] - loc.box_x_m, centre[2] - task.box.height_m / 2 - loc.box_bottom_z_m]
        if fl.kind == "spatial":
            place.append(centre[1])
        lb_node, ub_node = (v[:, 0] for v in prob.bounds_at(np.array([s]), margins=margins))
        free = np.array([b.startswith("experiment_") for b in prob._row_block])
        lb_node, ub_node = np.where(free, -np.inf, lb_node), np.where(free, np.inf, ub_node)
        rows, lbs, ubs = [g_node, *place], [lb_node, np.zeros(len(place))], [ub_node, np.zeros(len(place))]
        self.n_rows = len(lb_node) + len(place)  # node rows and placement: what the 2D diagnosis reads
        if fl.kind == "spatial":  # the lift's own symmetry rows, on this one posture
            from liftpin.problem.blocks import stack

            g_sym, lb_sym, ub_sym, _ = stack(prob.symmetry_blocks(q.T))
            rows.append(g_sym)
            lbs.append(lb_sym)
            ubs.append(ub_sym)
        self.g = ca.vertcat(*rows)
        self.o = o
        self.lbg, self.ubg = np.concatenate(lbs), np.concatenate(ubs)
        self.z, self.q = z, q
        if lo is None or hi is None:
            lbx, ubx = prob.bounds()
            lay = prob.layout
            row = 0 if s == 0.0 else lay.n_ctrl - 1
            lo = np.array([lbx[lay.p_index(row, j)] for j in range(n)]) if lo is None else lo
            hi = np.array([ubx[lay.p_index(row, j)] for j in range(n)]) if hi is None else hi
        self.lo, self.hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        target = self.q_pred if pull_to is None else np.asarray(pull_to, dtype=float)
        f = o + pull * ca.sumsqr(q - ca.DM(target))
        self.solver = ca.nlpsol("static_hold", "ipopt", {"x": self.w, "f": f, "g": self.g},
                                dict(OPTS, **{"ipopt.max_iter": max_iter}))

    @classmethod
    def of_solution(cls, prob, x: np.ndarray, s: float, **options) -> StaticHold:
        """The static problem at ``s`` of the lift ``x``: its hand loads, seeded by its posture and ground-reaction
        split there (``options``: those of the constructor; by default pulled towards that posture)."""
        q, _, _, u, loads, _, _ = prob.flavour.split(np.asarray(prob.node_inputs(x, np.array([s]))).ravel())
        return cls(prob, s, loads, q, u, **options)

    def solve(self, lo: np.ndarray | None = None, hi: np.ndarray | None = None) -> tuple[bool, np.ndarray]:
        """Solve from the seed (clipped into ``lo``/``hi``, default the problem's ranges): success and the
        variables (joints, then channels)."""
        lo = self.lo if lo is None else lo
        hi = self.hi if hi is None else hi
        c = len(self.u_pred)
        from liftpin.solve import _single_thread

        with _single_thread():
            res = self.solver(x0=np.concatenate([np.clip(self.q_pred, lo, hi), self.u_pred]),
                              lbx=np.concatenate([lo, np.full(c, -np.inf)]),
                              ubx=np.concatenate([hi, np.full(c, np.inf)]), lbg=self.lbg, ubg=self.ubg)
        return bool(self.solver.stats()["success"]), np.array(res["x"]).ravel()

    def holds(self, j: int, limit: str, margin: float, explain: bool = False) -> tuple[bool, str]:
        """Whether a static posture holds the box with joint ``j`` (index in ``flavour.independent``) kept
        ``margin`` [rad] inside its ``limit`` ("lower"/"upper"); if not and ``explain``, why: the binding
        constraints in words (2D diagnosis) or IPOPT's status (3D)."""
        if margin > self.hi[j] - self.lo[j] + 1e-12:
            return False, "the joint's range is narrower than the margin"
        lo, hi = self.lo.copy(), self.hi.copy()
        if limit == "upper":
            hi[j] = max(self.hi[j] - margin, lo[j])
        else:
            lo[j] = min(self.lo[j] + margin, hi[j])
        ok, _ = self.solve(lo, hi)
        if ok:
            return True, ""
        if len(self.u_pred) or len(self.lbg) != self.n_rows:  # 3D: the diagnosis reads node rows of joints alone
            return False, ("no static posture found from the predicted one moved inside "
                           f"({self.solver.stats()['return_status']})")
        from liftpin.problem.diagnosis import explain as diagnose
        from liftpin.solve import _single_thread

        with _single_thread():
            diagnosis = diagnose(self.prob, self.q, self.z, self.g, self.o, self.lbg, self.ubg, lo, hi,
                                 [np.clip(self.q_pred, lo, hi)])
            if diagnosis.q is not None:  # a posture violating nothing: the solve failed from the seed, not the task
                self.solver(x0=diagnosis.q, lbx=lo, ubx=hi, lbg=self.lbg, ubg=self.ubg)
                if self.solver.stats()["success"]:
                    return True, ""
                return False, EDGE  # within the diagnosis's tolerance only: the edge of what holds the box
        if not explain:
            return False, ""
        return False, diagnosis.message("the box").removeprefix("no feasible static posture holds the box: ")

    def room(self, j: int, limit: str, margin: float = FORCED_MARGIN_RAD, cap: float = ROOM_CAP_RAD,
             resolution: float = RESOLUTION_RAD) -> tuple[float, str]:
        """How far [rad] inside its ``limit`` joint ``j`` can be held with the box still held, and why not further
        (empty when nothing stops it within ``cap``): first at ``margin`` (the verdict), then at ``cap`` (or the
        whole range, if narrower), then by bisection to ``resolution`` between the last margin that holds and
        the first that does not. A room of ``cap`` means "at least ``cap``"."""
        top = min(cap, float(self.hi[j] - self.lo[j]))
        ok, bad = 0.0, None
        for trial in (min(margin, top), top):
            if self.holds(j, limit, trial)[0]:
                ok = trial
            else:
                bad = trial
                break
        if bad is None:
            return ok, ""
        while bad - ok > resolution:
            mid = 0.5 * (ok + bad)
            ok, bad = (mid, bad) if self.holds(j, limit, mid)[0] else (ok, mid)
        why = EDGE
        for k in range(3):  # what stops it: a little further in when the first failing margin is at the very edge
            trial = min(bad + k * resolution, float(self.hi[j] - self.lo[j]))
            why = self.holds(j, limit, trial, explain=True)[1]
            if why != EDGE:
                break
        return ok, why


def range_bounds(prob, x: np.ndarray, margin: float = FORCED_MARGIN_RAD) -> dict[str, list[dict]]:
    """Joints at a range limit at the start (``"start"``) and at the end (``"end"``) of the lift ``x`` of
    ``prob`` (:func:`joints_at_bounds`), each with ``room_deg`` (how far inside that limit a static posture still
    holds the box, to :data:`RESOLUTION_RAD`; ``room_is_lower_bound`` when nothing stopped it within
    :data:`ROOM_CAP_RAD` or the joint's range), ``forced`` (True: less room than ``margin`` [rad]; None: an
    eliminated joint, not tested) and ``why`` (what stops it further inside: the binding constraints in words in
    2D). See the module docstring. The checks are many small solves of 150 IPOPT iterations at most."""
    fl = prob.flavour
    joints = prob.joint_specs
    names = list(prob.loaded.model.names[1:])
    q = np.asarray(prob.sample(x, np.array([0.0, 1.0]))["q"])
    out = {}
    end_margin = prob.task.motion.end_range_margin_deg
    held = prob.end_margin_joints() if end_margin > 0 else []
    for row, (key, s) in enumerate((("start", 0.0), ("end", 1.0))):
        # at the end, the joints the margin holds are listed on its narrowed bound below, not tested here
        tested = [nm for nm in names if key == "start" or nm not in held]
        found = joints_at_bounds(q[row][[names.index(nm) for nm in tested]], [joints[nm] for nm in tested])
        hold = None
        for entry in found:
            name = entry["joint"]
            if name not in fl.independent:
                entry.update(room_deg=None, forced=None, why="an eliminated joint (not tested)")
                continue
            hold = hold or StaticHold.of_solution(prob, x, s)
            room, why = hold.room(fl.independent.index(name), entry["limit"])
            entry.update(room_deg=float(np.degrees(room)), room_is_lower_bound=not why, forced=bool(room < margin),
                         why=why)
        if key == "end" and held:  # on the margin's narrowed bound: forced by the task, not tested
            why = f"held by the task {end_margin:g}° inside its range (motion.end_range_margin_deg)"
            on_margin = joints_at_bounds(q[row][[names.index(n) for n in held]], [joints[n] for n in held],
                                         np.radians(end_margin))
            found += [{**e, "task_margin_deg": float(end_margin), "room_deg": None, "forced": True, "why": why}
                      for e in on_margin]
        out[key] = found
    return out


LEAST_EFFORT_PULL = 1e-3  # [1/rad²] the tie-break towards the zero posture, as liftpin.solve.predict_posture's


def least_static_effort_end(prob, x0: np.ndarray) -> np.ndarray:
    """The posture [rad] of the independent joints of least static effort that holds the box, with the hand loads
    of ``x0``, at its end place within every node constraint of t = T (node margins included, as the lift's own
    end node has them) and the joint ranges (fixed angles of ``motion.end_posture_rad`` kept), from the end
    posture of ``x0`` (``motion.end_posture = "least_static_effort"``). Raises :class:`LiftpinError` when IPOPT
    finds none from there."""
    from liftpin.exceptions import LiftpinError

    n = prob.flavour.n
    hold = StaticHold.of_solution(prob, x0, 1.0, pull=LEAST_EFFORT_PULL, pull_to=np.zeros(n), margins=True,
                                  max_iter=1000)
    ok, w = hold.solve()
    if not ok:
        raise LiftpinError("motion.end_posture = 'least_static_effort': no static posture holding the box at its "
                           f"end place was found from the initial guess ({hold.solver.stats()['return_status']})")
    return w[:n]
