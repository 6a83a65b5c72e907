"""Collision-free routes for a blocked move: a seeded probabilistic roadmap, its shortest paths that go
different ways round the obstacles, shortcuts, and an elastic band that pulls each tight.

Our own roadmap rather than OMPL here: it runs inside the worker with the move's own Generator (OMPL
seeds one global RNG per process, which is why the RRT* baseline needs fresh processes), reuses the
compiled signed distances, and needs no optional dependency. The route keeps an extra clearance
(`inflation_m`) so that the smooth spline fitted to its corners still clears the obstacles.
"""
from dataclasses import dataclass

import numpy as np

from cobotplan.geometry.shapes import KeepOuts


@dataclass(frozen=True)
class RoadmapSettings:
    samples: int = 600          # free configurations drawn in the bounds
    neighbours: int = 14        # edges tried from each node to its nearest others
    step_m: float = 2.5e-3      # samples along an edge (the test between them is exact, see _segment_clear)
    inflation_m: float = 0.01   # extra clearance of the route over the margins [m]
    attempts: int = 3           # roadmaps drawn (twice the samples each time) before giving up
    routes: int = 3             # distinct routes kept: the shortest taut one need not be the first found
    detours: int = 5            # searches for another route, each with the edges near earlier ones dearer
    detour_penalty: float = 2.0  # an edge's length grows by this factor for each earlier route near it
    same_route_m: float = 0.03  # two taut routes closer than this everywhere take the same way round


@dataclass(frozen=True)
class Route:
    points: np.ndarray          # (k, 3) polyline from start to end, clear by the margins plus the inflation
    length_m: float
    taut: np.ndarray            # the same way round pulled tight (clear by the margins only): near the shortest
    taut_length_m: float
    snug: np.ndarray            # pulled tight, kept the inflation off the obstacles: where a search starts


def _segment_clear(keepouts: KeepOuts, a: np.ndarray, b: np.ndarray, step: float, extra: float) -> np.ndarray:
    """For each segment a[i] -> b[i], whether all of it is clear by the margins plus extra: samples h apart
    with clearances c0, c1 bound the clearance between them below by (c0 + c1 - h) / 2 (signed distances
    are 1-Lipschitz), so the test is exact, not a sampling guess."""
    lengths = np.linalg.norm(b - a, axis=1)
    counts = np.maximum(np.ceil(lengths / step).astype(int), 1) + 1
    owner = np.repeat(np.arange(a.shape[0]), counts)
    frac = np.concatenate([np.linspace(0.0, 1.0, c) for c in counts])
    pts = a[owner] + frac[:, None] * (b - a)[owner]
    c = keepouts.clearance(pts)
    h = (lengths / (counts - 1))[owner[1:]]
    same = owner[1:] == owner[:-1]
    bad_pair = same & ((c[1:] + c[:-1] - h) < 2.0 * extra)
    bad = (c < extra).astype(float)
    bad[1:] += bad_pair
    return np.bincount(owner, weights=bad, minlength=a.shape[0]) == 0


def segment_clear(keepouts: KeepOuts, a, b, step_m: float = 2.5e-3, extra_m: float = 0.0) -> bool:
    return bool(_segment_clear(keepouts, np.atleast_2d(a), np.atleast_2d(b), step_m, extra_m)[0])


def _shortcut(points: np.ndarray, keepouts: KeepOuts, settings: RoadmapSettings) -> np.ndarray:
    """Greedy: from each kept point, jump to the furthest later point in straight sight."""
    kept, i = [0], 0
    last = points.shape[0] - 1
    while i < last:
        later = np.arange(last, i, -1)
        sight = _segment_clear(keepouts, np.repeat(points[i : i + 1], later.size, axis=0), points[later],
                               settings.step_m, settings.inflation_m)
        i = int(later[np.argmax(sight)]) if sight.any() else i + 1
        kept.append(i)
    return points[kept]


TAUT_ROUNDS, TAUT_BISECTIONS = 40, 12


TAUT_SUBDIVISIONS = 3  # pulls, each on the last one's route with a midpoint added to every segment


