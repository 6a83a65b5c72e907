"""Self-collision: every pair of the arm's own link hulls that can meet, judged at every setpoint (coal, exact).

The pairs judged are the pairs of hulls on different bodies, less the adjacent ones (on bodies one joint joins)
and less the pairs an SRDF's `disable_collisions` names. Without an SRDF, the pairs seeded random poses show
always or never in contact are left out instead, as MoveIt's setup assistant derives them; that costs seconds,
so the derived pairs are cached on disk per arm.

Between two setpoints a hull moves at most its reach from each joint times that joint's step (as in
`clearance`), so a pair with clearance c stays clear until the two bounds together reach c.
"""
import hashlib
import json
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cobotplan.arm.least import refine_least
from cobotplan.errors import InputError

# the derivation: this many random poses, always in contact means in at least this share of them
DERIVE_POSES = 2000
DERIVE_SEED = 20261222
ALWAYS_SHARE = 0.95
# a sphere bound this much above the margin is taken as it is, without the exact distance
EXACT_WITHIN_M = 0.05
MAX_SRDF_BYTES = 8 * 2**20
# the least clearance reported is within this of the least over the setpoints
REPORT_TOLERANCE_M = 1e-4
ORIGIN_CHUNK_ROWS = 20_000   # rows of frames at once (a long move's frames are GBs)


@dataclass(frozen=True)
class SelfPairs:
    """The hull pairs judged, as indices into `hulls(arm)`, and where the ones left out came from."""

    pairs: tuple[tuple[int, int], ...]
    source: str               # "srdf <file>" or "derived from N random poses"
    disabled: int             # pairs of different, non-adjacent bodies left out
    margin_m: float = 0.0     # the distance two links keep

    @property
    def digest(self) -> str:
        return hashlib.sha256(repr((self.pairs, self.margin_m)).encode()).hexdigest()[:16]


@dataclass(frozen=True)
class SelfClearance:
    min_clearance_m: float    # smallest distance of two checked hulls, less the margin [m] (inf: no pair)
    link_a: str
    link_b: str
    setpoint: int
    violations: int           # setpoints with a pair within the margin
    first_violation: int = -1


def hulls(arm) -> tuple:
    """The base's hulls, then the moving links'."""
    return tuple(arm.base_links) + tuple(arm.links)


def _candidates(arm) -> list[tuple[int, int]]:
    """Pairs on bodies that move relative to each other and are not joined by one joint."""
    all_hulls = hulls(arm)
    return [(i, j) for i in range(len(all_hulls)) for j in range(i + 1, len(all_hulls))
            if abs(all_hulls[i].joint - all_hulls[j].joint) > 1]


def read_srdf(path: Path) -> set[frozenset[str]]:
    """The link pairs an SRDF's disable_collisions elements name."""
    try:
        if path.stat().st_size > MAX_SRDF_BYTES:
            raise InputError("robot.arm.srdf", str(path), f"larger than {MAX_SRDF_BYTES >> 20} MiB: not an SRDF")
        root = ET.fromstring(path.read_bytes())
    except OSError as exc:
        raise InputError("robot.arm.srdf", str(path), f"cannot be read ({exc.strerror or exc})") from None
    except ET.ParseError as exc:
        raise InputError("robot.arm.srdf", str(path), f"is not XML ({exc})") from None
    pairs = set()
    for element in root.iter("disable_collisions"):
        a, b = element.get("link1"), element.get("link2")
        if not a or not b:
            raise InputError("robot.arm.srdf", str(path), "a disable_collisions element lacks link1 or link2")
        pairs.add(frozenset((a, b)))
    return pairs


def self_pairs(arm, srdf: Path | None, margin_m: float = 0.0) -> SelfPairs:
    candidates = _candidates(arm)
    all_hulls = hulls(arm)
    if srdf is not None:
        disabled = read_srdf(srdf)
        kept = tuple((i, j) for i, j in candidates
                     if frozenset((all_hulls[i].body, all_hulls[j].body)) not in disabled)
        return SelfPairs(kept, f"srdf {srdf.name}", len(candidates) - len(kept), margin_m)
    kept = _derived(arm, candidates)
    return SelfPairs(kept, f"derived from {DERIVE_POSES} random poses", len(candidates) - len(kept), margin_m)


