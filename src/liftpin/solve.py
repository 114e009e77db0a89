"""Solving a lift task, for either body flavour: the initial guess, the IPOPT runs, the between-node refinement
and its report (the check itself: :meth:`LiftProblem.check`, :meth:`StandUp.check`), the Eq. 9 normalisation.

``predict(task)`` returns a :class:`~liftpin.solution.Solution`:

- ``min_effort`` (Ayoub 1998): one run minimising ∫ effort dt at the task's box weight.
- ``max_weight`` (Zaman et al. 2021, Eq. 9): ``J = w1 N[E] - w2 N[log(W + 10)]`` with ``N`` the normalisation by
  the single-objective optima (Marler & Arora's utopia/nadir scaling): run A minimises effort alone (W goes to its
  lower bound), run B maximises log(W + 10) alone (with a 1e-3 effort tie-break so that the motion is defined);
  then ``N[E] = (E - E_A)/(E_B - E_A)``, ``N[log] = (log(W+10) - log(W_A+10))/(log(W_B+10) - log(W_A+10))``, and
  run C solves Eq. 9 from B's solution. From several starts (``solver.initial_weights_N`` ×
  ``solver.initial_lift_times_s``) A and B run from each, the best A and B normalise, C runs from each B and the
  lowest clean objective is kept (:func:`_best_start_max_weight`).

After every run each node constraint is checked between the nodes (:class:`Refiner`) and, where it fails, the run
is repeated with constraint-only nodes at the peaks. Initial guess: sagittal, static postures at the start and
end box locations joined by a ramp, holding 50 N for ``max_weight`` (or the lowest allowed weight when no posture
holds 50 N within every limit); spatial, the sagittal10 prediction of the same task.

Every solution can tell its joints at a range limit at the start and the end (``Solution.range_bounds``, computed
when first asked, e.g. for result.json, by :mod:`liftpin.static_ends`): how far inside its limit each could be
held with the box still held statically, so that a limit the task forces is told from one the objective chose.

IPOPT's linear algebra runs on one BLAS/OpenMP thread whatever the environment says, so the answer does not
depend on the machine's core count.
"""

from __future__ import annotations

import dataclasses
import time

import casadi as ca
import numpy as np

from liftpin import experiment
from liftpin.exceptions import InvalidFieldError, LiftpinError
from liftpin.problem.lift_problem import LOG_OFFSET_N, WEIGHT_SCALE_N, LiftProblem
from liftpin.solution import VIOLATION_TOL, Solution, SolverRun, Violation, violations
from liftpin.static_ends import least_static_effort_end, range_bounds
from liftpin.subject import Subject, load_subject
from liftpin.task import DEFAULT_INITIAL_LIFT_TIMES_S, DEFAULT_INITIAL_WEIGHT_N, LiftTask

TIE_BREAK = 1e-3
EFFORT_ALONE_P = [1.0, 0.0, 0.0]  # the objective weights p of the effort integral alone (see LiftProblem)
WEIGHT_ALONE_P = [TIE_BREAK, 1.0, 0.0]  # ... of the weight alone, effort as a tie-break (run B of Eq. 9)
# a constraint row is reported active when it is within ACTIVE_TOL of a bound (rows are normalised: 1e-4 relative
# strength, 0.1 mm) and its multiplier is non-zero (IPOPT stops with slacks of about mu / multiplier)
ACTIVE_TOL = 1e-4
INITIAL_ABDUCTION_RAD = 0.25  # 3D initial guess: shoulders abducted so the hands reach the box width
GUESSES = {  # seeds of the posture prediction [rad] by joint; each is tried, the best feasible posture kept
    "low": [
        {"spine_flexion": 0.6, "shoulder_flexion": 0.5, "elbow_flexion": 0.1, "hip_flexion": 1.2,
         "knee_flexion": 1.3, "ankle_dorsiflexion": 0.3},  # squat
        {"spine_flexion": 0.8, "shoulder_flexion": 0.3, "elbow_flexion": 0.1, "hip_flexion": 1.4,
         "knee_flexion": 0.3, "ankle_dorsiflexion": 0.1},  # stoop
        {"shoulder_flexion": 0.4, "elbow_flexion": 0.1, "hip_flexion": 2.5, "knee_flexion": 1.4,
         "ankle_dorsiflexion": 0.45},  # 5-link squat (its hip is the trunk-thigh angle)
    ],
    "high": [
        {"spine_flexion": 0.2, "shoulder_flexion": 0.7, "elbow_flexion": 0.9, "hip_flexion": 0.2,
         "knee_flexion": 0.1, "ankle_dorsiflexion": 0.05},
        {"spine_flexion": 0.4, "shoulder_flexion": 1.0, "elbow_flexion": 0.5, "hip_flexion": 0.6,
         "knee_flexion": 0.5, "ankle_dorsiflexion": 0.2},
    ],
}


def _casadi_openblas() -> list[object]:
    """The OpenBLAS libraries that casadi's IPOPT/MUMPS use (bundled under their own name, which threadpoolctl does
    not recognise); empty where the wheel has none.

    The wheel ships it three times as separate files (``.so``, ``.so.0``, ``.so.0.3``: a wheel keeps no
    symlinks), and MUMPS loads the one its SONAME names, ``.so.0``. Opening another file loads a second copy
    whose thread count MUMPS never sees, so this returns ``.so.0`` (loaded now if MUMPS has not loaded it yet, so
    that MUMPS then shares it) and every copy already mapped into the process. (Before, ``.so`` was opened:
    whenever an NLP had been built before the first solve, MUMPS ran its BLAS on every core and the answer
    changed, e.g. the 2D reference 220.1 N against 224.6 N.)"""
    import ctypes
    from pathlib import Path

    from liftpin.provenance import mapped_casadi_openblas

    folder = Path(ca.__file__).parent
    paths = sorted(mapped_casadi_openblas() | {str(p) for p in folder.glob("libcasadi-tp-openblas*.so.0")})
    if not paths:  # another platform's names (.dylib, .dll): every copy the wheel has
        paths = sorted(str(p) for p in folder.glob("libcasadi-tp-openblas*"))
    libs = []
    for path in paths:
        try:
            libs.append(ctypes.CDLL(path))
        except OSError:
            continue
    return libs


def _single_thread():
    """A context that holds the BLAS/OpenMP libraries of the process to one thread (deterministic results,
    whatever OMP_NUM_THREADS says): casadi's bundled OpenBLAS directly, the others through threadpoolctl."""
    from threadpoolctl import threadpool_limits

    for lib in _casadi_openblas():
        if hasattr(lib, "openblas_set_num_threads"):
            lib.openblas_set_num_threads(1)
    return threadpool_limits(limits=1)


