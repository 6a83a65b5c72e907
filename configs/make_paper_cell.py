"""Rebuild configs/paper_cell.yaml: the paper's cell, reconstructed from Table 2 for a Kinova Gen3.

The paper gives no coordinates. The arm (a Gen3 with a Robotiq 2F-85, tool pointing down) stands at the
origin; it reaches tool points about 0.3 to 0.69 m from a centre just below its base. So every point
lies on a ring of radius RING_M around the base (home a little inside it and higher), at the height
the original sketch gave it:
- each move that is straight in Table 2 is a chord of the ring with Table 2's length;
- each other move has a fixture (a low box; for A6-7 a column) on its straight line and a manual route
  around the ring, lifted, with Table 2's manual length: three segments (two waypoints), or for A6-7 two
  segments (one waypoint);
- the coworker stands in a safety area in front, at the right in sequence A and at the left in B.
The angles between the points (LAYOUT) were found by a seeded random search (`--search`) for a layout
in which every point, waypoint and segment keeps clear of the base's axis, of the arm's reach limits,
of the fixtures and of each other. Run it from the repository root:
    .venv/bin/python configs/make_paper_cell.py [--search]
"""
import sys

import numpy as np
import yaml

T2 = {"A1-2": 0.4601, "A2-3": 1.2158, "A3-4": 0.8617, "A4-5": 0.7632, "A5-6": 0.1000, "A6-7": 1.3439,
      "B1-2": 0.4601, "B2-3": 0.7632, "B3-4": 1.3180, "B4-5": 1.2305, "B5-6": 0.1000, "B6-7": 1.0594}
HEIGHT = {"H": 0.45, "G": 0.25, "Bl": 0.22, "A3": 0.19, "A5": 0.20, "A6": 0.20, "A7": 0.20, "B3": 0.23, "B5": 0.18,
          "B6": 0.18, "B7": 0.20}
RING_M, HOME_RING_M = 0.5, 0.42
A67_LIFT = 0.06   # the side route of A6-7 rises this much at its waypoint, over the conveyor ends it passes
ARM_CENTRE = np.array([0.0, 0.0, -0.013])   # the Gen3's reach shell, tool down (cobotplan.arm.reach)
STRAIGHT = [("H", "G", "A1-2"), ("A3", "Bl", "A3-4"), ("Bl", "A5", "A4-5"), ("A5", "A6", "A5-6"), ("G", "B3", "B2-3"),
            ("B5", "B6", "B5-6")]
AROUND = [("G", "A3", "A2-3"), ("B3", "Bl", "B3-4"), ("Bl", "B5", "B4-5"), ("B6", "B7", "B6-7")]
# d23, d45, d67, d7 [deg]: the angle from A2 to A3, B4 to B5, B6 to B7, A6 to A7; and the turning directions
LAYOUT = None


def radius(name):
    return HOME_RING_M if name == "H" else RING_M


def point(name, angle):
    return np.array([radius(name) * np.cos(angle), radius(name) * np.sin(angle), HEIGHT[name]])


def chord_angle(a, b, length):
    """The angle between points a and b on their rings at which they are `length` apart."""
    dz = HEIGHT[a] - HEIGHT[b]
    c = (radius(a) ** 2 + radius(b) ** 2 - (length ** 2 - dz ** 2)) / (2 * radius(a) * radius(b))
    return float(np.arccos(c)) if abs(c) <= 1 else np.nan


def ring_route(s, e, ts, te, lift, n, ring):
    """s, then n waypoints on a ring of that radius at even angles between s and e, lifted, then e."""
    d = np.angle(np.exp(1j * (te - ts)))
    ws = [np.array([ring * np.cos(ts + d * k / (n + 1)), ring * np.sin(ts + d * k / (n + 1)),
                    s[2] + (e[2] - s[2]) * k / (n + 1) + lift]) for k in range(1, n + 1)]
    return [s] + ws + [e]


def length(points):
    return float(sum(np.linalg.norm(q - p) for p, q in zip(points[:-1], points[1:])))


def _bisect(f, lo, hi, target):
    if (f(lo) - target) * (f(hi) - target) > 0:
        return None
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if (f(mid) - target) * (f(lo) - target) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


def around_route(s, e, ts, te, target):
    """Three segments, lifted 8 cm (else 5, 11 or 14), through waypoints on the ring that gives Table 2's length."""
    for lift in (0.08, 0.05, 0.11, 0.14):
        ring = _bisect(lambda r: length(ring_route(s, e, ts, te, lift, 2, r)), 0.38, 0.6, target)
        if ring is not None:
            return ring_route(s, e, ts, te, lift, 2, ring)
    return None


