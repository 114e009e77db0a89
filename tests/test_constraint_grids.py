"""Each constraint block carries its own grid: the objective nodes hold every block, a constraint-only node added
by the between-node check holds only the blocks whose rows were exceeded there (issue 13, the cost of a 3D node
is mostly its strength rows), and the prediction it gives still holds every row between the nodes."""

from __future__ import annotations

import numpy as np
import pytest

from liftpin.problem.lift_problem import LiftProblem
from liftpin.solve import solution_from_vector
from liftpin.subject import reference_subject
from liftpin.task import task_from_dict
from tests.tasks import small_2d_lift, solved_small_2d_lift


@pytest.fixture(scope="module")
def problem() -> LiftProblem:
    return LiftProblem(task_from_dict(small_2d_lift("grids")), reference_subject())


def test_objective_nodes_hold_every_row_and_extra_nodes_their_blocks(problem) -> None:
    problem.set_constraint_times({})
    n_rows, n_obj = len(problem.node_names), len(problem.objective_s)
    assert problem.row_mask().shape == (n_rows, n_obj) and problem.row_mask().all()
    problem.add_constraint_times({0.3: {"box_clears_body"}})
    problem.add_constraint_times({0.3 + 1e-12: {"strength_upper"}, 0.7: {"box_clears_table"}})
    assert list(problem.extra) == [0.3, 0.7]  # a time within 1e-9 of a node joins it
    mask, s = problem.row_mask(), problem.node_s
    blocks = np.array([name.split("[")[0] for name in problem.node_names])
    at = {float(v): mask[:, k] for k, v in enumerate(s)}
    assert set(blocks[at[0.3]]) == {"box_clears_body", "strength_upper"}
    assert set(blocks[at[0.7]]) == {"box_clears_table"}
    assert all(at[float(v)].all() for v in problem.objective_s)
    built, names = problem.build()
    n_global = sum(not n.startswith(("node", "s=")) for n in names)
    bounded = np.isfinite(problem.node_lbg) | np.isfinite(problem.node_ubg)  # a free row can bind nothing
    assert built.ng == len(names) and built.ng - n_global == (mask & bounded).sum() < mask.size  # the held rows
    assert sum(n.startswith("s=0.30000:") for n in names) == at[0.3].sum()
    assert all(n.split(":", 1)[1].split("[")[0] == "box_clears_table" for n in names if n.startswith("s=0.70000:"))
    problem.set_constraint_times({})


def test_prediction_on_per_block_grids_holds_every_row_between_nodes() -> None:
    """The coarse 2D reference lift: the check adds nodes for some blocks only, the result is trusted on the
    full check grid, and reading its decision vector back (every row re-checked at every node it held and on the
    check grid) trusts it too."""
    task, sol = solved_small_2d_lift()
    assert sol.success, sol.summary()
    by_block = sol.check_grid["constraint_only_nodes_by_block"]
    assert by_block and sol.check_grid["refinements"] >= 1
    n_blocks = len({name.split("[")[0] for name in LiftProblem(task, reference_subject()).node_names})
    assert len(by_block) < n_blocks  # some block never needed a node between the objective nodes
    assert sol.check_grid["max_excess"] <= max(sol.check_grid["tolerances"].values())
    back = solution_from_vector(task, reference_subject(), sol.x)
    assert back.success, back.summary()


def test_node_margins_tighten_the_nodes_and_the_check_measures_against_the_bound() -> None:
    """The toe and table rows are held inside their bounds at the nodes by a margin (toe: 1e-6 of body weight x
    1 m; table: 1 mm, fading as ((1 - s)/0.1)^4 over the last 10 % of the lift and free at s = 1), and the
    between-node check measures them against the bounds without it; every other row is untouched."""
    from liftpin.problem.constraints.collision import TABLE_MARGIN_FADE, TABLE_MARGIN_M, table_margin
    from liftpin.problem.constraints.contact import TOE_MARGIN

    prob = LiftProblem(task_from_dict(small_2d_lift("margins")), reference_subject())
    s = np.array([0.0, 0.5, 0.9, 0.95, 0.99, 1.0])
    held, _ = prob.bounds_at(s)
    hard, _ = prob.bounds_at(s, margins=False)
    diff = np.zeros_like(held)
    finite = np.isfinite(held)
    diff[finite] = held[finite] - hard[finite]
    toe, table = prob.block_rows("toe_strength"), prob.block_rows("box_clears_table")
    np.testing.assert_allclose(diff[toe], TOE_MARGIN, rtol=0, atol=1e-15)
    expected = TABLE_MARGIN_M * np.minimum(1.0, (1.0 - s) / TABLE_MARGIN_FADE) ** 4
    np.testing.assert_allclose(diff[table][0, :-1], expected[:-1], rtol=1e-12, atol=0)
    assert np.isneginf(held[table][0, -1]) and np.isneginf(hard[table][0, -1])  # the box rests on the table
    np.testing.assert_allclose(table_margin(s), expected, rtol=1e-12, atol=1e-18)
    others = np.setdiff1d(np.arange(len(prob.node_names)), np.concatenate([toe, table]))
    assert np.all(diff[others] == 0.0)
    # the fade is faster than the static end's cubic approach to rest: margin / (1 - s)^3 -> 0 as s -> 1
    near = 1.0 - np.logspace(-6, -1.5, 5)  # s falling away from the end
    assert np.all(np.diff(table_margin(near) / (1.0 - near) ** 3) > 0)
    # the check: a row exactly at its bound between nodes is not a violation, one 1 µm beyond it is
    g = np.zeros((len(prob.node_names), len(s)))
    g[toe], g[table] = hard[toe], np.where(np.isfinite(hard[table]), hard[table], 0.0)
    assert np.all(prob.margin_of(g, s)[toe] <= 0.0) and np.all(prob.margin_of(g, s)[table] <= 0.0)
    g[toe] -= 1e-6
    assert np.all(prob.margin_of(g, s)[toe] > prob.row_check_tol[toe][:, None])
