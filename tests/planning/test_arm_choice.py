"""When the joints cost a move enough time that the pace search (planning.arm.pace) is worth running."""
from types import SimpleNamespace

from cobotplan.planning.arm.choice import ArmChoice, joints_cost_time
from cobotplan.planning.arm.pace import PACE_REPAIR_ABOVE
from cobotplan.planning.results import Outcome, Verified


def _route(duration_s: float) -> Verified:
    return Verified(SimpleNamespace(duration=duration_s), None, None, None)


TOO_FAST = (_route(10.0), _route(10.4))   # fastest first


def test_a_route_slowed_beyond_the_threshold_is_worth_the_search_and_one_within_it_is_not():
    slowed = ArmChoice(_route(10.0 * 1.2), Outcome.VERIFIED, 8, stretch=1.2, too_fast=TOO_FAST)
    assert joints_cost_time(slowed)
    barely = ArmChoice(_route(10.0 * 1.03), Outcome.VERIFIED, 8, stretch=1.03, too_fast=TOO_FAST)
    assert not joints_cost_time(barely)


def test_a_slower_route_the_arm_follows_as_timed_counts_against_the_fastest_route_a_joint_was_too_fast_on():
    # the roadmap's route won unslowed, 6 % slower than the search's, on which a joint was too fast
    roadmap = ArmChoice(_route(10.0 * 1.06), Outcome.FALLBACK_ROADMAP, 8, stretch=1.0, too_fast=TOO_FAST)
    assert joints_cost_time(roadmap)
    close = ArmChoice(_route(10.0 * (PACE_REPAIR_ABOVE - 0.01)), Outcome.FALLBACK_ROADMAP, 8, too_fast=TOO_FAST)
    assert not joints_cost_time(close)


def test_no_route_served_is_worth_the_search_only_where_a_joint_was_too_fast():
    assert joints_cost_time(ArmChoice(None, Outcome.ARM_INFEASIBLE, 0, too_fast=TOO_FAST))
    assert not joints_cost_time(ArmChoice(None, Outcome.ARM_INFEASIBLE, 0))
    assert not joints_cost_time(ArmChoice(_route(30.0), Outcome.VERIFIED, 8))   # no joint too fast anywhere
