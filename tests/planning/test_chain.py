"""The moves of a sequence chained in joint space: each followed from where the move before left the arm."""
from dataclasses import replace

import numpy as np
import pytest

from cobotplan.arm.checks import check_joints
from cobotplan.config.cell_schema import CellConfig
from cobotplan.model.cell import build_cell
from cobotplan.optimize.abc import ABCSettings
from cobotplan.planning.arm.chain import chain_sequences, follow_routes
from cobotplan.planning.plan import PlanSettings, plan_move
from cobotplan.planning.arm.motion import follow_move
from cobotplan.planning.results import Candidate, Outcome, Verified
from cobotplan.planning.stages import verify_move
from tests.arm.common import ARM_MINI, elbow_lamp_cell

SETTINGS = PlanSettings(control_points=(8,), order=4, check_points=50, iterations=20, abc=ABCSettings(food_sources=8),
                        restarts=1, nelder_mead_evaluations=20)


@pytest.fixture(scope="module")
def planned():
    cell = build_cell(CellConfig.model_validate(ARM_MINI))
    plans = [plan_move(m, cell.bounds, SETTINGS, s) for m, s in zip(cell.moves, np.random.SeedSequence(4).spawn(2))]
    assert all(p.feasible for p in plans)
    return cell, plans


def _with_joints(plan, joints):
    """plan with the arm's joints replaced (its report kept)."""
    return replace(plan, arm=replace(plan.arm, joints=joints))


def _other_pose_at_the_end(cell, plan):
    """plan, ending in another pose at the same point: the elbow turned through the null space."""
    arm = cell.arm
    q = plan.arm.joints[-1].copy()
    for _ in range(200):   # walk the null space, keeping the tool where it is
        q, _ = arm.solve(plan.trajectory.xyz[-1], q0=q + np.array([0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.0]))
    assert np.abs(q - plan.arm.joints[-1]).max() > 0.1   # more than two setpoints' steps
    return _with_joints(plan, np.vstack([plan.arm.joints[:-1], q])), q


def test_the_next_move_starts_where_the_move_before_left_the_arm(planned):
    cell, plans = planned
    moved, q_end = _other_pose_at_the_end(cell, plans[0])
    chained = chain_sequences(cell.moves, [moved, plans[1]], cell.bounds)
    assert chained[0] is moved   # the first move of a sequence keeps its own
    second = chained[1]
    assert np.abs(second.arm.joints[0] - q_end).max() < 0.01
    assert np.abs(plans[1].arm.joints[0] - q_end).max() > 0.1   # its own start pose was elsewhere
    move = cell.moves[1]
    report = check_joints(cell.arm, second.trajectory.t, second.arm.joints, second.trajectory.xyz, move.keepouts.shapes)
    assert report.ok and second.arm.report.ok


def test_where_the_arm_cannot_go_on_from_the_previous_end_the_move_before_is_followed_backward(planned):
    cell, plans = planned
    wrong = plans[0].arm.joints.copy()
    wrong[-1] = cell.arm.home + 1.0   # a pose nowhere near the point: every row after it misses the setpoints
    broken = _with_joints(plans[0], wrong)
    chained = chain_sequences(cell.moves, [broken, plans[1]], cell.bounds)
    assert chained[1] is plans[1]   # it keeps its own start pose ...
    first = chained[0]              # ... and the move before now ends in it
    assert np.abs(first.arm.joints[-1] - plans[1].arm.joints[0]).max() < 1e-3
    report = check_joints(cell.arm, first.trajectory.t, first.arm.joints, first.trajectory.xyz,
                          cell.moves[0].keepouts.shapes)
    assert report.ok and first.arm.report.ok


def test_where_the_arm_can_go_neither_way_each_move_keeps_its_own_pose(planned):
    cell, plans = planned
    wrong = plans[0].arm.joints.copy()
    wrong[-1] = cell.arm.home + 1.0
    broken = _with_joints(plans[0], wrong)
    nowhere = plans[1].arm.joints.copy()
    nowhere[0] = cell.arm.home - 1.0   # neither way can the arm start there: the tool misses the point
    second = _with_joints(plans[1], nowhere)
    chained = chain_sequences(cell.moves, [broken, second], cell.bounds)
    assert chained[0] is broken and chained[1] is second


def test_a_move_that_does_not_start_where_the_last_one_ended_is_not_chained(planned):
    cell, plans = planned
    assert chain_sequences(cell.moves, [plans[1]], cell.bounds)[0] is plans[1]
    shifted = replace(plans[0].best, trajectory=replace(plans[0].trajectory, xyz=plans[0].trajectory.xyz + 0.01))
    elsewhere = replace(_with_joints(plans[0], plans[0].arm.joints[::-1].copy()), best=shifted)
    assert chain_sequences(cell.moves, [elsewhere, plans[1]], cell.bounds)[1] is plans[1]


