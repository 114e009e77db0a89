"""An OpenSim model generated from the same ``pin.Model`` as the prediction (issue: same bodies, masses,
inertias, joints, coordinate names and ranges), with a CoordinateActuator on every coordinate.

Bodies are Pinocchio's joint bodies: URDF links welded by fixed joints are merged (as Pinocchio merges them), and a
chain of single-axis joints through massless links (a 3-axis hip, the 6-DOF pelvis) becomes one ``CustomJoint``
whose rotation axes are applied in the chain's order (body-fixed). Each body frame is the Pinocchio joint frame
with OpenSim axes (X forward, Y up, Z right, :mod:`liftpin.export.frames`); coordinate values are unchanged (same
names, same signs, radians or metres), so a liftpin trajectory drives the model directly.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np
import pinocchio as pin

from liftpin.exceptions import LiftpinError
from liftpin.export.frames import tensor, vec
from liftpin.skeletons.spec import Skeleton


@dataclass
class OsimJoint:
    name: str
    parent_body: str  # "ground" or a body name
    child_body: str
    offset_in_parent: np.ndarray  # OpenSim axes [m]
    coordinates: list[str]
    kinds: list[str]  # "revolute" / "prismatic" per coordinate
    axes: list[np.ndarray]  # OpenSim axes, per coordinate
    ranges: list[tuple[float, float]] = field(default_factory=list)
    offset_in_child: np.ndarray = field(default_factory=lambda: np.zeros(3))  # OpenSim axes [m]


@dataclass
class OsimBody:
    name: str
    mass: float
    com: np.ndarray
    inertia: np.ndarray  # 3x3 about the CoM, OpenSim axes


def _body_names(model: pin.Model, skeleton: Skeleton) -> dict[int, str]:
    """Joint index -> the URDF link it moves (the child link of the URDF joint of the same name)."""
    child = {j.name: j.child for j in skeleton.joints}
    return {i: child[model.names[i]] for i in range(1, model.njoints)}


def model_tree(model: pin.Model, skeleton: Skeleton) -> tuple[list[OsimBody], list[OsimJoint]]:
    """Group Pinocchio joints into OpenSim bodies and (possibly multi-axis) joints."""
    names = _body_names(model, skeleton)
    joints_by_name = {j.name: j for j in skeleton.joints}
    children: dict[int, list[int]] = {i: [] for i in range(model.njoints)}
    for i in range(1, model.njoints):
        children[int(model.parents[i])].append(i)
    bodies: list[OsimBody] = []
    osim_joints: list[OsimJoint] = []

    def massless_link(i: int) -> bool:
        return model.inertias[i].mass == 0.0 and len(children[i]) == 1 and np.allclose(
            model.jointPlacements[children[i][0]].translation, 0) and np.allclose(
            model.jointPlacements[children[i][0]].rotation, np.eye(3))

    def visit(i: int, parent_body: str) -> None:
        chain = [i]
        while massless_link(chain[-1]):
            chain.append(children[chain[-1]][0])
        if len(chain) > 6:
            raise LiftpinError(f"joint chain {[model.names[k] for k in chain]} has more than 6 axes")
        last = chain[-1]
        placement = model.jointPlacements[i]
        if not np.allclose(placement.rotation, np.eye(3)):
            raise LiftpinError(f"joint {model.names[i]}: rotated joint placements are not exported yet")
        coords, kinds, axes, ranges = [], [], [], []
        for k in chain:
            j = model.joints[k]
            short = j.shortname()
            unaligned = short in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned")
            if short.startswith(("JointModelR", "JointModelP")):
                kinds.append("revolute" if short.startswith("JointModelR") else "prismatic")
                axis = j.extract().axis if unaligned else np.eye(3)["XYZ".index(short[-1])]
            else:
                raise LiftpinError(f"joint {model.names[k]} of type {short} cannot be exported")
            coords.append(model.names[k])
            axes.append(vec(np.asarray(axis, float)))
            spec = joints_by_name[model.names[k]]
            ranges.append((spec.lower, spec.upper))
        body = names[last]
        inertia = model.inertias[last]
        bodies.append(OsimBody(body, float(inertia.mass), vec(inertia.lever), tensor(inertia.inertia)))
        osim_joints.append(OsimJoint(f"{parent_body}_{body}", parent_body, body, vec(placement.translation),
                                     coords, kinds, axes, ranges))
        for c in children[last]:
            visit(c, body)

    for root in children[0]:
        visit(root, "ground")
    if model.inertias[0].mass > 0:  # bodies welded to the world (the feet of sagittal5)
        y = model.inertias[0]
        welded = next(j.child for j in skeleton.joints if j.parent == skeleton.root and j.kind == "fixed")
        bodies.insert(0, OsimBody(welded, float(y.mass), vec(y.lever), tensor(y.inertia)))
        osim_joints.insert(0, OsimJoint(f"ground_{welded}", "ground", welded, np.zeros(3), [], [], [], []))
    return bodies, osim_joints


def reroot(bodies: list[OsimBody], joints: list[OsimJoint], root: str,
           location: np.ndarray) -> tuple[list[OsimBody], list[OsimJoint]]:
    """The same mechanism rooted at body ``root``, welded to the ground at ``location`` (OpenSim axes [m], axes
    aligned with the ground), with the ground's old joint (the floating or planar root) removed.

    Every joint on the path from ``root`` to the old root body is reversed: parent and child swap, the joint frame
    stays at the old child's origin, and each rotation axis is negated, so that the coordinate keeps its name,
    value and sign (the relative rotation parent-to-child becomes its inverse). The generalized force of each
    coordinate is then the same joint torque as in the original model. Needs single-coordinate revolute joints
    on the path (sagittal chains).
    """
    by_child = {j.child_body: j for j in joints}
    if root not in by_child:
        raise LiftpinError(f"no body {root!r} to root the model at (bodies: {sorted(by_child)})")
    path = []
    body = root
    while by_child[body].parent_body != "ground":
        path.append(by_child[body])
        body = by_child[body].parent_body
    old_root_joint = by_child[body]
    new_joints = []
    reversed_names = {j.name for j in path}
    for j in joints:
        if j is old_root_joint:
            continue
        if j.name not in reversed_names:
            new_joints.append(j)
            continue
        if any(k != "revolute" for k in j.kinds):
            raise LiftpinError(f"joint {j.name}: only revolute joints can be reversed")
        new_joints.append(OsimJoint(f"{j.child_body}_{j.parent_body}", j.child_body, j.parent_body, np.zeros(3),
                                    list(j.coordinates), list(j.kinds), [-a for a in j.axes], list(j.ranges),
                                    offset_in_child=np.asarray(j.offset_in_parent, float)))
    weld = OsimJoint(f"ground_{root}", "ground", root, np.asarray(location, float), [], [], [], [])
    return bodies, [weld] + new_joints


def _v(x: np.ndarray) -> str:
    return " ".join(f"{float(c):.12g}" for c in x)


def _spatial_transform(j: OsimJoint) -> str:
    rot = [(c, a) for c, k, a in zip(j.coordinates, j.kinds, j.axes, strict=True) if k == "revolute"]
    tra = [(c, a) for c, k, a in zip(j.coordinates, j.kinds, j.axes, strict=True) if k == "prismatic"]
    if len(rot) > 3 or len(tra) > 3:
        raise LiftpinError(f"joint {j.name}: more than 3 rotations or translations")
    out = []
    for prefix, items in (("rotation", rot), ("translation", tra)):
        used = [a / np.linalg.norm(a) for _, a in items]
        spare = _complete_basis(used)
        for n in range(3):
            if n < len(items):
                coord, axis = items[n]
                func = "<LinearFunction><coefficients>1 0</coefficients></LinearFunction>"
                coord_xml = f"<coordinates>{coord}</coordinates>"
            else:
                axis = spare[n - len(items)]
                func = "<Constant><value>0</value></Constant>"
                coord_xml = "<coordinates></coordinates>"
            out.append(f'<TransformAxis name="{prefix}{n + 1}">{coord_xml}<axis>{_v(axis)}</axis>{func}'
                       f"</TransformAxis>")
    return "<SpatialTransform>" + "".join(out) + "</SpatialTransform>"


def _complete_basis(used: list[np.ndarray]) -> list[np.ndarray]:
    """Unit axes that complete ``used`` to a basis (OpenSim needs three independent axes per group)."""
    basis = list(used)
    for e in np.eye(3):
        if len(basis) == 3:
            break
        trial = np.array(basis + [e])
        if np.linalg.matrix_rank(trial, tol=1e-9) == len(basis) + 1:
            basis.append(e)
    return basis[len(used):]


def osim_xml(model: pin.Model, skeleton: Skeleton, name: str, gravity: float = 9.81, root: str | None = None,
             root_location: np.ndarray | None = None) -> str:
    """The .osim text of ``model``; with ``root``, the model rooted at that body, welded to the ground at
    ``root_location`` (OpenSim axes [m]; see :func:`reroot`)."""
    bodies, joints = model_tree(model, skeleton)
    if root is not None:
        bodies, joints = reroot(bodies, joints, root, np.zeros(3) if root_location is None else root_location)
    parts = [
        '<?xml version="1.0" encoding="UTF-8" ?>',
        '<OpenSimDocument Version="40600">',
        f'<Model name="{escape(name)}">',
        "<credits>Generated by liftpin from the URDF skeleton of the same subject</credits>",
        f"<gravity>0 {-gravity:.12g} 0</gravity>",
        '<Ground name="ground" />',
        '<BodySet name="bodyset"><objects>',
    ]
    for b in bodies:
        i = b.inertia
        parts.append(
            f'<Body name="{b.name}"><mass>{b.mass:.12g}</mass><mass_center>{_v(b.com)}</mass_center>'
            f"<inertia>{_v([i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]])}</inertia></Body>"
        )
    parts.append("</objects></BodySet>")
    parts.append('<JointSet name="jointset"><objects>')
    for j in joints:
        parent_path = "/ground" if j.parent_body == "ground" else f"/bodyset/{j.parent_body}"
        frames = (
            f'<frames><PhysicalOffsetFrame name="{j.parent_body}_offset"><socket_parent>{parent_path}'
            f"</socket_parent><translation>{_v(j.offset_in_parent)}</translation><orientation>0 0 0</orientation>"
            f'</PhysicalOffsetFrame><PhysicalOffsetFrame name="{j.child_body}_offset"><socket_parent>'
            f"/bodyset/{j.child_body}</socket_parent><translation>{_v(j.offset_in_child)}</translation>"
            "<orientation>0 0 0</orientation></PhysicalOffsetFrame></frames>"
        )
        sockets = (f"<socket_parent_frame>{j.parent_body}_offset</socket_parent_frame>"
                   f"<socket_child_frame>{j.child_body}_offset</socket_child_frame>")
        if not j.coordinates:
            parts.append(f'<WeldJoint name="{j.name}">{sockets}{frames}</WeldJoint>')
            continue
        coords = "".join(
            f'<Coordinate name="{c}"><default_value>0</default_value><range>{lo:.12g} {hi:.12g}</range>'
            f"<clamped>false</clamped><locked>false</locked></Coordinate>"
            for c, (lo, hi) in zip(j.coordinates, j.ranges, strict=True)
        )
        parts.append(f'<CustomJoint name="{j.name}">{sockets}<coordinates>{coords}</coordinates>{frames}'
                     f"{_spatial_transform(j)}</CustomJoint>")
    parts.append("</objects></JointSet>")
    parts.append('<ForceSet name="forceset"><objects>')
    for j in joints:
        for c in j.coordinates:
            parts.append(
                f'<CoordinateActuator name="{c}_actuator"><coordinate>{c}</coordinate>'
                "<optimal_force>1</optimal_force><min_control>-inf</min_control><max_control>inf</max_control>"
                "</CoordinateActuator>"
            )
    parts.append("</objects></ForceSet>")
    parts += ["</Model>", "</OpenSimDocument>"]
    return "\n".join(parts) + "\n"


def write_osim(model: pin.Model, skeleton: Skeleton, path: Path, name: str, root: str | None = None,
               root_location: np.ndarray | None = None) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(osim_xml(model, skeleton, name, root=root, root_location=root_location))
    return path


def body_of_frame(model: pin.Model, skeleton: Skeleton, frame: str) -> str:
    """The OpenSim body that carries Pinocchio frame ``frame`` (the merged body of its parent joint)."""
    bodies, joints = model_tree(model, skeleton)
    joint = model.frames[model.getFrameId(frame)].parentJoint
    if joint == 0:
        return bodies[0].name
    names = {j.coordinates[-1]: j.child_body for j in joints if j.coordinates}
    return names[model.names[joint]]
