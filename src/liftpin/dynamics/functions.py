"""Named ``casadi.Function`` objects of one model: inverse dynamics, frame kinematics, centre of mass.

:class:`SymbolicDynamics` is the one interface that the prediction code uses; two backends provide it:

- ``"liftpin"`` (default): the SX algorithms of :mod:`liftpin.dynamics.rnea` and :mod:`.kinematics`, built over
  the ``pin.Model`` constants; needs only the pip wheels.
- ``"pinocchio-casadi"``: Pinocchio's own CasADi bindings (``pinocchio.casadi``, in the conda packages only).
"""

from __future__ import annotations

import functools
import re
from collections.abc import Sequence

import casadi as ca
import pinocchio as pin

from liftpin.dynamics.kinematics import (
    ModelTree,
    center_of_mass,
    frame_classical_acceleration,
    frame_placement,
    frame_velocity,
)
from liftpin.dynamics.rnea import rnea_expression, world_wrenches_to_local
from liftpin.exceptions import LiftpinError, UnknownNameError

BACKENDS = ("liftpin", "pinocchio-casadi")


def _fname(prefix: str, frame: str) -> str:
    """A valid CasADi function name for ``prefix`` and a frame name (letters, digits, single underscores)."""
    return re.sub(r"_+", "_", re.sub(r"[^A-Za-z0-9]", "_", f"{prefix}_{frame}")).rstrip("_")


class SymbolicDynamics:
    """CasADi functions of ``model``, with external wrenches allowed on ``wrench_frames``.

    Functions (inputs and outputs are named; shapes in brackets):

    - ``rnea(q[nq], v[nv], a[nv], f_ext[6 x k]) -> tau[nv]``: column j of ``f_ext`` is the wrench (force [N],
      torque [N·m] about the frame origin) on ``wrench_frames[j]``, in world axes.
    - ``rnea_local(q, v, a, f_joint[6 x (njoints-1)]) -> tau``: Pinocchio's ``fext`` layout (per joint, local frame).
    - ``frame_placement(name)``: ``q -> (p_frame_in_world[3], R_frame_to_world[3x3])``.
    - ``frame_velocity(name)``: ``(q, v) -> (v_frame[3], w_frame[3])``, LOCAL_WORLD_ALIGNED.
    - ``frame_acceleration(name)``: ``(q, v, a) -> (a_frame[3], alpha_frame[3])``: classical, world axes.
    - ``com``: ``q -> (p_com_in_world[3])``, bodies welded to the world included.
    """

    def __init__(self, model: pin.Model, wrench_frames: Sequence[str] = (), params=None) -> None:
        self.model = model
        self.tree = ModelTree(model, params)
        # with subject parameters (see ModelTree) the functions hold them as free symbols: called on SX they
        # give expressions in them; they cannot be evaluated on numbers
        self._opts = {"allow_free": True} if params is not None else {}
        self.wrench_frames = list(wrench_frames)
        self._wrench_ids = [self.tree.frame_id(f) for f in self.wrench_frames]
        self.q = ca.SX.sym("q", model.nq)
        self.v = ca.SX.sym("v", model.nv)
        self.a = ca.SX.sym("a", model.nv)
        self.f_ext = ca.SX.sym("f_ext", 6, len(self.wrench_frames))
        self._cache: dict[tuple[str, str], ca.Function] = {}

    @functools.cached_property
    def rnea(self) -> ca.Function:
        """``rnea(q, v, a, f_ext) -> tau`` (built on first use)."""
        return self._build_rnea()

    @functools.cached_property
    def total_mass(self) -> ca.SX:
        """Total mass of the model [kg] (bodies welded to the world included)."""
        return center_of_mass(self.tree, self.tree.forward(self.q))[1]

    def _build_rnea(self) -> ca.Function:
        fp = self.tree.forward(self.q, self.v, self.a, with_gravity=True)
        local = world_wrenches_to_local(self.tree, fp, self._wrench_ids, self.f_ext)
        tau = rnea_expression(self.tree, self.q, self.v, self.a, local, fp)
        return ca.Function("rnea", [self.q, self.v, self.a, self.f_ext], [tau],
                           ["q", "v", "a", "f_ext"], ["tau"], self._opts)

    def inverse_dynamics(self, q: ca.SX, v: ca.SX, a: ca.SX, f_ext: ca.SX):
        """SX torques plus the recursion's internals for expressions ``q, v, a, f_ext`` (6 x k).

        Returns ``(tau, joint_forces, forward_pass)``: ``joint_forces[i]`` is the wrench the parent exerts on joint
        i's subtree (local frame), ``joint_forces[0]`` the wrench of the world on the whole tree (world frame,
        about the origin).
        """
        fp = self.tree.forward(q, v, a, with_gravity=True)
        local = world_wrenches_to_local(self.tree, fp, self._wrench_ids, f_ext)
        forces: list = []
        tau = rnea_expression(self.tree, q, v, a, local, fp, joint_forces=forces)
        return tau, forces, fp

    @property
    def rnea_local(self) -> ca.Function:
        """RNEA with Pinocchio's per-joint local external forces (6 x (njoints-1))."""
        if ("rnea_local", "") not in self._cache:
            f_joint = ca.SX.sym("f_joint", 6, self.model.njoints - 1)
            local = [None] + [(f_joint[0:3, i - 1], f_joint[3:6, i - 1]) for i in range(1, self.model.njoints)]
            tau = rnea_expression(self.tree, self.q, self.v, self.a, local)
            self._cache[("rnea_local", "")] = ca.Function(
                "rnea_local", [self.q, self.v, self.a, f_joint], [tau], ["q", "v", "a", "f_joint"], ["tau"],
                self._opts)
        return self._cache[("rnea_local", "")]

    def frame_placement(self, name: str) -> ca.Function:
        key = ("placement", name)
        if key not in self._cache:
            r, p = frame_placement(self.tree, self.tree.forward(self.q), self.tree.frame_id(name))
            self._cache[key] = ca.Function(_fname("placement", name), [self.q], [p, r], ["q"], ["p", "R"],
                                           self._opts)
        return self._cache[key]

    def frame_velocity(self, name: str) -> ca.Function:
        key = ("velocity", name)
        if key not in self._cache:
            fp = self.tree.forward(self.q, self.v)
            lin, ang = frame_velocity(self.tree, fp, self.tree.frame_id(name))
            self._cache[key] = ca.Function(_fname("velocity", name), [self.q, self.v], [lin, ang], ["q", "v"],
                                           ["v_frame", "w_frame"], self._opts)
        return self._cache[key]

    def frame_acceleration(self, name: str) -> ca.Function:
        key = ("acceleration", name)
        if key not in self._cache:
            fp = self.tree.forward(self.q, self.v, self.a, with_gravity=False)
            lin, ang = frame_classical_acceleration(self.tree, fp, self.tree.frame_id(name))
            self._cache[key] = ca.Function(_fname("acceleration", name), [self.q, self.v, self.a], [lin, ang],
                                           ["q", "v", "a"], ["a_frame", "alpha_frame"], self._opts)
        return self._cache[key]

    @property
    def com(self) -> ca.Function:
        if ("com", "") not in self._cache:
            p, _ = center_of_mass(self.tree, self.tree.forward(self.q))
            self._cache[("com", "")] = ca.Function("com", [self.q], [p], ["q"], ["p_com"], self._opts)
        return self._cache[("com", "")]


