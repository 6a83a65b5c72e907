"""Reversing paths timed where they were drawn and moved or turned away from the origin: the time of each
placement against the drawn one's, and the wall time. A path's timing must not depend on where it lies
(issue 40: 0.5 m off the origin, a back-and-forth path asked for 1e7 setpoints or ran out of memory).

    python benchmarks/cusp_placements.py [PLACEMENTS] [SEED]     (default 5 placements, seed 0)

Each run is a child process under a 4 GB address-space limit and a 120 s timeout, so that a release
that crawls or exhausts memory shows as such instead of taking the machine down.
"""
import json
import resource
import subprocess
import sys
import time

import numpy as np

SHAPES = {
    "there and back": np.array([[0, 0, 0], [0.2, 0, 0], [0, 0, 0]], float),
    "line of five": np.array([[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.1, 0, 0], [0, 0, 0]], float),
    "zigzag": np.array([[0, 0, 0], [0.1, 0, 0], [0.05, 0, 0], [0.15, 0, 0], [0.1, 0, 0]], float),
    "hairpin": np.array([[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.1, 0, 0], [0, 0, 0], [0.1, 0.05, 0]], float),
    "bent reversal": np.array([[0, 0, 0], [0.1, 0.05, 0], [0.2, 0, 0.02], [0.1, 0.05, 0], [0, 0, 0]], float),
}
CHILD = """
import json, sys
import numpy as np
from cobotplan.jobs.profile import run_profile
from cobotplan.path.bspline import BSpline
from cobotplan.profile.limits import Limits
pts, through = np.array(json.loads(sys.argv[1])), sys.argv[2] == "1"
try:
    run = run_profile(BSpline.through(pts) if through else BSpline(pts), Limits())
    print(json.dumps({"time_s": run.trajectory.duration, "verified": run.verification.ok}))
except Exception as exc:
    print(json.dumps({"error": type(exc).__name__ + ": " + str(exc)[:60]}))
"""


def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))


def _timed(points: np.ndarray, through: bool) -> tuple[dict, float]:
    start = time.perf_counter()
    try:
        res = subprocess.run([sys.executable, "-c", CHILD, json.dumps(points.tolist()), "1" if through else "0"],
                             capture_output=True, text=True, timeout=120, preexec_fn=_limit_memory)
        out = json.loads(res.stdout.strip().splitlines()[-1]) if res.stdout.strip() else \
            {"error": (res.stderr.strip().splitlines() or ["died"])[-1][:60]}
    except subprocess.TimeoutExpired:
        out = {"error": "timeout after 120 s"}
    return out, time.perf_counter() - start


def main(placements: int, seed: int) -> None:
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed)
    print(f"{'path':16s} {'kind':8s} {'placement':>9s} {'time [s]':>12s} {'vs drawn':>10s} {'wall [s]':>9s}")
    worst, failures = 0.0, 0
    for name, pts in SHAPES.items():
        for through in (False, True):
            if not through and pts.shape[0] < 4:
                continue
            drawn = None
            for k in range(placements + 1):
                turn = np.eye(3) if k == 0 else Rotation.random(random_state=int(rng.integers(1 << 31))).as_matrix()
                shift = np.zeros(3) if k == 0 else rng.uniform(-0.9, 0.9, 3)
                out, wall = _timed(pts @ turn.T + shift, through)
                kind = "through" if through else "control"
                if "error" in out or not out["verified"]:
                    failures += 1
                    print(f"{name:16s} {kind:8s} {k:9d} {out.get('error', 'not verified'):>33s} {wall:9.2f}")
                    continue
                drawn = out["time_s"] if k == 0 else drawn
                rel = abs(out["time_s"] - drawn) / drawn if drawn else float("nan")
                worst = max(worst, rel) if rel == rel else worst
                print(f"{name:16s} {kind:8s} {k:9d} {out['time_s']:12.3f} {rel:10.2e} {wall:9.2f}")
    print(f"worst time off the drawn placement's: {worst:.2e}; runs that failed: {failures}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5, int(sys.argv[2]) if len(sys.argv) > 2 else 0)