def _taut(points: np.ndarray, keepouts: KeepOuts, settings: RoadmapSettings) -> np.ndarray:
    """The route pulled tight: pull, then give every segment a midpoint (a new corner free to slide along
    an obstacle) and pull again."""
    pts = _pull(points, keepouts, settings)
    for _ in range(TAUT_SUBDIVISIONS - 1):
        mids = 0.5 * (pts[:-1] + pts[1:])
        finer = np.empty((2 * pts.shape[0] - 1, 3))
        finer[0::2], finer[1::2] = pts, mids
        pts = _pull(finer, keepouts, settings)
    return pts


def _pull(points: np.ndarray, keepouts: KeepOuts, settings: RoadmapSettings) -> np.ndarray:
    """String pulling: each inner corner moves toward the chord of its neighbours as far as both of its
    segments stay clear (by the margins only), round after round; corners that fall in line are dropped."""
    pts = points.copy()
    for _ in range(TAUT_ROUNDS):
        moved = 0.0
        for i in range(1, pts.shape[0] - 1):
            a, b, p = pts[i - 1], pts[i + 1], pts[i]
            ab = b - a
            t = np.clip(np.dot(p - a, ab) / max(np.dot(ab, ab), 1e-300), 0.0, 1.0)
            target = a + t * ab
            lo, hi = 0.0, 1.0
            for _ in range(TAUT_BISECTIONS):
                mid = 0.5 * (lo + hi)
                q = p + mid * (target - p)
                if _segment_clear(keepouts, np.vstack([a, q]), np.vstack([q, b]), settings.step_m, 0.0).all():
                    lo = mid
                else:
                    hi = mid
            q = p + lo * (target - p)
            moved = max(moved, float(np.linalg.norm(q - p)))
            pts[i] = q
        if moved < 1e-5:
            break
    return _shortcut(pts, keepouts, RoadmapSettings(step_m=settings.step_m, inflation_m=0.0))


BAND_SPACING_M = 0.015      # the band's finest points are about this far apart
BAND_COARSEST, BAND_ROUNDS, BAND_PROJECTIONS = 12, 300, 4  # points of its first level, rounds per level
BAND_SAMPLE_M = 5e-3        # each segment's clearance is taken at samples this far apart
BAND_STEP_M = 5e-3          # no point moves further in a round: no segment jumps an obstacle
BAND_CHECK_EVERY, BAND_SETTLED_M = 10, 1e-5  # a level ends when so many rounds shorten it less than this [m]
BAND_PULL = 0.8             # of the way to the neighbours' midpoint, a round (1: Jacobi, slow on the finest wiggles)
TAUT_CLEARANCE_M = 3e-3     # the taut band's clearance: its chords sag less than this round the obstacles
TAUT_CHECK_STEP_M = 1e-3    # ... and the exact test of its segments needs half this clearance
_GRADIENT_H = 1e-6         # central differences of the signed distance [m]
_GRADIENT_STEP = np.eye(3) * _GRADIENT_H


def _resample(points: np.ndarray, n: int) -> np.ndarray:
    """n points evenly spaced along the polyline (its ends kept)."""
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    t = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(t, s, points[:, k]) for k in range(3)])