# --- initial guess -----------------------------------------------------------------------------------------------
class PostureSolvers:
    """The two static-posture NLPs of a problem, built once for both ends of the lift and every weight: ``reach``
    brings the box as close to its place as the node constraints allow, ``posture`` imposes the place and
    minimises static effort. Parameters ``p = (box weight [N], box centre x [m], box bottom z [m])``."""

    def __init__(self, prob: LiftProblem) -> None:
        from liftpin.problem.assembly import ipopt_options

        fl, task = prob.flavour, prob.task
        n = fl.n
        self.q, self.p = ca.SX.sym("q", n), ca.SX.sym("p", 3)
        self.z = ca.vertcat(self.q, ca.SX.zeros(2 * n + fl.n_channels), self.p[0], 1.0, 1.0, fl.params.values)
        g_node, self.o = prob.node_function(self.z)
        centre = fl.params.bind(fl.box_centre_of(fl.q_full(self.q)))
        self.g = ca.vertcat(g_node, centre[0] - self.p[1], centre[2] - task.box.height_m / 2 - self.p[2])
        self.n_node = len(prob.node_names)
        opts = {k: v for k, v in ipopt_options(task.solver).items() if k in ("ipopt.linear_solver", "ipopt.hsllib")}
        opts.update({"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.max_iter": 500})
        x = self.q
        self.reach = ca.nlpsol("reach", "ipopt", {"x": x, "p": self.p, "g": self.g[:self.n_node],
                                                  "f": ca.sumsqr(self.g[self.n_node:]) + 1e-4 * self.o}, opts)
        self.posture = ca.nlpsol("posture", "ipopt", {"x": x, "p": self.p, "g": self.g,
                                                      "f": self.o + 1e-3 * ca.sumsqr(x)}, opts)

    @classmethod
    def of(cls, prob: LiftProblem) -> PostureSolvers:
        """The problem's own (made on first use)."""
        if getattr(prob, "_posture_solvers", None) is None:
            prob._posture_solvers = cls(prob)
        return prob._posture_solvers

    def bound(self, values: list[float]) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
        """``(q, z, g, o)`` with the parameters replaced by ``values`` (for the infeasibility diagnosis)."""
        z, g, o = ca.substitute([self.z, self.g, self.o], [self.p], [ca.DM(values)])
        return self.q, z, g, o


def predict_posture(prob: LiftProblem, s: float, weight_N: float) -> np.ndarray:  # noqa: N803
    """Static posture [rad] of the independent joints holding the box at its start (``s = 0``) or end (``s = 1``)
    location, by minimum static effort subject to every node constraint at that time (the matching fixed posture
    of the task, if any, is respected)."""
    fl, lay, task = prob.flavour, prob.layout, prob.task
    loc = task.start if s == 0.0 else task.end
    n = fl.n
    lbx, ubx = prob.bounds()
    row = 0 if s == 0.0 else lay.n_ctrl - 1
    lo = np.array([lbx[lay.p_index(row, j)] for j in range(n)])
    hi = np.array([ubx[lay.p_index(row, j)] for j in range(n)])
    if np.all(lo == hi):  # the whole posture is given
        return lo
    solvers = PostureSolvers.of(prob)
    values = [float(weight_N), loc.box_x_m, loc.box_bottom_z_m]
    lb_node, ub_node = (v[:, 0] for v in prob.bounds_at(np.array([s])))
    free = np.array([b.startswith("experiment_") for b in prob._row_block])
    lb_node, ub_node = np.where(free, -np.inf, lb_node), np.where(free, np.inf, ub_node)
    lbg, ubg = np.concatenate([lb_node, [0, 0]]), np.concatenate([ub_node, [0, 0]])
    n_node, reach, solver = solvers.n_node, solvers.reach, solvers.posture
    # phase 1: get the box as close to its place as the other constraints allow; phase 2: impose the place
    best, seeds = None, []
    with _single_thread():
        for guess in GUESSES["low" if s == 0.0 else "high"]:
            seed_q = np.clip([guess.get(name, 0.0) for name in fl.independent], lo, hi)
            seeds.append(seed_q)
            near = reach(x0=seed_q, p=values, lbx=lo, ubx=hi, lbg=lbg[:n_node], ubg=ubg[:n_node])
            trial = solver(x0=near["x"], p=values, lbx=lo, ubx=hi, lbg=lbg, ubg=ubg)
            if solver.stats()["success"] and (best is None or float(trial["f"]) < float(best["f"])):
                best = trial
        if best is None:  # why not: reach on kinematics only, then the binding constraints (problem/diagnosis.py)
            from liftpin.problem.diagnosis import explain

            q, z, g, o = solvers.bound(values)
            diagnosis = explain(prob, q, z, g, o, lbg, ubg, lo, hi, seeds)
            if diagnosis.q is not None:  # a posture violating nothing exists: the solve failed, not the task
                trial = solver(x0=diagnosis.q, p=values, lbx=lo, ubx=hi, lbg=lbg, ubg=ubg)
                best = trial if solver.stats()["success"] else None
            if best is None:
                margin = task.motion.end_range_margin_deg if s == 1.0 else 0.0
                raise LiftpinError(_posture_failure(loc, weight_N, s, diagnosis, margin,
                                                    task.motion.end_range_margin_joints))
    return np.array(best["x"]).ravel()


def _posture_failure(loc, weight_N: float, s: float, diagnosis, margin_deg: float = 0.0,  # noqa: N803
                     joints: tuple[str, ...] = ()) -> str:
    """Why no static posture holds the box (:class:`liftpin.problem.diagnosis.Diagnosis`): out of reach on
    kinematics alone, with the distance; or, within reach, the constraint groups that bind (strength of which
    joint, balance, toe strength, clearance) with their amounts at the minimum-violation posture. At the end,
    ``margin_deg`` > 0 (``motion.end_range_margin_deg``) is named, with the ``joints`` it holds
    (``motion.end_range_margin_joints``; empty: every joint): their ranges there are narrowed by it."""
    where = (f"the box at x = {loc.box_x_m} m, bottom z = {loc.box_bottom_z_m} m with W = {weight_N:.4g} N "
             f"({weight_N / 9.81:.1f} kg) at the {'start' if s == 0.0 else 'end'} of the lift")
    if margin_deg > 0:
        named, ranges = (", ".join(joints), "their ranges") if joints else ("every joint", "its range")
        where += (f", with {named} held motion.end_range_margin_deg = {margin_deg:g}° inside {ranges} (the "
                  "task's end margin)")
    return diagnosis.message(where)


def initial_guess(prob: LiftProblem, weight_N: float, duration: float, progress: bool) -> np.ndarray:  # noqa: N803
    """The starting point of the first run (see the module docstring); with a standing-up phase, its ramp to
    upright from the lift's end (:meth:`liftpin.problem.stand_up.StandUp.initial`)."""
    if prob.flavour.kind == "spatial":
        x0 = _initial_guess_spatial(prob, progress)
    else:
        x0 = _initial_guess_sagittal(prob, weight_N, duration)
    return x0 if prob.stand_up is None else prob.stand_up.initial(x0)


def _initial_guess_sagittal(prob: LiftProblem, weight_N: float, duration: float) -> np.ndarray:  # noqa: N803
    """The static start and end postures (:func:`predict_posture`) joined by a ramp over ``duration`` [s]."""
    q0 = predict_posture(prob, 0.0, weight_N)
    q1 = predict_posture(prob, 1.0, weight_N)
    lay = prob.layout
    x0 = np.zeros(lay.nx)
    ramp = np.clip((np.arange(lay.n_ctrl) - 2) / max(lay.n_ctrl - 5, 1), 0, 1)
    for j in range(lay.n):
        for i in range(lay.n_ctrl):
            x0[lay.p_index(i, j)] = q0[j] + (q1[j] - q0[j]) * ramp[i]
    x0[lay.load_index] = weight_N / lay.n_loads / WEIGHT_SCALE_N
    x0[lay.t_index] = duration
    return x0


