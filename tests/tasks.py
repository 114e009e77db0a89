"""Small tasks shared by several test modules."""

from __future__ import annotations

import copy
import functools

import numpy as np


def small_3d_lift(name: str) -> dict:
    """A coarse 3D minimum-effort lift (12 nodes, 8 control points, 150 N, T = 1.5 s, node-only) for tests of
    kinetics, export and mappings. With the toe rows (tests/test_toes.py) and the box-capsule clearance
    (tests/test_clearance.py) IPOPT reports this coarse fixed-time lift infeasible from its initial guess, so it
    keeps the point clearance of Ayoub (1998) and no toe rows; the reference pipelines use both. With 7 control
    points (one free point per joint between the static ends) and the mirror symmetry, IPOPT reported it
    infeasible after 783 iterations (box end 0.13 mm off); with 8 it converges in 73."""
    return copy.deepcopy({
        "study": {"name": name, "model": "full40"},
        "start": {"box_x_m": 0.43, "box_bottom_z_m": 0.0254},
        "end": {"box_x_m": 0.64, "box_bottom_z_m": 1.0},
        "table": {"edge_x_m": 0.625, "height_m": 1.0},
        "objective": {"kind": "min_effort"},
        "motion": {"box_weight_N": 150.0, "lift_time_s": 1.5},
        "solver": {"n_nodes": 12, "n_control_points": 8, "progress": False, "refine": False},
        "constraints": {"disabled": ["toe_strength"]},
        "collision": {"body": "points"},
    })


def small_2d_lift(name: str, **sections: dict) -> dict:
    """The 2D reference lift (Subject #8's maximum-weight task of pipelines/subject8_2d.toml) with Eq. 9 alone (no
    end discomfort) on a coarse grid: 8 control points on 16 nodes, checked between the nodes as the reference is.
    ``sections`` replace whole sections (e.g. ``end=..., table=...``)."""
    task = {
        "study": {"name": name, "model": "sagittal10"},
        "objective": {"kind": "max_weight", "w_effort": 0.15, "w_weight": 0.85},
        "motion": {"lift_time_bounds_s": [0.5, 3.0], "weight_bounds_N": [0.0, 1500.0]},
        "box": {"depth_m": 0.35, "width_m": 0.65, "height_m": 0.15, "grip_above_bottom_m": 0.02},
        "start": {"box_x_m": 0.43, "box_bottom_z_m": 0.0254},
        "end": {"box_x_m": 0.64, "box_bottom_z_m": 1.0},
        "table": {"edge_x_m": 0.625, "height_m": 1.0},
        "solver": {"n_control_points": 8, "n_nodes": 16, "progress": False},
    }
    task.update(sections)
    return copy.deepcopy(task)


@functools.cache
def solved_small_2d_lift():
    """(task, solution) of ``small_2d_lift("small_2d")``, solved once per test process (each pytest-xdist worker)
    and shared by the modules that check that one prediction (toes, clearance, constraint grids): about 15 s each
    here. Its decision vector, node times and (when trusted) output-grid trajectories are read-only, so a test
    that changes them in place fails there instead of changing what the other modules check."""
    from liftpin.solve import predict
    from liftpin.task import task_from_dict

    task = task_from_dict(small_2d_lift("small_2d"))
    sol = predict(task)
    sol.x_final.setflags(write=False)
    sol.node_s.setflags(write=False)
    if sol.success:
        for values in sol.trajectories.values():
            if isinstance(values, np.ndarray):
                values.setflags(write=False)
    return task, sol
