"""The cycle page: written by optimize (and animate), self-contained, the same bytes every time, and it
plays in a real browser (Debian's chromium, headless, software WebGL)."""
import shutil
import subprocess

import pytest

from hardening.common import invoke, optimised_mini

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
HEADLESS = ["--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
            "--window-size=1000,700"]
STILL_SHOTS = 5


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    return optimised_mini(tmp_path_factory.mktemp("page"))


def test_optimize_writes_the_page_and_links_it(results):
    page = results / "cycle.html"
    assert page.is_file() and "[the whole cycle in a browser](cycle.html)" in (results / "report.md").read_text()
    html = page.read_text()
    assert "<script src" not in html and "<link" not in html  # nothing fetched: plotly.js is inlined
    assert html.count("<script") == 3 and page.stat().st_size < 15 * 2**20
    for move in ("S1-2", "S2-3"):
        assert f'"move":"{move}"' in html


def test_the_page_is_the_same_bytes_every_time(results, tmp_path):
    a, b = tmp_path / "a.html", tmp_path / "b.html"
    assert invoke("animate", results, "-o", a).exit_code == 0
    assert invoke("animate", results, "-o", b).exit_code == 0
    assert a.read_bytes() == b.read_bytes()


def test_bad_arguments_are_one_line(results, tmp_path):
    res = invoke("animate", results, "--method", "teleport", "-o", tmp_path / "x.html")
    assert res.exit_code == 2 and "--method" in res.stderr and not (tmp_path / "x.html").exists()
    res = invoke("animate", tmp_path, "-o", tmp_path / "x.html")
    assert res.exit_code == 2 and "summary.json" in res.stderr


def _browser(args, timeout_ms):
    if CHROMIUM is None:
        pytest.skip("chromium is not installed (make test installs Debian's chromium where it can: apt-get install chromium)")
    return subprocess.run([CHROMIUM, *HEADLESS, f"--timeout={timeout_ms}", *args], capture_output=True, text=True,
                          timeout=120)


@pytest.mark.slow
def test_the_page_renders_webgl_without_errors_and_plays(results, tmp_path):
    url = (results / "cycle.html").as_uri()
    dom = _browser(["--dump-dom", url], 4000).stdout
    assert '<span id="status">ready: webgl</span>' in dom, dom[-500:]
    # paused: the same frame whenever it is taken, once the page has rendered (about 1 s on an idle
    # machine, several on a loaded one): shots 3 s apart until two in a row are the same
    shots = []
    for k in range(STILL_SHOTS):
        shots.append(tmp_path / f"still{k}.png")
        _browser([f"--screenshot={shots[-1]}", url], 6000 + 3000 * k)
        if k and shots[-1].read_bytes() == shots[-2].read_bytes():
            break
    else:
        pytest.fail(f"the paused page changed between every two of {STILL_SHOTS} shots 3 s apart")
    played = tmp_path / "played.png"
    _browser([f"--screenshot={played}", url + "#play"], 6000 + 3000 * k)  # the page presses play on load
    assert all(p.stat().st_size > 10_000 for p in shots + [played])
    assert played.read_bytes() != shots[-1].read_bytes()