def _sagittal_name(name: str) -> str:
    """The sagittal10 joint a full40 joint maps to: lumbar and thoracic flexion to the spine, a side's joint to
    the paired one (``hip_flexion_r`` to ``hip_flexion``); other names are returned unchanged."""
    return "spine_flexion" if name in ("lumbar_flexion", "thoracic_flexion") else name.removesuffix(
        "_r").removesuffix("_l")


def sagittal_guess_task(task: LiftTask, subject: Subject) -> LiftTask:
    """The sagittal10 task whose prediction is the 3D initial guess: the same task, node-only, without the 3D
    experiment's ground reactions, and with the joint-name options in sagittal10's names. Fixed postures
    (``start_posture_rad``, ``end_posture_rad``): a side's angle goes to the paired joint (the mean when both sides
    are fixed), lumbar + thoracic flexion to the spine when both are fixed; ``end_range_margin_joints``: the
    sagittal joints they map to (no margin when none does). A name with no sagittal counterpart is left out: the
    guess is a starting point, and the 3D problem holds the task as written."""
    base = dataclasses.replace(task, study=dataclasses.replace(task.study, model="sagittal10"),
                               solver=dataclasses.replace(task.solver, progress=False, refine=False),
                               experiment=dataclasses.replace(task.experiment, grf=None),
                               motion=dataclasses.replace(task.motion, start_posture_rad={}, end_posture_rad={},
                                                          end_range_margin_joints=()))
    mo = task.motion
    if not (mo.start_posture_rad or mo.end_posture_rad or mo.end_range_margin_joints):
        return base
    sagittal = LiftProblem(base, subject)
    independent = sagittal.flavour.independent

    def posture(angles: dict[str, float]) -> dict[str, float]:
        out: dict[str, float] = {}
        if "lumbar_flexion" in angles and "thoracic_flexion" in angles:
            out["spine_flexion"] = angles["lumbar_flexion"] + angles["thoracic_flexion"]
        sides: dict[str, list[float]] = {}
        for name, angle in angles.items():
            if name in ("lumbar_flexion", "thoracic_flexion"):
                continue
            sides.setdefault(_sagittal_name(name), []).append(angle)
        out.update({n: float(np.mean(v)) for n, v in sides.items() if n in independent and n not in out})
        return out

    held = sagittal.end_margin_joints() if mo.end_range_margin_deg > 0 else []
    named = {_sagittal_name(n) for n in mo.end_range_margin_joints}
    margin_joints = tuple(n for n in held if n in named)
    motion = dataclasses.replace(
        base.motion, start_posture_rad=posture(mo.start_posture_rad), end_posture_rad=posture(mo.end_posture_rad),
        end_range_margin_joints=margin_joints,
        end_range_margin_deg=mo.end_range_margin_deg if margin_joints or not mo.end_range_margin_joints else 0.0)
    return dataclasses.replace(base, motion=motion)


def _initial_guess_spatial(prob: LiftProblem, progress: bool) -> np.ndarray:
    """The sagittal10 prediction of the same task (node-only), its sagittal angles on both sides (the 2D spine
    angle to the lumbar joint), shoulders abducted, an even split of the ground reaction. The 2D prediction
    solves the same task (its starts, and its standing-up phase with ``motion.stand_up``); only its lift is
    carried over, and :func:`initial_guess` fills the standing-up phase."""
    task2 = sagittal_guess_task(prob.task, prob.subject)
    try:
        sol2 = predict(task2, prob.subject, progress=False)
    except LiftpinError as err:
        if type(err) is not LiftpinError:  # a typed error names its field and model itself
            raise
        # e.g. no feasible static posture: say that the 2D guess found it, not the 3D problem
        raise LiftpinError(f"{err} (found by the 3D initial guess: the sagittal10 prediction of the same "
                           "task)") from err
    if not sol2.success:
        raise LiftpinError("the 2D prediction used as the 3D initial guess did not converge: " + sol2.reason())
    if progress:
        print(f"  [2D warm start] W = {sol2.weight_N:.1f} N, T = {sol2.lift_time_s:.3f} s", flush=True)
    tr = sol2.trajectories
    from liftpin.problem.splines import basis, least_squares

    lay, fl = prob.layout, prob.flavour
    b = basis(lay.n_ctrl, tr["s"]).values
    x0 = np.zeros(lay.nx)
    for j, name in enumerate(fl.independent):
        # the 2D spine angle goes to the lumbar joint alone: thoracic flexion starts at 0
        source = None if name == "thoracic_flexion" else _sagittal_name(name)
        if source in sol2.joint_names:
            target = sol2.column(source)
        elif source == "shoulder_abduction":
            target = np.full(len(b), INITIAL_ABDUCTION_RAD)
        else:
            target = np.zeros(len(b))
        ctrl = least_squares(b, target)
        ctrl[:3], ctrl[-3:] = target[0], target[-1]  # keep the static start and end
        for i in range(lay.n_ctrl):
            x0[lay.p_index(i, j)] = ctrl[i]
    x0[lay.load_index] = sol2.weight_N / 2 / WEIGHT_SCALE_N
    x0[lay.t_index] = sol2.lift_time_s
    lbx, ubx = prob.bounds()
    return np.clip(x0, lbx, ubx)


# --- runs --------------------------------------------------------------------------------------------------------
class RunLog:
    """Numbered progress lines, one per IPOPT run ("run k of n" where n is known)."""

    def __init__(self, progress: bool, planned: int | None) -> None:
        self.progress, self.planned, self.count = progress, planned, 0

    def line(self, run: SolverRun) -> None:
        self.count += 1
        if self.progress:
            of = f" of {self.planned}" if self.planned else ""
            print(f"  run {self.count}{of} [{run.label}] {run.status}: {run.iterations} iterations, "
                  f"{run.solve_s:.2f} s, J = {run.objective:.6g}", flush=True)

    def note(self, text: str) -> None:
        if self.progress:
            print(f"  {text}", flush=True)


def _run(label: str, built, x0, p, lbx, ubx, log: RunLog, lam_g0=None, lam_x0=None) -> SolverRun:
    if built.progress is not None:
        built.progress.reset(label)
    t0 = time.perf_counter()
    with _single_thread():
        res = built.solve(x0, p, lbx, ubx, lam_g0, lam_x0)
    elapsed = time.perf_counter() - t0
    stats = built.solver.stats()
    timings = {k.removeprefix("t_wall_"): float(v) for k, v in stats.items() if k.startswith("t_wall_nlp")
               or k == "t_wall_callback_fun"}
    timings.update({k.removeprefix("n_call_") + "_calls": int(v) for k, v in stats.items()
                    if k.startswith("n_call_nlp") or k == "n_call_callback_fun"})
    run = SolverRun(label, stats["return_status"], int(stats["iter_count"]), elapsed, res["f"], res["x"],
                    res["lam_g"], res["lam_x"],
                    built.names, timings=timings,
                    size={"variables": built.nx, "constraints": built.ng, "nodes": built.n_nodes},
                    node_of_row=built.node_of_row, row_in_fn=built.row_in_fn)
    log.line(run)
    return run


