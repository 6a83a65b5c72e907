"""Quality indicators of the paper (Eqs. 11, 12)."""
import numpy as np


def path_length(points: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))


def smoothness_deg(points: np.ndarray) -> float:
    """RMS of the direction change between consecutive segments [deg]; repeated points are skipped."""
    seg = np.diff(points, axis=0)
    seg = seg[np.linalg.norm(seg, axis=1) > 1e-12]
    if seg.shape[0] < 2:
        return 0.0
    a, b = seg[:-1], seg[1:]
    cos = np.sum(a * b, axis=1) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
    ang = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))
    return float(np.sqrt(np.sum(ang**2) / (points.shape[0] - 2)))
