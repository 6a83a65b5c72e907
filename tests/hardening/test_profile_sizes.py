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