WARM_START = {  # IPOPT options of a re-solve from a solution and its multipliers (the refinement runs)
    "ipopt.warm_start_init_point": "yes", "ipopt.warm_start_bound_push": 1e-6,
    "ipopt.warm_start_slack_bound_push": 1e-6, "ipopt.warm_start_mult_bound_push": 1e-6, "ipopt.mu_init": 1e-4,
}


WORKING_BAND = 0.3  # a held node row this close to its bound (in its normalised unit: strength ratio, force /
# body weight, m, rad) at a point a run reached joins the working set given to IPOPT
START_BAND = 1.0  # ... at the point a run starts from (a wider band: the run is still to find its active rows)
OUTSIDE_TOL = 1e-7  # a row outside the working set violated by more than this is added and the run repeated
WARM_NEIGHBOUR = 0.5  # a row new to a re-solve starts from this share of the multiplier of the same row at the
# nearest node (in time) of the run it starts from, where there is one, else from 0


class WorkingSet:
    """The node rows given to IPOPT, by node (phase, normalised time), so that it survives nodes being added
    (which renumbers them): every held row that has come within its band of its bound at a point the solve
    started from (:data:`START_BAND`) or reached (:data:`WORKING_BAND`). Rows outside it are checked at every
    node after every run (:class:`Refiner`) and in the final solution (:func:`_solution`)."""

    def __init__(self) -> None:
        self.rows: dict[tuple[str, float], np.ndarray] = {}

    def mask(self, prob: LiftProblem) -> np.ndarray:
        """[rows x nodes] bool on the problem's current grid."""
        ng = len(prob.node_names)
        return np.column_stack([self.rows.get(k, np.zeros(ng, bool)) for k in prob.node_keys()])

    def add(self, prob: LiftProblem, slack: np.ndarray, band: float) -> int:
        """Add the rows whose slack [rows x nodes] is below ``band``; the number added."""
        added = 0
        for key, near in zip(prob.node_keys(), (slack < band).T, strict=True):
            old = self.rows.get(key)
            added += int(near.sum()) if old is None else int((near & ~old).sum())
            self.rows[key] = near.copy() if old is None else (old | near)
        return added


def warm_multipliers(run: SolverRun, keys_before: list[tuple[str, float]], built) -> np.ndarray:
    """Constraint multipliers for a re-solve of ``built`` from ``run`` (which solved a problem whose nodes had the
    keys ``keys_before``): a row the run had keeps its multiplier; a new row at a new node starts from
    :data:`WARM_NEIGHBOUR` times the multiplier of the same row at the nearest node of the run in that phase (a
    node added at the peak of a row that binds nearby most likely binds too), else from 0."""
    old = dict(zip(run.names, run.lam_g, strict=True))
    nearest: dict[tuple[str, int], list[tuple[float, float]]] = {}
    for lam, k, r in zip(run.lam_g, run.node_of_row, run.row_in_fn, strict=True):
        if k >= 0:
            phase, s = keys_before[k]
            nearest.setdefault((phase, int(r)), []).append((s, float(lam)))
    keys = built.node_keys
    out = np.zeros(len(built.names))
    for i, name in enumerate(built.names):
        if name in old:
            out[i] = old[name]
        elif built.node_of_row[i] >= 0:
            phase, s = keys[built.node_of_row[i]]
            near = nearest.get((phase, int(built.row_in_fn[i])))
            if near:
                out[i] = WARM_NEIGHBOUR * min(near, key=lambda c: abs(c[0] - s))[1]
    return out


class Refiner:
    """Between-node constraint check and working set (see :class:`liftpin.task.Solver`): after a run, adds the
    times where a node constraint is exceeded on the check grid as constraint-only nodes (with the brackets of
    :func:`liftpin.problem.refinement.bracket_times` where a peak drifts beside a node of its block), and to the
    working set every held row near or beyond its bound; rebuilds and re-solves from the run's solution and
    multipliers (IPOPT warm start, so that the re-solve corrects the optimum it starts from instead of wandering
    to another one), until the check grid is clean and no row outside the working set is violated, or
    ``max_refinements`` rounds are spent."""

    def __init__(self, prob: LiftProblem, lbx: np.ndarray, ubx: np.ndarray, log: RunLog) -> None:
        self.prob, self.lbx, self.ubx, self.log = prob, lbx, ubx, log
        self.build_s = 0.0  # time spent rebuilding [s]
        self.rounds = 0
        self.working = WorkingSet()

    def start(self, x0: np.ndarray) -> object:
        """The NLP of a run from ``x0``: the working set grown by the rows near their bound there."""
        t0 = time.perf_counter()
        self.working.add(self.prob, self.prob.node_slack(x0), START_BAND)
        built, _ = self.prob.build(None, self.working.mask(self.prob))
        self.build_s += time.perf_counter() - t0
        return built

    def __call__(self, label: str, built, run: SolverRun, p) -> tuple[list[SolverRun], object]:
        prob, sv = self.prob, self.prob.task.solver
        runs: list[SolverRun] = []
        for _ in range(sv.max_refinements if sv.refine else 1):
            keys_before = prob.node_keys()
            new = prob.pending_refinements(run.x, bracket=True) if sv.refine else None
            if new is not None and len(new):
                prob.add_refinements(new)
            slack = prob.node_slack(run.x)
            outside = (slack < -OUTSIDE_TOL) & ~self.working.mask(prob)
            if (new is None or not len(new)) and not outside.any():
                break
            t0 = time.perf_counter()
            self.working.add(prob, slack, WORKING_BAND)
            built, _ = prob.build(WARM_START, self.working.mask(prob))
            self.build_s += time.perf_counter() - t0
            self.rounds += 1
            what = ", ".join(([f"+{len(new)} nodes"] if new is not None and len(new) else [])
                             + ([f"+{int(outside.sum())} rows"] if outside.any() else []))
            previous = run
            run = _run(f"{label} {what}", built, run.x, p, self.lbx, self.ubx, self.log,
                       warm_multipliers(run, keys_before, built), run.lam_x)
            runs.append(run)
            if not run.converged:  # the warm start failed: the same problem from the same point, cold
                run.superseded = True
                t0 = time.perf_counter()
                built, _ = prob.build(None, self.working.mask(prob))
                self.build_s += time.perf_counter() - t0
                run = _run(f"{label} {what}, cold", built, previous.x, p, self.lbx, self.ubx, self.log)
                runs.append(run)
                if not run.converged:  # refining further from a failed point would only compound it
                    break
        return runs, built