def _push_out(pts: np.ndarray, keepouts: KeepOuts, clear_m: float) -> bool:
    """Each segment closer than clear_m at its nearest sample is pushed out there along the signed
    distance's gradient, its two ends sharing the move by where the sample lies (the ends of the band
    stay). Returns whether any segment was too close."""
    a, b = pts[:-1], pts[1:]
    m = max(int(np.ceil(float(np.linalg.norm(b - a, axis=1).max()) / BAND_SAMPLE_M)), 1)
    t = np.linspace(0.0, 1.0, m + 1)
    samples = a[:, None, :] + t[None, :, None] * (b - a)[:, None, :]
    gap = keepouts.clearance(samples.reshape(-1, 3)).reshape(a.shape[0], m + 1) - clear_m
    worst = np.argmin(gap, axis=1)
    seg = np.flatnonzero(gap[np.arange(a.shape[0]), worst] < 0.0)
    if seg.size == 0:
        return False
    tw, g = t[worst[seg]], gap[seg, worst[seg]]
    q = samples[seg, worst[seg]][:, None, :]
    grad = (keepouts.clearance((q + _GRADIENT_STEP).reshape(-1, 3)) -
            keepouts.clearance((q - _GRADIENT_STEP).reshape(-1, 3))).reshape(-1, 3) / (2.0 * _GRADIENT_H)
    move = -g[:, None] * grad / np.maximum((grad * grad).sum(axis=1), 1e-12)[:, None]
    share = 1.0 / ((1.0 - tw) ** 2 + tw ** 2)  # moves the sample itself by `move`
    push = np.zeros_like(pts)
    np.add.at(push, seg, ((1.0 - tw) * share)[:, None] * move)
    np.add.at(push, seg + 1, (tw * share)[:, None] * move)
    pts[1:-1] += push[1:-1]
    return True


def _band(points: np.ndarray, keepouts: KeepOuts, bounds: np.ndarray, clear_m: float,
          coarse_first: bool = True) -> np.ndarray:
    """An elastic band: points along the route pulled toward their neighbours' midpoint (which shortens
    it), each segment pushed back out along the signed distance's gradient where it comes closer than
    clear_m, round after round. It settles on the shortest way round the same obstacles, which string
    pulling corner by corner (_taut) only approaches, by how much depending on the roadmap's samples.
    A band settles in rounds growing with the square of its points, so it starts coarse and doubles
    them; since segments, not points, keep clear, and no point moves more than BAND_STEP_M a round,
    a coarse band cannot cut through an obstacle."""
    finest = max(int(_length(points) / BAND_SPACING_M), BAND_COARSEST)
    n = min(BAND_COARSEST, finest) if coarse_first else finest
    pts = _resample(points, n)
    while True:
        length = _length(pts)
        for k in range(BAND_ROUNDS):
            pull = BAND_PULL * (0.5 * (pts[:-2] + pts[2:]) - pts[1:-1])
            pts[1:-1] += np.clip(pull, -BAND_STEP_M, BAND_STEP_M)
            for _ in range(BAND_PROJECTIONS):
                if not _push_out(pts, keepouts, clear_m):
                    break
            pts[1:-1] = np.clip(pts[1:-1], bounds[:, 0], bounds[:, 1])
            if k % BAND_CHECK_EVERY == BAND_CHECK_EVERY - 1:
                pts = _resample(pts, n)
                before, length = length, _length(pts)
                if before - length < BAND_SETTLED_M:
                    break
        if n >= finest:
            return pts
        n = min(2 * n - 1, finest)
        pts = _resample(pts, n)


def _tightest(points: np.ndarray, keepouts: KeepOuts, bounds: np.ndarray, settings: RoadmapSettings) -> np.ndarray:
    """The route pulled tight: the elastic band where all of it is clear by the margins, else string pulling."""
    band = _band(points, keepouts, bounds, TAUT_CLEARANCE_M)
    if _segment_clear(keepouts, band[:-1], band[1:], TAUT_CHECK_STEP_M, 0.0).all():
        return band
    return _taut(points, keepouts, settings)


def _length(points: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))


def _polyline_distance(points: np.ndarray, line: np.ndarray) -> np.ndarray:
    """Each point's distance to the polyline."""
    a, b = line[:-1], line[1:]
    ab = b - a
    t = np.clip(np.einsum("nsk,sk->ns", points[:, None, :] - a[None], ab) / np.maximum((ab * ab).sum(1), 1e-300),
                0.0, 1.0)
    nearest = a[None] + t[..., None] * ab[None]
    return np.linalg.norm(points[:, None, :] - nearest, axis=2).min(axis=1)


