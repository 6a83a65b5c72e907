"""Outputs never collide with each other, nor with a results directory's own files (issue 40, class 9)."""
import pytest

from hardening.common import invoke, optimised_mini, refused

PATH = "x,y,z\n0.5,0,0.3\n0.4,0.1,0.3\n0.3,0.2,0.3\n0.2,0.3,0.3\n"


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """An optimised mini cell's results directory (with its cycle page)."""
    return optimised_mini(tmp_path_factory.mktemp("collide"))


def test_profile_never_writes_its_plot_over_its_own_setpoints(tmp_path):
    (tmp_path / "p.csv").write_text(PATH)
    out = tmp_path / "o.csv"
    refused(invoke("profile", tmp_path / "p.csv", "--through", "-o", out, "--plot", out), "--plot", "-o")
    assert not out.exists()


def test_profile_never_writes_its_plot_over_its_joints_file(tmp_path):
    from tests.arm.common import ARM_MINI
    import yaml

    (tmp_path / "p.csv").write_text(PATH)
    cell = tmp_path / "arm.yaml"
    cell.write_text(yaml.safe_dump(ARM_MINI))
    joints = tmp_path / "o.joints.csv"
    refused(invoke("profile", tmp_path / "p.csv", "--through", "-o", tmp_path / "o.csv", "--arm", cell,
                   "--plot", joints), "--plot", "joints file")
    assert not joints.exists() and not (tmp_path / "o.csv").exists()


@pytest.mark.parametrize("own", ["summary.json", "report.md", "trajectories/S1-2.csv", "figures/cell.png"])
def test_no_output_replaces_a_results_directory_s_own_file(results, own, tmp_path):
    target = results / own
    before = target.read_bytes()
    refused(invoke("animate", results, "-o", target), "-o", "a file of the results directory")
    (tmp_path / "p.csv").write_text(PATH)
    refused(invoke("profile", tmp_path / "p.csv", "--through", "-o", target), "-o", "a file of the results directory")
    refused(invoke("profile", tmp_path / "p.csv", "--through", "--plot", target), "--plot",
            "a file of the results directory")
    assert target.read_bytes() == before


def test_the_cycle_page_is_rewritten_where_it_was(results):
    page = results / "cycle.html"
    assert page.is_file()
    res = invoke("animate", results)
    assert res.exit_code == 0 and page.is_file()
    assert invoke("animate", results, "-o", page).exit_code == 0