def solve_sequence(built, x0: np.ndarray | list[tuple[float, np.ndarray]], lbx: np.ndarray, ubx: np.ndarray,
                   prob: LiftProblem, log: RunLog, refine: Refiner | None = None
                   ) -> tuple[list[SolverRun], dict, object, str | None]:
    """The IPOPT runs of the task: one for ``min_effort`` (or one per start, see :func:`_best_start`); A, B and C
    (Eq. 9 normalised by A and B) for ``max_weight``, each followed by its refinement re-runs (labelled ``+k
    nodes``). ``x0``: the starting point, or for ``min_effort`` a list of (initial lift time [s], starting point).
    Returns the runs, the normalisation (single-objective optima and the weights of Eq. 9; for several starts
    also ``starts``), the final built problem and, when the sequence had to stop early, why."""
    runs: list[SolverRun] = []
    task = prob.task
    if isinstance(x0, list):
        if task.objective.kind == "max_weight":
            return _best_start_max_weight(built, x0, lbx, ubx, prob, log, refine)
        return _best_start(built, x0, lbx, ubx, prob, log, refine)

    def step(label: str, start: np.ndarray, p: list[float]) -> SolverRun:
        nonlocal built
        mine, built = _run_refined(label, built, start, p, lbx, ubx, log, refine)
        runs.extend(mine)
        return runs[-1]

    if task.objective.kind == "min_effort":
        step("min effort", x0, _min_effort_p(task))
        return runs, {}, built, None
    runs, run_a, run_b, built = _runs_a_and_b("", built, x0, lbx, ubx, prob, log, refine)
    w_a, w_b = prob.layout.weight_N(run_a.x), prob.layout.weight_N(run_b.x)
    e_a, e_b = (built.f(r.x, EFFORT_ALONE_P) for r in (run_a, run_b))
    norm = {"effort_A": e_a, "effort_B": e_b, "weight_A_N": w_a, "weight_B_N": w_b}
    if not (run_a.converged and run_b.converged) or e_b <= e_a or w_b <= w_a:
        return runs, norm, built, (
            f"the normalisation runs of Eq. 9 did not give a usable range (run A: {run_a.status}, run B: "
            f"{run_b.status}; effort A {e_a:.4g}, B {e_b:.4g}; weight A {w_a:.4g} N, B {w_b:.4g} N)")
    norm.update(_eq9_weights(task, norm))
    step("C: Eq. 9", run_b.x, _eq9_p(norm))
    return runs, norm, built, None


def _runs_a_and_b(tag: str, built, x0: np.ndarray, lbx: np.ndarray, ubx: np.ndarray, prob: LiftProblem,
                  log: RunLog, refine: Refiner | None) -> tuple[list[SolverRun], SolverRun, SolverRun, object]:
    """The normalisation runs of Eq. 9 from one start, each with its refinement: A (effort alone) from ``x0``,
    then B (weight alone) from A's solution. A's optimum carries no box (W at its lower bound), a poor start for
    the heaviest box: when B fails it is repeated once from ``x0`` on A's grid, the failed runs kept in the log,
    marked superseded. ``tag`` follows the run labels (``" from W0 = …"`` for one of several starts). Returns the
    runs, A's and B's last runs and the last built problem."""
    runs, built = _run_refined(f"A: min effort{tag}", built, x0, EFFORT_ALONE_P, lbx, ubx, log, refine)
    run_a, grid_a, built_a = runs[-1], prob.grid, built
    mine, built = _run_refined(f"B: max weight{tag}", built, run_a.x, WEIGHT_ALONE_P, lbx, ubx, log, refine)
    if not mine[-1].converged:
        for r in mine:
            r.superseded = True
        log.note(f"run B{tag} ended {mine[-1].status} from run A's solution; repeating it from the initial guess")
        runs += mine
        prob.set_grid(grid_a)
        mine, built = _run_refined(f"B: max weight{tag} (from the initial guess)", built_a, x0,
                                   WEIGHT_ALONE_P, lbx, ubx, log, refine)
    return runs + mine, run_a, mine[-1], built


def _eq9_weights(task: LiftTask, norm: dict) -> dict[str, float]:
    """The weights of Eq. 9 from the normalisation runs' effort [s] and weight [N]: ``c_effort = w1/(E_B - E_A)``,
    ``c_weight = w2/(log(W_B + 10) - log(W_A + 10))``; with ``objective.w_end_discomfort`` > 0 also
    ``c_discomfort``, that weight (the normalised terms span 0..w1 and 0..w2, the discomfort 0..1 per joint)."""
    return {"c_effort": task.objective.w_effort / (norm["effort_B"] - norm["effort_A"]),
            "c_weight": task.objective.w_weight / (np.log(norm["weight_B_N"] + LOG_OFFSET_N)
                                                   - np.log(norm["weight_A_N"] + LOG_OFFSET_N)),
            **({"c_discomfort": task.objective.w_end_discomfort} if task.objective.w_end_discomfort > 0 else {})}


def _eq9_p(norm: dict) -> list[float]:
    """The objective weights ``p`` of run C (Eq. 9 under the normalisation ``norm``), with the end posture's
    discomfort weight when the task has one (``objective.w_end_discomfort``, in Eq. 9's normalised units)."""
    return [norm["c_effort"], norm["c_weight"], norm.get("c_discomfort", 0.0)]


def _min_effort_p(task: LiftTask) -> list[float]:
    """The objective weights ``p`` of a ``min_effort`` run: the effort integral, plus the end posture's discomfort
    (``objective.w_end_discomfort`` [s], 0 without it)."""
    return [1.0, 0.0, task.objective.w_end_discomfort]


def _best_start(built, starts: list[tuple[float, float, np.ndarray]], lbx: np.ndarray, ubx: np.ndarray,
                prob: LiftProblem, log: RunLog, refine: Refiner | None
                ) -> tuple[list[SolverRun], dict, object, str | None]:
    """``min_effort`` from each start (``solver.initial_lift_times_s``), each on the initial grid with its own
    refinement; keeps the start whose last run converged clean on the check grid with the lowest objective (a
    failed or unclean start only if every start is), restores its grid and puts its runs last; the runs of the
    other starts stay in the log, marked superseded. ``starts`` in the returned normalisation lists every start:
    its initial lift time, objective, final lift time, whether it was clean, and which one was kept."""
    grid0, built0 = prob.grid, built
    tried = []
    for _w0, t0, x0 in starts:
        prob.set_grid(grid0)
        mine, built_k = _run_refined(f"min effort from T0 = {t0:g} s", built0, x0, _min_effort_p(prob.task),
                                     lbx, ubx, log, refine)
        tried.append(_finished_start(prob, mine, built_k, {"initial_lift_time_s": t0}))
    best = _keep_best(prob, tried)
    log.note("starts (initial lift time -> objective): " + ", ".join(
        f"{c['summary']['initial_lift_time_s']:g} s -> {c['summary']['objective']:.6g}"
        f"{'' if c['summary']['clean'] else ' (not clean)'}{' kept' if c is best else ''}" for c in tried))
    return _ordered_runs(tried, best), {"starts": [c["summary"] for c in tried]}, best["built"], None


def _finished_start(prob: LiftProblem, runs: list[SolverRun], built, summary: dict) -> dict:
    """One start's record: its runs, grid and built problem, and its summary completed with the last run's
    objective, lift time [s] and whether it converged clean on the check grid."""
    final = runs[-1]
    clean = bool(final.converged and not len(prob.pending_refinements(final.x)))
    summary.update({"objective": final.objective, "lift_time_s": float(final.x[prob.layout.t_index]),
                    "clean": clean})
    return {"key": (not clean, final.objective if np.isfinite(final.objective) else np.inf),
            "runs": runs, "grid": prob.grid, "built": built, "summary": summary}