def _same_way(a: np.ndarray, b: np.ndarray, tolerance: float) -> bool:
    """Two routes within tolerance of each other everywhere (both directions of the Hausdorff distance,
    on points 5 mm apart)."""
    def dense(line):
        return np.vstack([np.linspace(p, q, max(int(np.linalg.norm(q - p) / 5e-3), 1), endpoint=False)
                          for p, q in zip(line[:-1], line[1:])] + [line[-1:]])
    return bool(_polyline_distance(dense(a), b).max() < tolerance and _polyline_distance(dense(b), a).max() < tolerance)


def distinct_routes(start: np.ndarray, end: np.ndarray, bounds: np.ndarray, keepouts: KeepOuts,
                    rng: np.random.Generator, settings: RoadmapSettings = RoadmapSettings()) -> tuple[Route, ...]:
    """Up to settings.routes collision-free routes from start to end that go different ways round the
    obstacles, shortcut and pulled tight, shortest taut first; () if none.

    The roadmap's shortest path is not always the shortest way once pulled tight (its samples are some
    10 cm apart), so after each path the edges near it are made dearer and the graph searched again:
    dearer, not removed, so that a way through one narrow opening can still go round the next obstacle
    another way."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra
    from scipy.spatial import cKDTree

    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    if segment_clear(keepouts, start, end, settings.step_m):
        line = np.vstack([start, end])
        return (Route(line, float(np.linalg.norm(end - start)), line, float(np.linalg.norm(end - start)), line),)
    samples = settings.samples
    for _ in range(settings.attempts):
        drawn = bounds[:, 0] + rng.random((samples, 3)) * (bounds[:, 1] - bounds[:, 0])
        nodes = np.vstack([start, end, drawn[keepouts.clear(drawn, settings.inflation_m)]])
        k = min(settings.neighbours + 1, nodes.shape[0])
        _, nearest = cKDTree(nodes).query(nodes, k=k)
        i = np.repeat(np.arange(nodes.shape[0]), k - 1)
        j = nearest[:, 1:].ravel()
        pairs = np.unique(np.sort(np.column_stack([i, j]), axis=1), axis=0)
        # the ends may start inside an inflated margin: their edges keep only the true margin
        extra = np.where((pairs[:, 0] < 2), 0.0, settings.inflation_m)
        ok = np.zeros(pairs.shape[0], dtype=bool)
        for e in (0.0, settings.inflation_m):
            sel = extra == e
            if sel.any():
                ok[sel] = _segment_clear(keepouts, nodes[pairs[sel, 0]], nodes[pairs[sel, 1]], settings.step_m, e)
        a, b = pairs[ok, 0], pairs[ok, 1]
        w = np.linalg.norm(nodes[a] - nodes[b], axis=1)
        # nodes within one mean sample spacing of a path found are near it
        spacing = float(np.cbrt(np.prod(bounds[:, 1] - bounds[:, 0]) / samples))
        near = np.zeros(nodes.shape[0])
        found: list[Route] = []
        for _ in range(settings.detours + 1):
            cost = w * settings.detour_penalty ** np.maximum(near[a], near[b])
            graph = coo_matrix((np.concatenate([cost, cost]), (np.concatenate([a, b]), np.concatenate([b, a]))),
                               shape=(nodes.shape[0],) * 2).tocsr()
            dist, pred = dijkstra(graph, indices=0, return_predecessors=True)
            if not np.isfinite(dist[1]):
                break
            chain, node = [], 1
            while node >= 0:
                chain.append(node)
                node = pred[node]
            path = nodes[chain[::-1]]
            near += _polyline_distance(nodes, path) < spacing
            points = _shortcut(path, keepouts, settings)
            taut = _tightest(points, keepouts, bounds, settings)
            if not any(_same_way(taut, r.taut, settings.same_route_m) for r in found):
                # from the taut band, already the right shape: only its finest level is left to settle
                snug = _band(taut, keepouts, bounds, settings.inflation_m, coarse_first=False)
                found.append(Route(points, _length(points), taut, _length(taut), snug))
                if len(found) == settings.routes:
                    break
        if found:
            return tuple(sorted(found, key=lambda r: r.taut_length_m))
        samples *= 2
    return ()