def angles(layout):
    d23, d45, d67, d7, signs = layout
    th = {"G": 0.0}
    th["H"] = th["G"] + signs[0] * chord_angle("G", "H", T2["A1-2"])
    th["B3"] = th["G"] + signs[1] * chord_angle("G", "B3", T2["B2-3"])
    th["A3"] = th["G"] + signs[2] * np.radians(d23)
    th["Bl"] = th["A3"] + signs[3] * chord_angle("A3", "Bl", T2["A3-4"])
    th["A5"] = th["Bl"] + signs[4] * chord_angle("Bl", "A5", T2["A4-5"])
    th["A6"] = th["A5"] + signs[5] * chord_angle("A5", "A6", T2["A5-6"])
    th["B5"] = th["Bl"] + signs[6] * np.radians(d45)
    th["B6"] = th["B5"] + signs[7] * chord_angle("B5", "B6", T2["B5-6"])
    th["B7"] = th["B6"] + signs[8] * np.radians(d67)
    th["A7"] = th["A6"] + signs[9] * np.radians(d7)
    return th


def _segment_distance(p, a, b):
    ab = (b - a)[:2]
    t = np.clip(np.dot((p - a)[:2], ab) / max(np.dot(ab, ab), 1e-12), 0, 1)
    return float(np.linalg.norm(a[:2] + t * ab - p[:2]))


# clearances the layout keeps, horizontally [m]: between points (the gripper's envelope and a margin), of
# every segment from the base's axis, of a fixture's centre from every point and every other route, and
# of a fixture from the axis (the arm's base and shoulder)
POINT_GAP, AXIS_GAP, FIXTURE_POINT_GAP, FIXTURE_ROUTE_GAP, FIXTURE_AXIS_GAP, REACH_M = 0.12, 0.18, 0.16, 0.16, 0.2, 0.64


def build(layout):
    """Points, manual routes and fixture places of a layout, and its worst spare clearance (None: no route)."""
    th = angles(layout)
    if any(np.isnan(v) for v in th.values()):
        return None
    pts = {n: point(n, th[n]) for n in HEIGHT}
    routes = {k: [pts[a], pts[b]] for a, b, k in STRAIGHT}
    for a, b, k in AROUND:
        r = around_route(pts[a], pts[b], th[a], th[b], T2[k])
        if r is None:
            return None
        routes[k] = r
    ring = _bisect(lambda q: length(ring_route(pts["A6"], pts["A7"], th["A6"], th["A7"], A67_LIFT, 1, q)), 0.38, 0.6,
                   T2["A6-7"])
    if ring is None:
        return None
    routes["A6-7"] = ring_route(pts["A6"], pts["A7"], th["A6"], th["A7"], A67_LIFT, 1, ring)
    names = list(HEIGHT)
    spare = 1.0
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if {a, b} not in ({"A5", "A6"}, {"B5", "B6"}):
                spare = min(spare, np.linalg.norm((pts[a] - pts[b])[:2]) - POINT_GAP)
    for r in routes.values():
        spare = min([spare] + [_segment_distance(ARM_CENTRE, p, q) - AXIS_GAP for p, q in zip(r[:-1], r[1:])])
        spare = min([spare] + [REACH_M - np.linalg.norm(w - ARM_CENTRE) for w in r[1:-1]])
    fixtures = {}
    for a, b, k in AROUND + [("A6", "A7", "A6-7")]:
        best = (-np.inf, None)
        for f in np.linspace(0.2, 0.8, 13):
            c = pts[a] + f * (pts[b] - pts[a])
            s = np.hypot(*c[:2]) - FIXTURE_AXIS_GAP
            s = min([s] + [np.linalg.norm((c - pts[n])[:2]) - FIXTURE_POINT_GAP for n in names])
            for kk, r in routes.items():
                s = min([s] + [_segment_distance(c, p, q) - FIXTURE_ROUTE_GAP for p, q in zip(r[:-1], r[1:])])
            best = max(best, (s, float(f)))
        fixtures[k] = best[1]
        spare = min(spare, best[0])
    return spare, pts, routes, fixtures


def search(samples=100_000, seed=1):
    rng = np.random.default_rng(seed)
    best = (-np.inf, None)
    for _ in range(samples):
        layout = (*rng.uniform([90, 90, 75, 120], [175, 175, 150, 185]).round(1), tuple(rng.choice([-1, 1], 10)))
        built = build(layout)
        if built is not None and built[0] > best[0]:
            best = (built[0], layout)
            print(f"spare {built[0]:+.4f} m: LAYOUT = {layout}", flush=True)
            if built[0] > 0.01:
                break
    return best[1]


LAYOUT = (139.6, 156.2, 130.4, 157.4, (1, -1, -1, -1, 1, -1, -1, -1, -1, -1))


def r6(p):
    return [round(float(x), 6) for x in p]


def pad(name, p, half=0.08, below=0.05):
    """A conveyor end under a point: its top `below` under the point."""
    return {"shape": "box", "name": name, "min": r6([p[0] - half, p[1] - half, 0.0]),
            "max": r6([p[0] + half, p[1] + half, p[2] - below]), "margin": 0.02}