def _keep_best(prob: LiftProblem, tried: list[dict]) -> dict:
    """The start with the lowest key (clean first, then the objective; the first start on a tie), marked kept,
    its grid restored; the runs of the others marked superseded."""
    best = min(tried, key=lambda c: c["key"])
    for c in tried:
        c["summary"]["kept"] = c is best
        if c is not best:
            for r in c["runs"]:
                r.superseded = True
    prob.set_grid(best["grid"])
    return best


def _ordered_runs(tried: list[dict], best: dict) -> list[SolverRun]:
    """Every start's runs, the kept start's last (the solution is the last run)."""
    return [r for c in tried if c is not best for r in c["runs"]] + best["runs"]


def _best_start_max_weight(built, starts: list[tuple[float, float, np.ndarray]], lbx: np.ndarray,
                           ubx: np.ndarray, prob: LiftProblem, log: RunLog, refine: Refiner | None
                           ) -> tuple[list[SolverRun], dict, object, str | None]:
    """``max_weight`` from several starts (``solver.initial_weights_N`` × ``solver.initial_lift_times_s``).

    Runs A and B (:func:`_runs_a_and_b`) from every start, each start on the initial grid with its own
    refinement. Eq. 9 is normalised by the best of them: the
    A run of least effort and the B run of the heaviest weight (the least effort on a tie), which may come from
    different starts. Run C (Eq. 9 under that one normalisation) then solves from every start's B, so that the
    starts' objectives compare, and the start whose C converged clean with the lowest objective is kept (see
    :func:`_keep_best`); a failed A of the kept start is then superseded (the normalisation's A is another
    start's). The normalisation names the starts of its A and B (``A_from``, ``B_from``); ``starts``
    lists every start with its A effort, B weight, C objective, weight and lift time."""
    grid0, built0 = prob.grid, built
    lay = prob.layout
    firsts = []
    for w0, t0, x0 in starts:
        tag = f"W0 = {w0:g} N, T0 = {t0:g} s"
        prob.set_grid(grid0)
        runs, run_a, run_b, built_k = _runs_a_and_b(f" from {tag}", built0, x0, lbx, ubx, prob, log, refine)
        f = built_k.f
        firsts.append({"tag": tag, "w0": w0, "t0": t0, "a": run_a, "b": run_b, "runs": runs, "built": built_k,
                       "grid": prob.grid, "effort_A": float(f(run_a.x, EFFORT_ALONE_P)),
                       "effort_B": float(f(run_b.x, EFFORT_ALONE_P)), "weight_A_N": lay.weight_N(run_a.x),
                       "weight_B_N": lay.weight_N(run_b.x)})
    with_a = [c for c in firsts if c["a"].converged]
    with_b = [c for c in firsts if c["b"].converged]
    norm: dict = {}
    failure = None
    if with_a and with_b:
        best_a = min(with_a, key=lambda c: c["effort_A"])
        best_b = min(with_b, key=lambda c: (-c["weight_B_N"], c["effort_B"]))
        e_a, e_b = best_a["effort_A"], best_b["effort_B"]
        w_a, w_b = best_a["weight_A_N"], best_b["weight_B_N"]
        norm = {"effort_A": e_a, "effort_B": e_b, "weight_A_N": w_a, "weight_B_N": w_b, "A_from": best_a["tag"],
                "B_from": best_b["tag"]}
        if e_b <= e_a or w_b <= w_a:
            failure = (f"the normalisation runs of Eq. 9 did not give a usable range (best A from {best_a['tag']}: "
                       f"effort {e_a:.4g}, weight {w_a:.4g} N; best B from {best_b['tag']}: effort {e_b:.4g}, "
                       f"weight {w_b:.4g} N)")
    else:
        failure = ("the normalisation runs of Eq. 9 did not converge from any start (A: "
                   + ", ".join(f"{c['tag']} {c['a'].status}" for c in firsts) + "; B: "
                   + ", ".join(f"{c['tag']} {c['b'].status}" for c in firsts) + ")")
    if failure is None:
        norm.update(_eq9_weights(prob.task, norm))
    tried = []
    for c in firsts:
        summary = {"initial_weight_N": c["w0"], "initial_lift_time_s": c["t0"], "effort_A": c["effort_A"],
                   "weight_B_N": c["weight_B_N"]}
        if failure is None and c["b"].converged:
            prob.set_grid(c["grid"])
            mine, built_k = _run_refined(f"C: Eq. 9 from {c['tag']}", c["built"], c["b"].x,
                                         _eq9_p(norm), lbx, ubx, log, refine)
            c["runs"] += mine
            record = _finished_start(prob, c["runs"], built_k, summary)
            record["summary"]["weight_N"] = lay.weight_N(mine[-1].x)
        else:  # no C from this start: its objective is not comparable; kept only if no start has a C
            record = _finished_start(prob, c["runs"], c["built"], summary)
            record["key"] = (True, np.inf)
            record["summary"].update({"objective": None, "clean": False, "weight_N": None})
        tried.append(record)
    best = _keep_best(prob, tried)
    if failure is None and best["key"][1] == np.inf:
        failure = "run C (Eq. 9) did not converge from any start"
    kept = next(f for f, c in zip(firsts, tried, strict=True) if c is best)
    if failure is None and not kept["a"].converged:
        # the normalisation's A is another start's (A_from names it): the kept start's failed A is not used
        for r in kept["runs"]:
            if r.label.startswith("A: ") and not r.converged:
                r.superseded = True
        log.note(f"run A from the kept start ({kept['tag']}) ended {kept['a'].status}; Eq. 9 is normalised by "
                 f"run A from {norm['A_from']}, so it is superseded")
    log.note("starts (W0, T0 -> W, objective): " + ", ".join(
        f"{c['summary']['initial_weight_N']:g} N, {c['summary']['initial_lift_time_s']:g} s -> "
        + ("no run C" if c["summary"]["weight_N"] is None else
           f"{c['summary']['weight_N']:.2f} N, {c['summary']['objective']:.6g}")
        + f"{'' if c['summary']['clean'] else ' (not clean)'}{' kept' if c is best else ''}" for c in tried))
    norm["starts"] = [c["summary"] for c in tried]
    return _ordered_runs(tried, best), norm, best["built"], failure


def _run_refined(label: str, built, x0: np.ndarray, p: list[float], lbx: np.ndarray, ubx: np.ndarray,
                 log: RunLog, refine: Refiner | None) -> tuple[list[SolverRun], object]:
    """One IPOPT run from ``x0`` and its refinement re-runs; the runs and the last built problem."""
    if refine is not None:
        built = refine.start(x0)
    run = _run(label, built, x0, p, lbx, ubx, log)
    runs = [run]
    if refine is not None and run.converged:  # refining a failed run would only repeat the failure
        more, built = refine(label, built, run, p)
        runs.extend(more)
    return runs, built


