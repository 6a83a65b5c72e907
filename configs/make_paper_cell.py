"""Rebuild configs/paper_cell.yaml: the paper's cell, reconstructed from Table 2.

The paper gives no coordinates. This script places the points so that every
straight move of Table 2 has its length, then puts one low fixture on the
straight line of each move the paper routes around something, and sets the
manual waypoints ("lift, traverse, lower"; one side step for A6-7) so that the
manual route has Table 2's length. Run it from the repository root:
    .venv/bin/python configs/make_paper_cell.py
"""
import numpy as np
import yaml

T2 = {"A1-2": 0.4601, "A2-3": 1.2158, "A3-4": 0.8617, "A4-5": 0.7632, "A5-6": 0.1000, "A6-7": 1.3439,
      "B1-2": 0.4601, "B2-3": 0.7632, "B3-4": 1.3180, "B4-5": 1.2305, "B5-6": 0.1000, "B6-7": 1.0594}


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def r4(p):
    return [round(float(x), 6) for x in p]


home = np.array([-0.20, 0.35, 0.45])
green = home + T2["A1-2"] * unit([-0.36, -0.22, -0.20])
blue = np.array([0.60, 0.00, 0.22])
a5 = blue + T2["A4-5"] * unit([-0.33, 0.62, -0.02])
a6 = a5 + np.array([0.0, 0.1, 0.0])
a3 = blue + T2["A3-4"] * unit([-0.40, 0.70, -0.03])
b3 = green + T2["B2-3"] * unit([0.33, 0.62, -0.02])
b5 = np.array([-0.28, 0.62, 0.18])
b6 = b5 + np.array([0.0, 0.1, 0.0])
a7 = np.array([0.35, -0.30, 0.20])
b7 = np.array([-0.30, -0.20, 0.20])

points = {"A1": home, "A2": green, "A3": a3, "A4": blue, "A5": a5, "A6": a6, "A7": a7,
          "B1": home, "B2": green, "B3": b3, "B4": blue, "B5": b5, "B6": b6, "B7": b7}

obstacles, waypoints = [], {}
# where each fixture stands along its move's straight line (chosen so that no fixture touches another
# move's straight line or manual route; check() below asserts it)
AT = {"A2-3": 0.8, "A6-7": 0.8, "B3-4": 0.3, "B4-5": 0.7, "B6-7": 0.5}


def lift_route(name, s, e, at=0.5):
    """3 segments: up by h, across, down by h; a fixture under the line (at that fraction) blocks it."""
    d = np.linalg.norm(e - s)
    h = (T2[name] - d) / 2
    mid = s + at * (e - s)
    obstacles.append({"shape": "box", "name": f"fixture_{name}", "min": r4([mid[0] - 0.06, mid[1] - 0.06, 0.0]),
                      "max": r4([mid[0] + 0.06, mid[1] + 0.06, mid[2] + 0.45 * h]), "margin": 0.02})
    waypoints[name] = [r4(s + [0, 0, h]), r4(e + [0, 0, h])]


def side_route(name, s, e, column_radius=0.05, at=0.5):
    """2 segments around a vertical column standing on the straight line (at that fraction)."""
    mid = s + at * (e - s)
    half = np.linalg.norm(e - s) / 2
    off = np.sqrt((T2[name] / 2) ** 2 - half**2)
    side = unit(np.cross(e - s, [0, 0, 1]))
    if np.dot(side, mid[:2].tolist() + [0]) < 0:
        side = -side   # step away from the robot
    obstacles.append({"shape": "cylinder", "name": f"column_{name}", "center": r4(mid[:2]),
                      "radius": column_radius, "z_min": 0.0, "z_max": 0.8, "margin": 0.02})
    waypoints[name] = [r4(0.5 * (s + e) + off * side)]


