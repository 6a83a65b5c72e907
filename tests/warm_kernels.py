"""Compile the numba kernels into their disk cache before the suite's workers start.

Without it every pytest-xdist worker compiles every kernel itself, the two at once. Here two processes
share the work: one the profiler's side (paths, plans, shapes, setpoints, the checker), one the search's
and the arm's (the objective, the colony, signed distances, IK, the links' sweep). Each runs the real
commands on small inputs, so the kernels compile for the signatures the package uses. The workers then
load them from the cache (cobotplan._kernel_cache). A failure here only costs the time it saves: the
suite compiles on demand as before, and says so.

    python tests/warm_kernels.py            # both halves, in parallel
    python tests/warm_kernels.py profile    # one half
"""
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
PATH_CSV = "x,y,z\n0.4,0.0,0.3\n0.35,0.15,0.32\n0.2,0.3,0.3\n0.0,0.45,0.28\n-0.1,0.4,0.3\n"
CUSP_CSV = "x,y,z\n0.4,0.0,0.3\n0.3,0.1,0.3\n0.2,0.2,0.3\n0.3,0.1,0.3\n0.4,0.0,0.3\n"
FAST = ["--v-max", "1.0", "--a-max", "2.0", "--j-max", "10.0"]


def _cell(limits: dict) -> dict:
    """A small armed cell with a blocked move (the search, the roadmap, the repairs) at the given limits."""
    sys.path.insert(0, str(ROOT / "tests"))
    from arm.common import ARM_MINI

    return {**ARM_MINI, "limits": limits, "optimizer": {**ARM_MINI["optimizer"], "iterations": 200}}


def _run(args: list[str]) -> None:
    subprocess.run([sys.executable, "-m", "cobotplan", *args], cwd=ROOT, check=False,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def profile_side(work: Path) -> None:
    path, cusp = work / "path.csv", work / "cusp.csv"
    path.write_text(PATH_CSV)
    cusp.write_text(CUSP_CSV)
    cell = work / "cell.yaml"
    cell.write_text(yaml.safe_dump(_cell({})))
    for extra in ([], FAST, ["--j-max", "1000"], ["--shape", "trapezoidal"], ["--shape", "rectangular"]):
        _run(["profile", str(path), "--through", "-o", str(work / "out.csv"), "--json", *extra])
    _run(["profile", str(path), "-o", str(work / "out.csv"), "--json"])
    _run(["profile", str(cusp), "--through", "-o", str(work / "cusp_out.csv"), "--json"])
    _run(["profile", str(path), "--through", "--arm", str(cell), "-o", str(work / "arm_out.csv"), "--json"])


def search_side(work: Path) -> None:
    for name, limits in (("paper", {}), ("fast", {"v_max": 1.0, "a_max": 2.0, "j_max": 10.0})):
        cell = work / f"{name}.yaml"
        cell.write_text(yaml.safe_dump({**_cell(limits), "name": name}))
        _run(["optimize", str(cell), "-o", str(work / name), "--no-figures", "--json", "--jobs", "1"])


SIDES = {"profile": profile_side, "search": search_side}


def main(sides: list[str]) -> int:
    started = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="cobotplan-warm-") as tmp:
        if len(sides) == 1:
            SIDES[sides[0]](Path(tmp))
        else:
            procs = [subprocess.Popen([sys.executable, __file__, side]) for side in sides]
            for p in procs:
                p.wait()
    if len(sides) > 1:
        print(f"kernels compiled in {time.perf_counter() - started:.0f} s, before the workers start")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or list(SIDES)))