def start_points(task: LiftTask) -> list[tuple[float, float]]:
    """(initial box weight [N], initial lift time [s]) of each start of the task (see :class:`liftpin.task.Solver`),
    clipped to the task's bounds and without repeats: the weight is the fixed ``box_weight_N`` for ``min_effort``;
    the lift time the fixed ``lift_time_s`` when there is one."""
    mo, sv, kind = task.motion, task.solver, task.objective.kind
    if mo.lift_time_s is not None:
        times = [mo.lift_time_s]
    else:
        given = sv.initial_lift_times_s or DEFAULT_INITIAL_LIFT_TIMES_S[kind]
        times = sorted({float(np.clip(t, *mo.lift_time_bounds_s)) for t in given})
    if kind == "min_effort":
        weights = [mo.box_weight_N]
    else:
        if sv.initial_weights_N is None:  # not clipped: the guess's posture holds it, the clipped vector less
            weights = [max(mo.weight_bounds_N[0], DEFAULT_INITIAL_WEIGHT_N)]
        else:
            weights = sorted({float(np.clip(w, *mo.weight_bounds_N)) for w in sv.initial_weights_N})
    return [(w, t) for w in weights for t in times]


def planned_runs(task: LiftTask) -> int:
    """Runs of the sequence without refinement re-runs: per start one for ``min_effort``, three (A, B, C) for
    ``max_weight``; the 3D problem starts once, from its 2D guess."""
    per = 1 if task.objective.kind == "min_effort" else 3
    return per * (1 if task.study.model == "full40" else len(start_points(task)))


def predict(task: LiftTask, subject: Subject | None = None, progress: bool | None = None,
            start: Solution | np.ndarray | None = None) -> Solution:
    """Solve ``task`` (see the module docstring) and return the checked :class:`Solution` (sealed when it
    cannot be trusted). Every numerical step runs on one BLAS/OpenMP thread.

    ``start``: a trusted solution of the same model and solver grid (another subject or a neighbouring task),
    or its decision vector ``Solution.x``, which, clipped to this problem's bounds, replaces liftpin's own
    initial guess (the static postures at the start and end); a population sweep can warm-start each person
    from a solved neighbour.
    """
    with _single_thread():
        return _predict(task, subject, progress, start)


def _predict(task: LiftTask, subject: Subject | None, progress: bool | None,
             start: Solution | np.ndarray | None = None) -> Solution:
    subject = subject or load_subject(task.study.subject)
    progress = task.solver.progress if progress is None else progress
    if progress != task.solver.progress:  # the IPOPT iteration lines follow the argument too, not only the log
        task = dataclasses.replace(task, solver=dataclasses.replace(task.solver, progress=progress))
    log = RunLog(progress, None if task.solver.refine else planned_runs(task))
    t_build = time.perf_counter()
    log.note(f"building the {task.study.model} problem (symbolic dynamics and derivatives)")
    experiment.load(task)  # measured data are read once, before the problem is built
    prob = LiftProblem(task, subject)
    built = None
    build_s = time.perf_counter() - t_build
    lbx, ubx = prob.bounds()
    mo = task.motion
    points = start_points(task)
    failed: list[dict] = []
    if start is not None:
        x0 = np.clip(_start_vector(start, prob), lbx, ubx)
    elif len(points) == 1 or prob.flavour.kind != "sagittal":
        # one start; in 3D the initial guess is the 2D prediction of the same task, which uses the starts
        w0, t0 = points[0]
        log.note("initial guess")
        try:
            x0 = np.clip(initial_guess(prob, w0, t0, progress), lbx, ubx)
        except LiftpinError:
            if task.objective.kind == "min_effort" or w0 == mo.weight_bounds_N[0] or task.solver.initial_weights_N:
                raise
            # the weight is a variable: a person who cannot hold the 50 N guess (a weak or heavy body at a floor
            # start) starts from the lowest allowed weight instead; if even that fails, the error says why
            log.note(f"no static posture holds {w0:g} N; the initial guess holds {mo.weight_bounds_N[0]:g} N")
            w0 = mo.weight_bounds_N[0]
            x0 = np.clip(initial_guess(prob, w0, t0, progress), lbx, ubx)
    else:
        x0, failed = _start_guesses(prob, points, lbx, ubx, progress, log)
    if task.motion.end_posture == "least_static_effort":
        # the end posture of least static effort, found from the initial guess's end, fixes the end of the lift
        log.note("end posture: least static effort holding the box at its end place")
        prob.fixed_end = least_static_effort_end(prob, x0[0][2] if isinstance(x0, list) else x0)
        lbx, ubx = prob.bounds()
        x0 = [(w, t, np.clip(x, lbx, ubx)) for w, t, x in x0] if isinstance(x0, list) else np.clip(x0, lbx, ubx)
    refiner = Refiner(prob, lbx, ubx, log)
    runs, norm, built, failure = solve_sequence(built, x0, lbx, ubx, prob, log, refine=refiner)
    starts = norm.pop("starts", []) + failed
    sol = _solution(prob, built, runs, norm, failure, build_s + refiner.build_s, refiner.rounds)
    sol.starts = starts
    return sol


def _start_guesses(prob: LiftProblem, points: list[tuple[float, float]], lbx: np.ndarray, ubx: np.ndarray,
                   progress: bool, log: RunLog) -> tuple[list[tuple[float, float, np.ndarray]], list[dict]]:
    """The initial guess of each start (weight [N], lift time [s]): the static postures holding the start's
    weight (computed once per weight) joined by a ramp over its lift time. A start whose weight no static
    posture holds is left out and listed (``error``); when that leaves none, the first such error is raised."""
    guesses, failed, errors, postures = [], [], [], {}
    for w0, t0 in points:
        if w0 not in postures:
            log.note(f"initial guess holding {w0:g} N")
            try:
                postures[w0] = np.clip(initial_guess(prob, w0, t0, progress), lbx, ubx)
            except LiftpinError as err:
                postures[w0] = err
        if isinstance(postures[w0], LiftpinError):
            errors.append(postures[w0])
            failed.append({"initial_weight_N": w0, "initial_lift_time_s": t0, "kept": False,
                           "error": " ".join(str(postures[w0]).split())})
            continue
        x = postures[w0].copy()
        x[prob.layout.t_index] = t0
        guesses.append((w0, t0, np.clip(x, lbx, ubx)))
    if not guesses:
        raise errors[0]
    if failed:
        log.note(f"{len(failed)} of {len(points)} starts left out: no static posture holds their weight")
    return guesses, failed


def _start_vector(start: Solution | np.ndarray, prob: LiftProblem) -> np.ndarray:
    """The decision vector of ``start`` (a solution, or a decision vector such as ``Solution.x``) if it has this
    problem's layout; else a :class:`LiftpinError` naming what differs."""
    if isinstance(start, Solution):
        if start.model != prob.name:
            raise InvalidFieldError("start", start.model, f"a solution of the {prob.name} model")
        x = np.asarray(start.x, dtype=float)  # raises SealedSolutionError for an untrusted solution
    else:
        x = np.asarray(start, dtype=float)
        if not np.all(np.isfinite(x)):
            raise InvalidFieldError("start", "a vector with NaN or infinite entries", "finite numbers")
    if x.shape != (prob.layout.nx,):
        raise InvalidFieldError("start", f"a decision vector of {x.size} values",
                                f"{prob.layout.nx} values (the same solver.n_control_points and model)")
    return x


