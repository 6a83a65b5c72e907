"""A route whose tool path is clear but where a link hits a shape is pushed clear by a search that sees
the links, and only a route the arm follows is reported."""
from dataclasses import replace

import numpy as np

from cobotplan.arm.sweep import ArmSweep
from cobotplan.config.cell_schema import CellConfig
from cobotplan.model.cell import build_cell
from cobotplan.optimize.abc import ABCSettings
from cobotplan.planning.arm.repair import ArmAwareProblem
from cobotplan.planning.arm.motion import follow_move
from cobotplan.planning.plan import PlanSettings, plan_move
from cobotplan.planning.results import Outcome
from cobotplan.planning.problem import MoveProblem
from cobotplan.planning.stages import verify_move
from tests.arm.common import ARM_MINI, elbow_lamp_cell, gen3

SETTINGS = PlanSettings(control_points=(8,), order=4, check_points=50, iterations=30, abc=ABCSettings(food_sources=8),
                        restarts=1, nelder_mead_evaluations=30, arm_repair_evaluations=3000)


def test_the_arm_aware_problem_counts_a_link_in_a_margin_and_passes_a_clear_path():
    cell = elbow_lamp_cell()
    move = cell.moves[0]
    base = MoveProblem(move, 8, 4, cell.bounds, 50)
    straight = base.straight_seed()
    tool = base.evaluate(straight[None])
    assert tool.violations[0] == 0.0 and np.isfinite(tool.times[0])   # the tool alone would take the line
    aware = ArmAwareProblem(base, ArmSweep(move.arm, move.keepouts.shapes, move.limits.v_max))
    e = aware.evaluate(straight[None])
    assert e.violations[0] > 0.0 and np.isinf(e.times[0])
    clear = build_cell(CellConfig.model_validate(ARM_MINI)).moves[0]
    plain = MoveProblem(clear, 8, 4, cell.bounds, 50)
    e = ArmAwareProblem(plain, ArmSweep(clear.arm, clear.keepouts.shapes, clear.limits.v_max)).evaluate(straight[None])
    assert e.violations[0] == 0.0 and e.times[0] == plain.evaluate(straight[None]).times[0]


def test_a_move_whose_links_hit_a_lamp_gets_a_route_the_arm_follows_and_none_without_the_repair():
    cell = elbow_lamp_cell()
    move = cell.moves[0]
    repair_only = replace(SETTINGS, other_start_poses=0)   # from another pose the line itself would do
    plan = plan_move(move, cell.bounds, repair_only, np.random.SeedSequence(3))
    assert plan.feasible and plan.outcome is Outcome.ARM_REPAIRED, plan.outcome_text
    assert plan.arm.report.ok and plan.failure is None
    assert verify_move(move, plan.trajectory).ok
    assert follow_move(move, plan.trajectory).report.ok   # followed again, independently of the plan
    assert plan.search.level == len(plan.best.control_points)
    without = plan_move(move, cell.bounds, replace(repair_only, arm_repair_evaluations=0), np.random.SeedSequence(3))
    assert not without.feasible and without.outcome is Outcome.ARM_INFEASIBLE and "lamp" in without.failure
    assert plan.search.evaluations > without.search.evaluations   # the repair's evaluations are counted


def test_without_the_repair_the_arm_takes_a_route_from_another_start_pose_where_the_elbow_passes_clear():
    """The lamp sits where the elbow passes from the start pose: from another pose of the seventh joint,
    the arm follows a route the tool takes as it is, and the plan's joints start in that pose."""
    from cobotplan.arm.poses import other_start_poses, pose_jump, start_pose

    cell = elbow_lamp_cell()
    move = cell.moves[0]
    plan = plan_move(move, cell.bounds, replace(SETTINGS, arm_repair_evaluations=0), np.random.SeedSequence(3))
    assert plan.feasible and plan.arm.report.ok, plan.outcome_text
    assert verify_move(move, plan.trajectory).ok
    assert not follow_move(move, plan.trajectory).report.ok   # from the start pose, the elbow meets the lamp
    own = start_pose(move.arm, move.start, move.keepouts.shapes).joints
    assert pose_jump(move.arm, own, plan.arm.joints[0]).rad > 0.1
    others = other_start_poses(move.arm, move.start, move.keepouts.shapes)
    pose = next(p.joints for p in others if np.max(np.abs(p.joints - plan.arm.joints[0])) < move.arm.max_joint_step_rad)
    again = follow_move(move, plan.trajectory, q_start=pose, rest=pose)
    assert again.report.ok and np.max(np.abs(again.joints - plan.arm.joints)) < 1e-9   # followed again, the same


def test_a_move_whose_start_pose_from_home_has_the_elbow_in_a_lamp_starts_in_another_pose():
    arm = gen3()
    start = np.asarray(ARM_MINI["points"]["P"], float)
    home_pose = arm.solve(start)[0]
    elbow = arm.frames(home_pose[None, :])[0, 3, :3, 3]
    lamp = {"shape": "sphere", "name": "lamp", "center": elbow.tolist(), "radius": 0.03, "margin": 0.02}
    cell = build_cell(CellConfig.model_validate({**ARM_MINI, "obstacles": ARM_MINI["obstacles"] + [lamp]}))
    move = cell.moves[0]
    # start_pose's own choice (other_start_poses has its test above)
    plan = plan_move(move, cell.bounds, replace(SETTINGS, other_start_poses=0), np.random.SeedSequence(3))
    assert plan.feasible and plan.arm.report.ok, plan.failure
    assert np.abs(plan.arm.joints[0] - home_pose).max() > 0.1   # not home's pose, which the lamp blocks
    assert follow_move(move, plan.trajectory).report.ok
