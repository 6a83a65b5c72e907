"""A collision-free route for a blocked move: a seeded probabilistic roadmap, shortest path, shortcuts.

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


@dataclass(frozen=True)
class Route:
    points: np.ndarray          # (k, 3) polyline from start to end, clear by the margins plus the inflation
    length_m: float
    taut: np.ndarray            # the same route pulled tight (clear by the margins only): near the shortest
    taut_length_m: float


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


def _length(points: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))


def shortest_route(start: np.ndarray, end: np.ndarray, bounds: np.ndarray, keepouts: KeepOuts,
                   rng: np.random.Generator, settings: RoadmapSettings = RoadmapSettings()) -> Route | None:
    """The shortest collision-free polyline the roadmap finds from start to end, shortcut; None if none."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra
    from scipy.spatial import cKDTree

    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    if segment_clear(keepouts, start, end, settings.step_m):
        line = np.vstack([start, end])
        return Route(line, float(np.linalg.norm(end - start)), line, float(np.linalg.norm(end - start)))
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
        graph = coo_matrix((np.concatenate([w, w]), (np.concatenate([a, b]), np.concatenate([b, a]))),
                           shape=(nodes.shape[0],) * 2).tocsr()
        dist, pred = dijkstra(graph, indices=0, return_predecessors=True)
        if np.isfinite(dist[1]):
            chain, node = [], 1
            while node >= 0:
                chain.append(node)
                node = pred[node]
            points = _shortcut(nodes[chain[::-1]], keepouts, settings)
            taut = _taut(points, keepouts, settings)
            return Route(points, _length(points), taut, _length(taut))
        samples *= 2
    return None