def _cache_file(arm, candidates) -> Path:
    from cobotplan._kernel_cache import user_cache_root

    root = user_cache_root() / "self-pairs"
    key = hashlib.sha256(repr((arm.urdf_sha256, arm.tool_frame, candidates, DERIVE_POSES, DERIVE_SEED,
                               ALWAYS_SHARE, arm.lower.tolist(), arm.upper.tolist())).encode()).hexdigest()[:20]
    return root / f"{key}.json"


def _derived(arm, candidates) -> tuple[tuple[int, int], ...]:
    """The candidates in contact in some but not nearly all of DERIVE_POSES seeded random poses (cached)."""
    path = _cache_file(arm, candidates)
    try:
        return tuple(tuple(p) for p in json.loads(path.read_text())["pairs"])
    except (OSError, ValueError, KeyError, TypeError):
        pass
    contacts = _contact_counts(arm, candidates, np.random.default_rng(DERIVE_SEED))
    kept = tuple(p for p, c in zip(candidates, contacts) if 0 < c < ALWAYS_SHARE * DERIVE_POSES)
    from cobotplan._kernel_cache import store

    store(path, json.dumps({"pairs": [list(p) for p in kept]}).encode())
    return kept


def _random_poses(arm, rng: np.random.Generator, count: int) -> np.ndarray:
    lo = np.where(arm.limited, arm.lower, -np.pi)
    hi = np.where(arm.limited, arm.upper, np.pi)
    return rng.uniform(lo, hi, size=(count, arm.dof))


def _contact_counts(arm, candidates, rng) -> np.ndarray:
    import coal

    shapes = _coal_hulls(arm)
    all_hulls = hulls(arm)
    request, result = coal.CollisionRequest(), coal.CollisionResult()
    counts = np.zeros(len(candidates), int)
    for q in _random_poses(arm, rng, DERIVE_POSES):
        poses = _hull_poses(arm, all_hulls, q)
        tfs = [coal.Transform3s(p[:3, :3], p[:3, 3]) for p in poses]
        for k, (i, j) in enumerate(candidates):
            result.clear()
            if coal.collide(shapes[i], tfs[i], shapes[j], tfs[j], request, result):
                counts[k] += 1
    return counts


_HULL_SHAPES: dict[tuple, list] = {}


def _coal_hulls(arm) -> list:
    key = (arm.urdf_sha256, arm.tool_frame, len(arm.base_links))
    if key not in _HULL_SHAPES:
        import coal
        import pinocchio  # noqa: F401 - registers the std::vector<Vec3> converter convexHull takes

        _HULL_SHAPES[key] = [coal.Convex.convexHull(list(h.vertices), False, "") for h in hulls(arm)]
    return _HULL_SHAPES[key]


def _hull_poses(arm, all_hulls, q: np.ndarray) -> list[np.ndarray]:
    from cobotplan.arm import _kinematics

    frames = _kinematics.joint_frames(np.ascontiguousarray(q, float), arm.placements, arm.axes, arm.tool)
    base = arm.base_pose
    return [(base if h.joint < 0 else frames[h.joint]) @ h.placement for h in all_hulls]


def _motion_bounds(arm, joints: np.ndarray) -> np.ndarray:
    """(setpoints, hulls): a bound on how far each hull has moved since the first setpoint [m]."""
    from cobotplan.arm.reach_bound import motion_bounds

    return np.hstack([np.zeros((len(joints), len(arm.base_links))), motion_bounds(arm, joints)])


def _joint_origins(arm, joints: np.ndarray) -> np.ndarray:
    """(rows, dof + 2, 3): every joint frame's origin and the tool's at every row, then the base pose's (index
    -1, as a hull fixed to the base has joint -1), a chunk of frames at a time."""
    out = np.empty((len(joints), arm.dof + 2, 3))
    out[:, -1] = arm.base_pose[:3, 3]
    for first in range(0, len(joints), ORIGIN_CHUNK_ROWS):
        rows = slice(first, first + ORIGIN_CHUNK_ROWS)
        out[rows, :-1] = arm.frames(joints[rows])[:, :, :3, 3]
    return out