def cell(layout):
    spare, pts, routes, fixtures = build(layout)
    obstacles = [pad("green_conveyor", pts["G"]), pad("blue_conveyor", pts["Bl"]), pad("red_conveyor_A", pts["A7"]),
                 pad("red_conveyor_B", pts["B7"])]
    for a, b, k in AROUND:
        c = pts[a] + fixtures[k] * (pts[b] - pts[a])
        obstacles.append({"shape": "box", "name": f"fixture_{k}", "min": r6([c[0] - 0.04, c[1] - 0.04, 0.0]),
                          "max": r6([c[0] + 0.04, c[1] + 0.04, c[2] + 0.06]), "margin": 0.02})
    c = pts["A6"] + fixtures["A6-7"] * (pts["A7"] - pts["A6"])
    obstacles.append({"shape": "cylinder", "name": "column_A6-7", "center": r6(c[:2]), "radius": 0.04,
                      "z_min": 0.0, "z_max": 0.35, "margin": 0.02})
    names = {"H": "1", "G": "2"}
    a_names = {"A3": "A3", "Bl": "A4", "A5": "A5", "A6": "A6", "A7": "A7"}
    b_names = {"B3": "B3", "Bl": "B4", "B5": "B5", "B6": "B6", "B7": "B7"}
    points = {f"A{names['H']}": pts["H"], f"A{names['G']}": pts["G"]}
    points |= {v: pts[k] for k, v in a_names.items()}
    points |= {"B1": pts["H"], "B2": pts["G"]} | {v: pts[k] for k, v in b_names.items()}

    def moves(seq):
        out = []
        for k in range(1, 7):
            name = f"{seq}{k}-{k + 1}"
            route = routes["A1-2" if name == "B1-2" else name]   # B1 = A1, B2 = A2
            entry = {"start": f"{seq}{k}", "end": f"{seq}{k + 1}"}
            if len(route) > 2:
                entry["waypoints"] = [r6(w) for w in route[1:-1]]
            out.append(entry)
        return out

    return {
        "name": "paper_cell",
        "limits": {"v_max": 0.1, "a_max": 0.1, "j_max": 0.15, "chord_error": 2.5e-6, "dt": 0.001},
        "robot": {"base": [0.0, 0.0, 0.0], "min_distance": 0.25, "max_reach": 1.0, "arm": {"urdf": "kinova_gen3"}},
        "bounds": {"x": [-1.0, 1.0], "y": [-1.0, 1.0], "z": [0.0, 1.0]},
        "obstacles": obstacles,
        "safety_areas": [
            {"shape": "box", "name": "coworker_right", "min": [0.05, 0.66, 0.0], "max": [1.0, 0.8, 1.0], "margin": 0.05},
            {"shape": "box", "name": "coworker_left", "min": [-1.0, 0.66, 0.0], "max": [-0.05, 0.8, 1.0], "margin": 0.05},
        ],
        "points": {k: r6(v) for k, v in sorted(points.items())},
        "sequences": [{"name": "A", "safety_area": "coworker_right", "moves": moves("A")},
                      {"name": "B", "safety_area": "coworker_left", "moves": moves("B")}],
        "spline": {"control_points": 8, "order": 4},
        "optimizer": {"colony_size": 32, "iterations": 10000, "modification_rate": 0.8, "seed": 1, "restarts": 1,
                      "nelder_mead_evaluations": 4000},
        "check_points": 50,
    }


HEADER = """# The paper's cell (Szczepanski et al. 2024, Section 4), reconstructed for a Kinova Gen3: the paper gives no
# coordinates. Generated by configs/make_paper_cell.py; edit that script, not this file. How it was built:
# - the Gen3 (Robotiq 2F-85, tool pointing down) at the origin; every point on a ring of 0.5 m around it at the
#   sketch's heights (home A1 = B1 nearer and higher); green conveyor pick-up A2 = B2, blue A4 = B4, red A7, B7;
# - every move that is straight in Table 2 is a chord of the ring with Table 2's length (A1-2, A3-4, A4-5, A5-6,
#   B1-2, B2-3, B5-6);
# - every other move has a fixture (a box; for A6-7 a column) on its straight line and a manual route around
#   the ring, lifted, with Table 2's manual length: three segments, or two for A6-7;
# - the coworker stands in the safety area in front, at the right in sequence A and at the left in sequence B.
# Units: metres, seconds.
"""

if __name__ == "__main__":
    layout = search() if "--search" in sys.argv else LAYOUT
    print(f"spare clearance of the layout: {build(layout)[0]:+.4f} m")
    with open("configs/paper_cell.yaml", "w") as fh:
        fh.write(HEADER)
        yaml.safe_dump(cell(layout), fh, sort_keys=False, default_flow_style=None, width=120)
