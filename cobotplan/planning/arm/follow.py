"""The one way the arm takes a route: as timed, else slowed where a joint is too fast, else from another pose.

Every caller goes through `follow_route`: the optimiser's choice of route (planning.arm.choice), the
chain through a sequence and compare's baselines (planning.arm.chain), and `profile --arm` (which is
never slowed). A route on which a joint is too fast is slowed (planning.arm.retime); one on which a
link meets a shape's margin, as timed or once slowed, may be followed from another start pose of the
redundant joint, or through a pose along it (planning.arm.start_poses).
"""
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np

from cobotplan.model.cell import Move
from cobotplan.planning.arm.motion import follow_move
from cobotplan.planning.arm.retime import Slowed, Slowing, try_slowing, why_not_followed
from cobotplan.planning.arm.start_poses import from_other_poses, no_other_pose
from cobotplan.planning.results import Outcome, Verified
from cobotplan.profile.setpoints import Trajectory

if TYPE_CHECKING:
    from cobotplan.arm.follow import JointMotion


@dataclass(frozen=True)
class Followed:
    """A route as the arm takes it."""

    route: Verified                 # the route as given
    first: "JointMotion"            # the arm along it as timed, from where the caller started it
    slowing: Slowing | None         # what slowing it came to (None: followed as timed, or not slowed)
    taken: Slowed | None            # what the arm follows: the route as timed, slowed, or from another pose
    failure: str | None = None      # why the arm follows it on no timing from no pose (None: it does)

    @property
    def ok(self) -> bool:
        return self.taken is not None

    @property
    def link_blocked(self) -> bool:
        """A link meets a margin as timed or once slowed (the IK's pull then moves the links): another path may help."""
        last = self.slowing.last if self.slowing is not None else self.first
        return self.first.report.link_blocked or last.report.link_blocked

    @property
    def too_fast(self) -> bool:
        """A joint is too fast on the route as timed."""
        return self.first.report.too_fast

    @property
    def motion(self) -> "JointMotion":
        """The arm's motion along what it takes, else along the route as timed."""
        return self.taken.motion if self.taken is not None else self.first


Following = Callable[[Move, Trajectory], "JointMotion"]


def follow_route(move: Move, found: Verified, outcome: Outcome, bounds: np.ndarray, *, other_poses: int = 0,
                 slow: bool = True, following: Following = follow_move, start_stretch: float = 1.0) -> Followed:
    """found as the arm takes it: followed by `following` (default: from the start point's own pose),
    else slowed (unless slow is False) where a joint is too fast, else, where a link blocks it (or it
    may not be slowed), from up to other_poses other start poses or through a pose along it (0: none);
    start_stretch: found is already slowed by it."""
    first = following(move, found.trajectory)
    if first.report.ok:
        return Followed(found, first, None, Slowed(found, first, start_stretch))
    slowing = try_slowing(move, found, outcome, bounds, first, following, start_stretch) if slow else None
    if slowing is not None and slowing.slowed is not None:
        return Followed(found, first, slowing, slowing.slowed)
    failure = why_not_followed(first, slowing)
    followed = Followed(found, first, slowing, None, failure)
    # another pose helps where a link blocks; unslowed, it is all that can help
    if other_poses <= 0 or (slow and not followed.link_blocked):
        return followed
    other = from_other_poses(move, found, outcome, bounds, other_poses, slow=slow)
    if other is not None:
        return Followed(found, first, slowing, other)
    return Followed(found, first, slowing, None, failure + no_other_pose(move, found))