def test_where_home_s_pull_swings_the_elbow_into_a_shape_the_arm_keeps_the_pose_it_arrived_in(planned):
    cell, plans = planned
    second = plans[1]
    # the move before leaves the arm at Q in a pose far from home's: joint_3 turned well round
    q_end, residual = cell.arm.solve(second.trajectory.xyz[0], q0=cell.arm.home + [0.0, 0.0, 1.5, 0.0, 0.0, 0.0, 0.0])
    assert residual < 1e-8 and np.abs(second.arm.joints[0] - q_end).max() > 0.1   # not S2-3's own start pose
    moved = _with_joints(plans[0], np.vstack([plans[0].arm.joints[:-1], q_end]))
    move = cell.moves[1]
    pulled_home = follow_move(move, second.trajectory, q_start=q_end)
    kept = follow_move(move, second.trajectory, q_start=q_end, rest=q_end)
    assert pulled_home.report.ok and kept.report.ok
    # a lamp where home's pull swings the elbow, as far as it gets from anywhere the kept pose has it
    home_elbows = cell.arm.frames(pulled_home.joints[::50])[:, 3, :3, 3]
    kept_elbows = cell.arm.frames(kept.joints[::10])[:, 3, :3, 3]
    apart = np.linalg.norm(home_elbows[:, None, :] - kept_elbows[None, :, :], axis=2).min(axis=1)
    elbow = home_elbows[int(np.argmax(apart))]
    assert apart.max() > 0.15
    lamp = {"shape": "sphere", "name": "lamp", "center": elbow.tolist(), "radius": 0.03, "margin": 0.02}
    lit = build_cell(CellConfig.model_validate({**ARM_MINI, "obstacles": ARM_MINI["obstacles"] + [lamp]}))
    assert not follow_move(lit.moves[1], second.trajectory, q_start=q_end).report.ok
    chained = chain_sequences(lit.moves, [moved, second], cell.bounds)
    assert np.abs(chained[1].arm.joints[0] - q_end).max() < 1e-3
    report = check_joints(cell.arm, chained[1].trajectory.t, chained[1].arm.joints, chained[1].trajectory.xyz,
                          lit.moves[1].keepouts.shapes)
    assert report.ok and chained[1].arm.report.ok


def test_a_baseline_the_elbow_blocks_from_its_start_pose_is_followed_from_another():
    """compare's baselines get the optimum's chances: the manual line of the elbow-lamp cell, which the arm
    follows on no timing from its start pose, is followed from another, and the next move chained from it."""
    from cobotplan.arm.poses import pose_jump, start_pose
    from cobotplan.baselines.manual import manual_trajectory

    cell = elbow_lamp_cell()
    routes = {}
    for move in cell.moves:
        traj = manual_trajectory(move.route, move.limits)
        routes[move.name] = Candidate(Outcome.FALLBACK_MANUAL, Verified(traj, move.route, verify_move(move, traj)))
    first = cell.moves[0]
    assert not follow_move(first, routes[first.name].found.trajectory).report.ok
    arms = follow_routes(cell.moves, routes, cell.bounds)
    assert all(p.feasible and p.arm.report.ok for p in arms.values()), [p.failure for p in arms.values()]
    own = start_pose(first.arm, first.start, first.keepouts.shapes).joints
    assert pose_jump(first.arm, own, arms[first.name].arm.joints[0]).rad > 0.1
    joined = pose_jump(first.arm, arms[first.name].arm.joints[-1], arms[cell.moves[1].name].arm.joints[0])
    assert joined.rad <= first.arm.max_joint_step_rad


def _slowed(plan, k):
    """plan as if the arm needed it slowed by k (its setpoints' times stretched)."""
    return replace(plan, best=replace(plan.best, trajectory=replace(plan.trajectory, t=plan.trajectory.t * k)),
                   arm=replace(plan.arm, stretch=k))


@pytest.mark.parametrize("forward_k, before_k, backward_wins", [(1.5, 1.2, True), (1.1, 1.5, False)])
def test_a_chain_forward_slower_than_the_move_s_own_pose_gives_way_to_a_faster_backward_chain(
        planned, monkeypatch, forward_k, before_k, backward_wins):
    """Chained from where the move before left the arm, the move needs forward_k; the move before, followed
    backward to end in the move's own start pose, needs before_k: the faster sequence is kept."""
    from cobotplan.planning.arm import chain

    cell, plans = planned
    forward, backward = _slowed(plans[1], forward_k), _slowed(plans[0], before_k)
    monkeypatch.setattr(chain, "_either_pull", lambda *args, **kwargs: forward)
    monkeypatch.setattr(chain, "_backward", lambda by_name, out, earlier, q_end, bounds: {earlier[-1]: backward})
    chained = chain_sequences(cell.moves, list(plans), cell.bounds)
    assert (before_k * plans[0].time_s + plans[1].time_s < plans[0].time_s + forward_k * plans[1].time_s) \
        is backward_wins   # the premise of each case
    assert (chained[0] is backward and chained[1] is plans[1]) is backward_wins
    assert (chained[0] is plans[0] and chained[1] is forward) is not backward_wins


def test_a_chain_forward_no_slower_than_the_move_s_own_pose_is_kept_without_a_backward_try(planned, monkeypatch):
    from cobotplan.planning.arm import chain

    cell, plans = planned
    monkeypatch.setattr(chain, "_either_pull", lambda *args, **kwargs: plans[1])

    def no_backward(*args):
        raise AssertionError("the backward chain was tried")

    monkeypatch.setattr(chain, "_backward", no_backward)
    chained = chain_sequences(cell.moves, list(plans), cell.bounds)
    assert chained[0] is plans[0] and chained[1] is plans[1]
