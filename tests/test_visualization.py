"""The Meshcat view (issue 8): a 1 s fig2 run recorded to a static HTML replay.

The replay must be self-contained (no network), hold the LWR 4+ and the overlay, and not
change the run. Where Debian's ``chromium`` and Playwright's Python package exist, the page
is opened in headless Chromium (SwiftShader WebGL): the scene tree holds the robot, the
animation replays the overlay at the recorded values, the page fetches nothing from the
network, and the canvas is not blank.
"""

from __future__ import annotations

import base64
import math
import pathlib
import re
import tempfile

import numpy as np
import pytest

from drake_admittance import robot
from drake_admittance.core.human import hand_motion
from drake_admittance.scenario import load_scenario, with_overrides
from drake_admittance.simulation import run_scenario
from drake_admittance.visualization import (
    ARROW_M_PER_N,
    ARROW_MIN_FORCE,
    INERTIA_FULL_SCALE,
    OVERLAY_PERIOD,
    gauge_levels,
    run_with_meshcat,
)

DURATION = 1.0
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_FLAGS = [
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
LINKS = [f"lwr_link_{i}" for i in range(1, 8)]


@pytest.fixture(scope="module")
def replay(tmp_path_factory):
    """``(scenario, result, html_path)`` of a 1 s fig2 run recorded to HTML."""
    scenario = with_overrides(load_scenario("fig2"), duration=DURATION)
    path = tmp_path_factory.mktemp("meshcat") / "sub" / "replay.html"
    result = run_with_meshcat(scenario, live=False, html=str(path), progress=False)
    return scenario, result, path


def _commands(html: str) -> bytes:
    """The msgpack commands the page replays (base64 ``data:`` URIs), concatenated."""
    uris = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)
    return b"".join(base64.b64decode(u) for u in uris)


def test_gauge_levels():
    assert gauge_levels(2.0, 0.5, 4.0, 0.5) == (0.5, 0.0)
    assert gauge_levels(4.0, 0.5 * INERTIA_FULL_SCALE, 4.0, 0.5) == pytest.approx((1.0, 1.0))
    tank, inertia = gauge_levels(-1.0, 0.5 * math.sqrt(INERTIA_FULL_SCALE), 4.0, 0.5)
    assert tank == 0.0 and inertia == pytest.approx(0.5)
    assert gauge_levels(9.0, 0.1, 4.0, 0.5) == (1.0, 0.0)


@pytest.mark.slow
def test_replay_is_self_contained_and_holds_the_scene(replay):
    scenario, result, path = replay
    assert result.metrics["completed"], result.metrics["error"]
    assert result.metrics["simulated_time_s"] == pytest.approx(DURATION, abs=2e-3)
    html = path.read_text(encoding="utf-8")
    # meshcat.js is inlined: no script, stylesheet, import or fetch goes to the network
    assert "<script" in html and "handle_command_bytearray" in html
    assert not re.search(r"<script[^>]*\bsrc\s*=", html, re.I)
    assert not re.search(r"<link[^>]*\bhref\s*=\s*[\"']?(https?:)?//", html, re.I)
    assert not re.search(r"""\b(fetch|import)\s*\(\s*[\"'`](https?:)?//""", html)
    assert not re.search(r"""\bfrom\s+[\"'](https?:)?//""", html)
    cmds = _commands(html)
    for link in LINKS + ["lwr_base_link", robot.HANDLE_BODY_NAME]:
        assert f"/drake/visualizer/{robot.MODEL_INSTANCE_NAME}/{link}".encode() in cmds, link
    for part in ("force/shaft", "hand", "gauges/tank/bar", "gauges/inertia/bar", "detected"):
        assert f"/admittance/{part}".encode() in cmds, part
    assert b"set_animation" in cmds


@pytest.mark.slow
def test_meshcat_does_not_change_the_run(replay):
    scenario, result, _ = replay
    # same chunks (the chunk length decides whether the log ends at t = duration exactly)
    plain = run_scenario(scenario, progress=False, chunk=OVERLAY_PERIOD)
    for key in ("t", "q", "tank_energy", "inertia", "human_force"):
        np.testing.assert_array_equal(result.arrays[key], plain.arrays[key], err_msg=key)


@pytest.mark.slow
def test_simulate_cli_meshcat_and_html(tmp_path, capsys, monkeypatch):
    import io

    from drake_admittance.cli import main

    monkeypatch.setattr("sys.stdin", io.StringIO(""))  # no TTY (even under pytest -s)

    html = tmp_path / "replay.html"
    argv = ["simulate", "--duration", "0.3", "--out", str(tmp_path), "--quiet"]
    assert main([*argv, "--meshcat", "--html", str(html)]) == 0
    assert re.search(r"^Meshcat: http://localhost:\d+$", capsys.readouterr().out, re.M)
    assert (tmp_path / "run.npz").is_file() and (tmp_path / "fig2.png").is_file()
    assert b"/admittance/force" in _commands(html.read_text(encoding="utf-8"))