def self_clearance(arm, joints: np.ndarray) -> SelfClearance:
    """The smallest distance between two judged hulls over every row of joints, less the margin."""
    import coal

    from cobotplan.arm import _kinematics

    pairs = arm.self_pairs.pairs if arm.self_pairs is not None else ()
    joints = np.ascontiguousarray(np.atleast_2d(joints), float)
    n = len(joints)
    if not pairs or n == 0:
        return SelfClearance(np.inf, "", "", -1, 0)
    margin = arm.self_pairs.margin_m
    all_hulls, shapes = hulls(arm), _coal_hulls(arm)
    motion = _motion_bounds(arm, joints)
    radius = np.array([h.radius for h in all_hulls])
    origins = _joint_origins(arm, joints)
    request, result = coal.DistanceRequest(), coal.DistanceResult()
    cache: dict[int, np.ndarray] = {}
    base = arm.base_pose

    def pose(h, a):
        """Hull h's pose at row a (its joint's frame there, or the base's, times its placement)."""
        if all_hulls[h].joint < 0:
            return base @ all_hulls[h].placement
        if a not in cache:
            if len(cache) > 4096:
                cache.clear()
            cache[a] = _kinematics.joint_frames(joints[a], arm.placements, arm.axes, arm.tool)
        return cache[a][all_hulls[h].joint] @ all_hulls[h].placement

    def exact(i, j, a):
        Pi, Pj = pose(i, a), pose(j, a)
        result.clear()
        return coal.distance(shapes[i], coal.Transform3s(Pi[:3, :3], Pi[:3, 3]),
                             shapes[j], coal.Transform3s(Pj[:3, :3], Pj[:3, 3]), request, result) - margin

    # per pair, a lower bound on its clearance at every row (exact where coal was called)
    lower: dict[tuple[int, int], np.ndarray] = {}
    judged: dict[tuple[int, int], np.ndarray] = {}
    rels: dict[tuple[int, int], np.ndarray] = {}
    violations: set[int] = set()
    best = (np.inf, -1, (-1, -1))   # the least coal found: its value, row and pair
    for i, j in pairs:
        # the spheres about each hull's joint origin hold the hulls: a bound at every row at once
        low = (np.linalg.norm(origins[:, all_hulls[i].joint] - origins[:, all_hulls[j].joint], axis=1)
               - radius[i] - radius[j] - margin)
        done = np.zeros(n, dtype=bool)
        rel = motion[:, i] + motion[:, j]
        near = np.flatnonzero(low <= EXACT_WITHIN_M)   # the rows coal judges, unless the motion bound clears them
        k = 0
        while k < len(near):
            a = int(near[k])
            c = low[a] = exact(i, j, a)
            done[a] = True
            best = min(best, (float(c), a, (i, j)))
            if c < 0:
                violations.add(a)
                k += 1
                continue
            until = int(np.searchsorted(rel, rel[a] + c, side="right"))   # rows a.. stay clear before it
            low[a + 1:until] = np.maximum(low[a + 1:until], c - (rel[a + 1:until] - rel[a]))
            k = max(k + 1, int(np.searchsorted(near, until)))
        lower[(i, j)], judged[(i, j)], rels[(i, j)] = low, done, rel
    # the figure reported is the least over the setpoints to within REPORT_TOLERANCE_M (arm.least); the
    # pairs with the lowest bounds go first
    for key in sorted(lower, key=lambda key: float(np.min(lower[key]))):
        c, a = refine_least(lower[key], judged[key], rels[key], lambda row, key=key: exact(*key, row), best[0],
                            REPORT_TOLERANCE_M)
        if a >= 0:
            best = (c, a, key)
    c, a, (i, j) = best
    return SelfClearance(float(c), all_hulls[i].name, all_hulls[j].name, int(a), len(violations),
                         min(violations) if violations else -1)