class PinocchioCasadiDynamics(SymbolicDynamics):
    """The same interface, with the torques computed by ``pinocchio.casadi`` (conda builds of Pinocchio).

    Kinematic helpers are inherited (they need only the model constants); ``rnea`` uses ``cpin.rnea``.
    """

    def _build_rnea(self) -> ca.Function:
        try:
            import pinocchio.casadi as cpin
        except ImportError as err:  # pragma: no cover - depends on the installation
            raise LiftpinError(
                "backend 'pinocchio-casadi' needs pinocchio.casadi, which the pip wheels do not ship; "
                "install Pinocchio from conda-forge or use backend='liftpin'"
            ) from err
        cmodel = cpin.Model(self.model)
        cdata = cmodel.createData()
        cpin.forwardKinematics(cmodel, cdata, self.q)
        cpin.updateFramePlacements(cmodel, cdata)
        fext = [cpin.Force.Zero() for _ in range(self.model.njoints)]
        for k, frame in enumerate(self._wrench_ids):
            joint = self.model.frames[frame].parentJoint
            o_m_j = cdata.oMi[joint]
            p_f = cdata.oMf[frame].translation
            force, torque = self.f_ext[0:3, k], self.f_ext[3:6, k]
            f_loc = o_m_j.rotation.T @ force
            n_loc = o_m_j.rotation.T @ (torque + ca.cross(p_f - o_m_j.translation, force))
            fext[joint] = fext[joint] + cpin.Force(ca.vertcat(f_loc, n_loc))
        tau = cpin.rnea(cmodel, cdata, self.q, self.v, self.a, cpin.StdVec_Force(fext) if hasattr(
            cpin, "StdVec_Force") else fext)
        return ca.Function("rnea", [self.q, self.v, self.a, self.f_ext], [tau], ["q", "v", "a", "f_ext"],
                           ["tau"])


def pinocchio_casadi_available() -> bool:
    """Whether the optional ``pinocchio.casadi`` backend can be imported here."""
    try:
        import pinocchio.casadi  # noqa: F401
    except ImportError:
        return False
    return True


def symbolic_dynamics(model: pin.Model, wrench_frames: Sequence[str] = (),
                      backend: str = "liftpin", params=None) -> SymbolicDynamics:
    """The :class:`SymbolicDynamics` of ``model`` with the chosen ``backend`` (see :data:`BACKENDS`); ``params``
    (liftpin backend only) makes the model's numbers symbols (see :class:`~liftpin.dynamics.kinematics.ModelTree`)."""
    if backend == "liftpin":
        return SymbolicDynamics(model, wrench_frames, params)
    if params is not None:
        raise LiftpinError("subject parameters need the 'liftpin' dynamics backend")
    if backend == "pinocchio-casadi":
        return PinocchioCasadiDynamics(model, wrench_frames)
    raise UnknownNameError("dynamics backend", backend, BACKENDS)