def _browser_or_skip():
    if not pathlib.Path(CHROMIUM).exists():
        pytest.skip(f"no browser: {CHROMIUM} missing (apt-get install chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("no browser driver: Playwright's Python package is not installed")
    return sync_playwright


_SCENE_AT = """(t) => {
  viewer.animator.pause();
  viewer.animator.seek(t);
  viewer.scene.updateMatrixWorld(true);
  const node = (p) => viewer.scene_tree.find(p).object;
  const w = (p) => {
    const v = node(p).getWorldPosition(node(p).position.clone());
    return [v.x, -v.z, v.y];  // three.js' world is y-up: back to Drake's z-up W
  };
  return {
    hand: w(["admittance", "hand"]),
    tank: node(["admittance", "gauges", "tank", "bar"]).scale.z,
    inertia: node(["admittance", "gauges", "inertia", "bar"]).scale.z,
    head: node(["admittance", "force", "head"]).position.z,
    link7: w(["drake", "visualizer", "lwr4plus", "lwr_link_7"]),
  };
}"""


def _fk(q, frame: str) -> np.ndarray:
    """``p_WF`` [m] of ``frame`` at joint positions ``q`` [rad]."""
    plant = robot.MakeLwr4PlusPlant(0.0)
    ctx = plant.CreateDefaultContext()
    plant.SetPositions(ctx, q)
    return plant.GetFrameByName(frame).CalcPoseInWorld(ctx).translation()


@pytest.mark.slow
def test_replay_renders_in_headless_chromium(replay):
    sync_playwright = _browser_or_skip()
    scenario, result, path = replay
    a = result.arrays
    requests = []
    with tempfile.TemporaryDirectory() as profile, sync_playwright() as pw:
        try:
            browser = pw.chromium.launch_persistent_context(
                profile,
                executable_path=CHROMIUM,
                headless=True,
                args=CHROMIUM_FLAGS,
                viewport={"width": 960, "height": 640},
            )
        except Exception as e:  # e.g. a chromium that cannot start in this container
            pytest.skip(f"headless chromium did not start: {str(e).splitlines()[0]}")
        try:
            page = browser.new_page()
            page.on("request", lambda r: requests.append(r.url))
            page.goto(path.as_uri())
            page.wait_for_selector("#meshcat-pane canvas", timeout=60_000)
            page.wait_for_function("() => viewer.animator.duration > 0", timeout=60_000)
            children = page.evaluate(
                "() => Object.keys(viewer.scene_tree.find(['drake', 'visualizer', 'lwr4plus'])"
                ".children)"
            )
            duration = page.evaluate("() => viewer.animator.duration")
            scenes = {t: page.evaluate(_SCENE_AT, t) for t in (0.5, DURATION)}
            shot = tempfile.NamedTemporaryFile(suffix=".png", delete=False).name
            page.locator("#meshcat-pane canvas").screenshot(path=shot)
        finally:
            browser.close()

    assert set(LINKS) <= set(children)
    assert duration == pytest.approx(DURATION, abs=1.5 / 64)
    # nothing but the file itself and its inlined data
    assert requests and all(u.startswith(("file:", "data:", "blob:")) for u in requests), requests

    c = scenario.controller
    m0 = c.nominal_inertia[3]
    p_WE0 = _fk(np.array(scenario.robot.initial_positions), robot.EE_FRAME_NAME)
    A = np.array(scenario.human.motion.amplitudes, dtype=float).reshape(-1, 6)
    f, phi = scenario.human.motion.frequencies, scenario.human.motion.phases
    for t, s in scenes.items():
        dx, _ = hand_motion(A, np.array(f), np.array(phi), scenario.human.motion.ramp_in, t)
        np.testing.assert_allclose(s["hand"], p_WE0 + dx[3:], atol=2e-5, err_msg=f"hand @ {t}")
        n = int(np.argmin(np.abs(a["t"] - t)))
        tank, inertia = gauge_levels(a["tank_energy"][n], a["inertia"][n, 3], c.max_energy, m0)
        assert s["tank"] == pytest.approx(max(tank, 1e-3), abs=2e-3), t
        assert s["inertia"] == pytest.approx(max(inertia, 1e-3), abs=2e-3), t
        F = np.linalg.norm(a["human_force"][n, 3:])
        length = F * ARROW_M_PER_N if F >= ARROW_MIN_FORCE else 1e-4
        assert s["head"] == pytest.approx(length + 0.04, abs=1e-3), t
        np.testing.assert_allclose(s["link7"], _fk(a["q"][n], "lwr_link_7"), atol=1e-4)
    assert scenes[0.5]["hand"] != pytest.approx(scenes[DURATION]["hand"], abs=1e-4)

    from PIL import Image

    img = np.asarray(Image.open(shot).convert("RGB"), dtype=float)
    pathlib.Path(shot).unlink()
    assert img.std() > 10.0, "blank canvas"
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    robot_orange = (r > 150) & (r - b > 90) & (g < r - 40)
    assert robot_orange.sum() > 500, "no robot-coloured pixels on the canvas"