def _solution(prob: LiftProblem, built, runs: list[SolverRun], norm: dict, failure: str | None, build_s: float,
              rounds: int) -> Solution:
    task = prob.task
    names = built.names
    final = runs[-1]
    g = built.g(final.x, EFFORT_ALONE_P)
    viol = violations(g, built.lbg, built.ubg, names)
    # every held node row, the ones outside the working set too
    slack = prob.node_slack(final.x)
    seen = {v.name for v in viol}
    _, _, _, _, lbg_all, ubg_all, labels = prob.all_nodes()
    for r, k in zip(*np.nonzero(slack < -VIOLATION_TOL), strict=True):
        name = f"{labels[k]}:{prob.node_names[r]}"
        if name not in seen:
            value = float(ubg_all[r, k] - slack[r, k]) if np.isfinite(ubg_all[r, k]) and (
                not np.isfinite(lbg_all[r, k]) or ubg_all[r, k] - slack[r, k] > lbg_all[r, k]) else float(
                lbg_all[r, k] + slack[r, k])
            viol.append(Violation(name, value, float(lbg_all[r, k]), float(ubg_all[r, k])))
    viol = sorted(viol, key=lambda v: -v.amount)
    check = prob.check(final.x)
    between = [Violation(*v) for v in check.pop("beyond_tolerance")]
    if task.solver.refine:  # held to the check tolerances; otherwise only reported
        viol = sorted(viol + between, key=lambda v: -v.amount)
    check["beyond_tolerance"] = [v.name for v in between]
    stand_up = None
    if prob.stand_up is not None:  # its own check grid, refined and held to the same tolerances
        check_up = prob.stand_up.check(final.x)
        stand_up = prob.stand_up.summary(final.x, check_up)
        if task.solver.refine:
            viol = sorted(viol + [Violation(*v) for v in check_up["beyond_tolerance"]], key=lambda v: -v.amount)
    max_v = float(np.max(np.maximum(built.lbg - g, 0) + np.maximum(g - built.ubg, 0), initial=0.0))
    max_v = max([max_v] + [v.amount for v in viol])
    check.update({"constraint_only_nodes": len(prob.extra_s) + len(prob.pinned_s), "refinements": rounds,
                  "constraint_only_nodes_by_block": {b: sum(b in held for held in prob.extra.values())
                                           for b in sorted(set().union(*prob.extra.values()))}})
    active = active_rows(prob, built, g, final)
    return _solution_of(prob, final.x.copy(), objective=final.objective, runs=runs, build_s=build_s,
                        max_violation=max_v, violated=viol, normalization=norm, active=active, check_grid=check,
                        failure=failure, sizes={"variables": built.nx, "constraints": built.ng,
                                                "nodes": built.n_nodes}, stand_up=stand_up)


def _solution_of(prob: LiftProblem, x: np.ndarray, **fields) -> Solution:
    """A :class:`Solution` of ``x`` on ``prob``: the fields every solution has, plus ``fields``."""
    task, lay, fl, model = prob.task, prob.layout, prob.flavour, prob.loaded.model
    loads = lay.loads_N(x)
    return Solution(
        model=task.study.model, flavour=fl.kind, dof=model.nv, objective_kind=task.objective.kind,
        loads_N={(h or "hands"): float(w) for h, w in zip(fl.hand_labels, loads, strict=True)},
        lift_time_s=float(x[lay.t_index]), sampler=lambda s: prob.sample(x, s), x_final=x,
        node_s=prob.objective_s.copy(), joint_names=list(model.names[1:]), strength_dofs=list(fl.strength),
        range_check=lambda: range_bounds(prob, x),
        stand_up_sampler=None if prob.stand_up is None else (lambda s: prob.stand_up.sample(x, s)),
        contacts=[c.label or "feet" for c in prob.quantities.contacts], hands=[h or "hands" for h in fl.hand_labels],
        descriptions=dict(fl.descriptions), end_discomfort=prob.end_discomfort_summary(x), **fields,
    )


def solution_from_vector(task: LiftTask, subject: Subject, x: np.ndarray) -> Solution:
    """The trusted solution of a decision vector read back from a prediction folder (``liftpin export``): the
    problem is rebuilt (not solved) and every node constraint re-checked at the objective nodes and on the check
    grid; a vector that fails them is returned sealed."""
    prob = LiftProblem(task, subject)
    if len(x) != prob.layout.nx:
        raise LiftpinError(f"decision_vector has {len(x)} values; the task's {task.study.model} problem has "
                           f"{prob.layout.nx}")
    g = prob.node_values(x, prob.node_s)
    lbg, ubg = prob.node_lbg, prob.node_ubg
    labels = [f"{lab}:{nm}" for lab in prob.node_labels for nm in prob.node_names]
    viol = violations(g.ravel(order="F"), lbg.ravel(order="F"), ubg.ravel(order="F"), labels, 1e-4)
    check = prob.check(x)
    between = [Violation(*v) for v in check.pop("beyond_tolerance")] if task.solver.refine else []
    check.pop("beyond_tolerance", None)
    stand_up = None
    if prob.stand_up is not None:  # its nodes, and its own check grid
        up = prob.stand_up
        g_up = prob.node_rows(up.node_inputs(x, up.s))[0]
        lb_up, ub_up = up.bounds()
        labels_up = [f"{lab}:{nm}" for lab in up.labels for nm in prob.node_names]
        viol += violations(g_up.ravel(order="F"), lb_up.ravel(order="F"), ub_up.ravel(order="F"), labels_up, 1e-4)
        check_up = up.check(x)
        stand_up = up.summary(x, check_up)
        if task.solver.refine:
            between += [Violation(*v) for v in check_up["beyond_tolerance"]]
    run = SolverRun("read back", "Solve_Succeeded" if not viol else "Read_Back_Violated", 0, 0.0, float("nan"), x,
                    np.zeros(0))
    x = np.asarray(x, dtype=float)
    return _solution_of(prob, x, objective=float("nan"), runs=[run], build_s=0.0,
                        max_violation=max([0.0] + [v.amount for v in viol + between]), violated=viol + between,
                        check_grid=check, stand_up=stand_up)


def active_rows(prob: LiftProblem, built, g: np.ndarray, final: SolverRun) -> list[dict]:
    """Inequality rows within :data:`ACTIVE_TOL` of a bound with a non-zero multiplier: name, block, entry and
    time [s] (None for the global rows). Equalities (static ends, box locations) always hold and are left out."""
    names = built.names
    at_bound = np.minimum(np.abs(g - built.lbg), np.abs(g - built.ubg)) <= ACTIVE_TOL
    at_bound &= built.lbg < built.ubg
    duration = float(final.x[prob.layout.t_index])
    out = []
    for i in np.flatnonzero(at_bound & (np.abs(final.lam_g) > 1e-6)):
        name = names[i]
        row = name.split(":", 1)[-1]
        block, _, entry = row.partition("[")
        k = int(built.node_of_row[i]) if built.node_of_row[i] >= 0 else None
        if k is not None and k >= len(prob.node_s):  # a node of the standing-up phase, after t = T
            up = prob.stand_up
            time_s = duration + float(up.s[k - len(prob.node_s)] * final.x[prob.layout.tr_index])
        else:
            time_s = None if k is None else float(prob.node_s[k] * duration)
        out.append({"name": name, "block": block, "entry": entry.rstrip("]") or None, "time_s": time_s})
    return out