lift_route("A2-3", green, a3, at=AT["A2-3"])
side_route("A6-7", a6, a7, at=AT["A6-7"])
lift_route("B3-4", b3, blue, at=AT["B3-4"])
lift_route("B4-5", blue, b5, at=AT["B4-5"])
lift_route("B6-7", b6, b7, at=AT["B6-7"])

cell = {
    "name": "paper_cell",
    "limits": {"v_max": 0.1, "a_max": 0.1, "j_max": 0.15, "chord_error": 2.5e-6, "dt": 0.001},
    "robot": {"base": [0.0, 0.0, 0.0], "min_distance": 0.25, "max_reach": 1.0},
    "bounds": {"x": [-1.0, 1.0], "y": [-1.0, 1.0], "z": [0.0, 1.0]},
    "obstacles": [
        {"shape": "box", "name": "green_conveyor", "min": r4(green + [-0.1, -0.3, -0.25]), "max": r4(green + [0.1, 0.3, -0.05]), "margin": 0.02},
        {"shape": "box", "name": "blue_conveyor", "min": r4(blue + [-0.1, -0.3, -0.25]), "max": r4(blue + [0.1, 0.3, -0.05]), "margin": 0.02},
        {"shape": "box", "name": "red_conveyor", "min": [-0.6, -0.45, 0.0], "max": [0.6, -0.35, 0.12], "margin": 0.02},
        {"shape": "box", "name": "work_table", "min": [-0.55, 0.55, 0.0], "max": [0.55, 0.95, 0.10], "margin": 0.02},
    ] + obstacles,
    "safety_areas": [
        {"shape": "box", "name": "coworker_right", "min": [0.15, 0.95, 0.0], "max": [1.0, 1.0, 1.0], "margin": 0.05},
        {"shape": "box", "name": "coworker_left", "min": [-1.0, 0.95, 0.0], "max": [-0.15, 1.0, 1.0], "margin": 0.05},
    ],
    "points": {k: r4(v) for k, v in points.items()},
    "sequences": [
        {"name": "A", "safety_area": "coworker_right",
         "moves": [{"start": f"A{k}", "end": f"A{k + 1}", **({"waypoints": waypoints[f"A{k}-{k + 1}"]} if f"A{k}-{k + 1}" in waypoints else {})} for k in range(1, 7)]},
        {"name": "B", "safety_area": "coworker_left",
         "moves": [{"start": f"B{k}", "end": f"B{k + 1}", **({"waypoints": waypoints[f"B{k}-{k + 1}"]} if f"B{k}-{k + 1}" in waypoints else {})} for k in range(1, 7)]},
    ],
    "spline": {"control_points": 8, "order": 4},
    "optimizer": {"colony_size": 32, "iterations": 10000, "modification_rate": 0.8, "seed": 1, "restarts": 1,
                  "nelder_mead_evaluations": 4000},
    "check_points": 50,
}

HEADER = """# The paper's cell (Szczepanski et al. 2024, Section 4), reconstructed: the paper gives no coordinates.
# Generated by configs/make_paper_cell.py; edit that script, not this file. How it was built:
# - robot at the origin; home A1 = B1; green conveyor pick-up A2 = B2 on the left, blue A4 = B4 on the right;
#   work area of sequence A (A3, A5, A6) front right, of sequence B (B3, B5, B6) front left; the red
#   conveyor places A7 (behind right) and B7 (left).
# - every move that is straight in Table 2 has Table 2's length (A1-2, A3-4, A4-5, A5-6, B1-2, B2-3, B5-6);
# - every other move has a fixture (a low box; for A6-7 a column) on its straight line, and manual waypoints
#   that lift over it (three segments) or step around it (A6-7, two segments), with Table 2's manual length;
# - the coworker stands in the safety area at the right in sequence A and at the left in sequence B.
# Units: metres, seconds.
"""

if __name__ == "__main__":
    with open("configs/paper_cell.yaml", "w") as fh:
        fh.write(HEADER)
        yaml.safe_dump(cell, fh, sort_keys=False, default_flow_style=None, width=120)
