"""`profile` bounds what a path may ask of it before it allocates (issue 40, class 2)."""
import numpy as np

from cobotplan.jobs.profile import MAX_PATH_POINTS, MIN_POINT_GAP_M
from hardening.common import invoke, refused


def test_a_path_of_too_many_points_is_refused_as_it_is_read(tmp_path):
    angles = np.linspace(0.0, np.pi, MAX_PATH_POINTS + 1)
    rows = "\n".join(f"{0.5 * np.cos(a):.9f},{0.5 * np.sin(a):.9f},0.3" for a in angles)
    (tmp_path / "long.csv").write_text("x,y,z\n" + rows + "\n")
    refused(invoke("profile", tmp_path / "long.csv", "--through", "-o", tmp_path / "o.csv"), "long.csv",
            f"more than {MAX_PATH_POINTS:,} rows")
    assert not (tmp_path / "o.csv").exists()


def test_points_closer_than_a_micrometre_are_refused_wherever_they_lie(tmp_path):
    """Points a few 1e-11 m apart ran for more than 600 s at 15 GB; no robot resolves them."""
    for offset in (0.0, 0.5):
        gap = 0.3 * MIN_POINT_GAP_M
        pts = np.array([[0.4, 0.0, 0.3], [0.4 + gap, 0.0, 0.3], [0.3, 0.1, 0.3], [0.2, 0.2, 0.3]]) + offset
        (tmp_path / "close.csv").write_text("x,y,z\n" + "\n".join(",".join(repr(float(v)) for v in p) for p in pts))
        for through in ((), ("--through",)):
            refused(invoke("profile", tmp_path / "close.csv", *through, "-o", tmp_path / "o.csv"), "rows 1,2",
                    "coincide")
    assert not (tmp_path / "o.csv").exists()


def _timed(tmp_path, name: str, points: np.ndarray, *flags: str) -> dict:
    import json

    csv = tmp_path / f"{name}.csv"
    csv.write_text("x,y,z\n" + "\n".join(",".join(repr(float(v)) for v in p) for p in points) + "\n")
    res = invoke("profile", csv, *flags, "--json", "-o", tmp_path / f"{name}.out.csv")
    assert res.exit_code == 0, res.output
    return json.loads(res.output)


def _placements(points: np.ndarray):
    """The path where it was drawn, moved 0.5 m off the origin, and turned onto a diagonal away from it."""
    from scipy.spatial.transform import Rotation

    turn = Rotation.from_rotvec(np.array([0.3, -0.7, 0.45])).as_matrix()
    return {"origin": points, "shifted": points + [0.5, 0.0, 0.0], "diagonal": points @ turn.T + [0.3, -0.4, 0.6]}


def test_a_reversing_path_is_timed_alike_wherever_it_lies(tmp_path):
    """A back-and-forth path 0.5 m off the origin asked for 1e7 setpoints, or ran out of memory, where the
    same path at the origin stopped at its cusp: rounding off the origin leaves |C'| a tiny sideways vector
    at the reversal, not zero. Each rest-to-rest piece of a straight reversal is a straight move."""
    line = np.array([[0.0, 0.0, 0.0], [0.2, 0.0, 0.0]])
    straight = _timed(tmp_path, "line", line, "--through")["duration_s"]
    there_and_back = np.array([[0.0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.1, 0, 0], [0.0, 0, 0]])
    bent = np.array([[0, 0, 0], [0.1, 0.05, 0], [0.2, 0.0, 0.02], [0.1, 0.05, 0], [0.0, 0.0, 0.0]])
    zigzag = np.array([[0, 0, 0], [0.1, 0, 0], [0.05, 0, 0], [0.15, 0, 0], [0.1, 0, 0]])
    for label, pts, flags in (("back", there_and_back, ("--through",)), ("bent", bent, ()),
                              ("bent-through", bent, ("--through",)), ("zigzag", zigzag, ("--through",)),
                              ("back-trapezoid", there_and_back, ("--through", "--shape", "trapezoidal")),
                              ("back-rectangle", there_and_back, ("--through", "--shape", "rectangular"))):
        times, stops = {}, {}
        for where, placed in _placements(pts).items():
            run = _timed(tmp_path, f"{label}-{where}", placed, *flags)
            times[where], stops[where] = run["duration_s"], np.round(run["stops_s_m"], 9).tolist()
        assert stops["origin"] and all(s == stops["origin"] for s in stops.values()), (label, stops)
        assert max(times.values()) - min(times.values()) <= 1e-3 + 1e-9, (label, times)  # one 1 ms period
        if label == "back":
            assert times["origin"] == straight * 2, (times, straight)
