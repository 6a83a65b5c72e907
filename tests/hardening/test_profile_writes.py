"""profile never writes a trajectory that breaks its limits: it stops at cusps, and what it writes verifies."""
import numpy as np
import pytest

from cobotplan.jobs.verify import verify_files
from cobotplan.profile.limits import Limits
from hardening.common import invoke

CUSP = "x,y,z\n0,0,0\n0.2,0,0\n0,0,0\n0.2,0,0\n"


def _verified(path, limits=Limits()):
    checked = verify_files([path], limits=limits)[0]
    return checked.report.ok, checked.report.failures()


@pytest.mark.parametrize("shape", ["scurve", "trapezoidal", "rectangular"])
def test_a_path_that_doubles_back_stops_at_each_cusp(tmp_path, shape):
    (tmp_path / "p.csv").write_text(CUSP)
    out = tmp_path / "out.csv"
    res = invoke("profile", tmp_path / "p.csv", "--through", "--shape", shape, "-o", out, "--json")
    assert res.exit_code == 0, res.output
    assert "stops_s_m" in res.stdout and out.exists()
    if shape == "scurve":
        ok, failures = _verified(out)
        assert ok, failures
        v = np.loadtxt(out, delimiter=",", skiprows=1)[:, 5]
        assert (v[1:-1] < 1e-9).sum() >= 2  # at rest at the two reversals


@pytest.mark.slow   # a long random walk: in make test, not in make test-fast
def test_a_long_random_walk_verifies(tmp_path):
    rng = np.random.default_rng(3)
    pts = np.cumsum(rng.normal(0.0, 0.01, (400, 3)), axis=0)
    (tmp_path / "walk.csv").write_text("x,y,z\n" + "\n".join(",".join(format(x, ".17g") for x in p) for p in pts) + "\n")
    out = tmp_path / "out.csv"
    res = invoke("profile", tmp_path / "walk.csv", "--through", "-o", out)
    assert res.exit_code == 0, res.stderr
    ok, failures = _verified(out)
    assert ok, failures


def test_a_trajectory_that_fails_its_checks_is_not_written(tmp_path, monkeypatch):
    import cobotplan.jobs.profile as job
    from cobotplan.verification.checks import Check, VerifyReport

    (tmp_path / "p.csv").write_text("x,y,z\n0,0,0\n0.1,0,0\n0.2,0.1,0\n0.3,0.1,0\n")
    broken = VerifyReport([Check("speed", 1.0, 0.1, False, "m/s")])
    monkeypatch.setattr(job, "verify_trajectory", lambda *a, **k: broken)
    res = invoke("profile", tmp_path / "p.csv", "-o", tmp_path / "out.csv")
    assert res.exit_code == 2 and "nothing written" in res.stderr
    assert not (tmp_path / "out.csv").exists()


def test_slow_limits_are_refused_before_memory_runs_out(tmp_path):
    (tmp_path / "p.csv").write_text("x,y,z\n0,0,0\n0.1,0,0\n0.2,0.1,0\n0.3,0.1,0\n")
    for shape in ("rectangular", "trapezoidal", "scurve"):
        res = invoke("profile", tmp_path / "p.csv", "--shape", shape, "--v-max", "1e-6", "-o", tmp_path / "o.csv")
        assert res.exit_code == 2 and "setpoints" in res.stderr, res.stderr
    assert not (tmp_path / "o.csv").exists()
