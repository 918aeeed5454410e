"""The playground in a real browser: system Chromium driven by Playwright.

A real ``motionlab serve`` process; the page is used as a person would (select,
drag, hover, upload), and what it shows is compared with the JSON API's
answers and with the library (forward kinematics). Skipped only when no
Chromium is installed (CI installs it, see ``.ci/run``); Playwright never
downloads a browser here.
"""

from __future__ import annotations

import itertools
import json
import shutil
import signal
import subprocess
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pytest

from motionlab.cspace.arm import forward_kinematics
from motionlab.worlds import RRArm, load_world, world_to_dict
from tests.cli_run import command, environment, run

if TYPE_CHECKING:
    from playwright.sync_api import Page

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="no system Chromium installed")

ROOT = Path(__file__).resolve().parents[2]
TIMEOUT_MS = 30_000


@pytest.fixture(scope="module")
def server() -> Iterator[str]:
    proc = subprocess.Popen(
        command("serve", "--port", "0"),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=environment(),
    )
    assert proc.stdout is not None
    line = proc.stdout.readline()
    assert line.startswith("motionlab playground on http://127.0.0.1:"), line
    yield line.split()[3]
    proc.send_signal(signal.SIGINT)
    try:
        proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def post(url: str, path: str, body: dict[str, Any]) -> Any:
    request = urllib.request.Request(
        url + path.lstrip("/"),
        data=json.dumps(body).encode(),
        headers={"Content-Type": "application/json"},
    )
    try:
        with urllib.request.urlopen(request, timeout=60) as response:
            return json.loads(response.read())
    except urllib.error.HTTPError as err:
        return json.loads(err.read())


def get(url: str, path: str) -> Any:
    with urllib.request.urlopen(url + path.lstrip("/"), timeout=60) as response:
        return json.loads(response.read())


def to_screen(page: Any, svg: str, x: float, y: float) -> tuple[float, float]:
    """Client coordinates of SVG user point (x, y) of ``svg`` (a data-testid)."""
    point: list[float] = page.evaluate(
        """([testid, x, y]) => {
            const svg = document.querySelector(`[data-testid="${testid}"]`);
            const p = new DOMPoint(x, y).matrixTransform(svg.getScreenCTM());
            return [p.x, p.y];
        }""",
        [svg, x, y],
    )
    return point[0], point[1]


def circle_centre(page: Any, testid: str) -> tuple[float, float]:
    """World coordinates (y up) of a drawn circle."""
    loc = page.locator(f"[data-testid='{testid}']")
    return float(loc.get_attribute("cx")), -float(loc.get_attribute("cy"))


@dataclass
class Session:
    """An open playground page, the page's errors and console errors, and every response
    of status 400 or more."""

    page: Page
    problems: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)


@contextmanager
def playground(server: str) -> Iterator[Session]:
    """The playground open in system Chromium and ready."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        page = browser.new_page(viewport={"width": 1400, "height": 900})
        page.set_default_timeout(TIMEOUT_MS)
        session = Session(page)
        page.on("pageerror", lambda err: session.problems.append(f"page error: {err}"))
        page.on("console", lambda m: session.problems.append(m.text) if m.type == "error" else None)
        page.on(
            "response",
            lambda r: session.failed.append(f"{r.status} {r.url}") if r.status >= 400 else None,
        )
        page.goto(server)
        page.wait_for_selector("body[data-ready='true']")
        try:
            yield session
        finally:
            browser.close()


def test_playground_end_to_end(server: str, tmp_path: Path) -> None:
    from playwright.sync_api import expect

    with playground(server) as session:
        page = session.page
        length = page.get_by_test_id("length")

        # Problem 2 with Bug2: the length read-out is the API's.
        page.get_by_test_id("example-select").select_option("problem2_polygons")
        world = get(server, "/api/examples/problem2_polygons")["world"]
        expected = post(server, "/api/plan", {"world": world, "planner": "bug2"})
        expect(length).to_have_text(f"{expected['length']:.6f}")
        expect(page.get_by_test_id("obstacle-3")).to_be_visible()
        page.screenshot(path=str(tmp_path / "plan.png"))

        # Switch planner: Bug1's length.
        page.get_by_test_id("planner-select").select_option("bug1")
        bug1 = post(server, "/api/plan", {"world": world, "planner": "bug1"})
        expect(length).to_have_text(f"{bug1['length']:.6f}")
        expect(page.get_by_test_id("status")).to_have_text(bug1["status"])

        # Drag the goal to (19, 2.5): the length becomes the API's for the new goal.
        gx, gy = to_screen(page, "world-canvas", 19, -6)
        tx, ty = to_screen(page, "world-canvas", 19, -2.5)
        page.mouse.move(gx, gy)
        page.mouse.down()
        for k in range(1, 6):
            page.mouse.move(gx + (tx - gx) * k / 5, gy + (ty - gy) * k / 5)
        page.mouse.up()
        goal = circle_centre(page, "goal")
        assert goal[0] == pytest.approx(19, abs=0.05) and goal[1] == pytest.approx(2.5, abs=0.05)
        moved = post(
            server, "/api/plan", {"world": {**world, "goal": list(goal)}, "planner": "bug1"}
        )
        expect(length).to_have_text(f"{moved['length']:.6f}")
        assert f"{moved['length']:.6f}" != f"{bug1['length']:.6f}"

        # Step through the events: the label and the robot follow each event.
        slider = page.get_by_test_id("event-slider")
        events = moved["events"]
        assert slider.get_attribute("max") == str(len(events) - 1)
        for j in (1, len(events) - 1):
            slider.fill(str(j))
            e = events[j]
            expect(page.get_by_test_id("event-label")).to_contain_text(
                f"{j + 1}/{len(events)}: {e['kind']} at ({e['point'][0]:.3f}, {e['point'][1]:.3f})"
            )
            robot = circle_centre(page, "robot")
            assert robot == pytest.approx(tuple(e["point"]), abs=1e-6)
        assert page.locator("[data-testid^='event-'][data-kind='hit']").count() == sum(
            e["kind"] == "hit" for e in events
        )

        # Fields on the disk world: the kappa slider changes the navigation function.
        page.get_by_test_id("example-select").select_option("problem4_disk_world")
        expect(page.get_by_test_id("status")).to_have_text("reached")
        # Drawn from the exact pieces: one SVG arc (or two halves) per arc piece.
        disk = get(server, "/api/examples/problem4_disk_world")["world"]
        circled = post(server, "/api/plan", {"world": disk, "planner": "bug1"})
        expect(length).to_have_text(f"{circled['length']:.6f}")
        arcs = [piece for piece in circled["pieces"] if piece["kind"] == "arc"]
        drawn_arcs = page.get_by_test_id("path").get_attribute("d").count("A")
        assert arcs and len(arcs) <= drawn_arcs <= 2 * len(arcs)
        page.get_by_test_id("tab-fields").click()
        page.get_by_test_id("field-kind").select_option("navigation")
        status = page.get_by_test_id("field-status")
        for kappa in ("2", "8"):
            page.get_by_test_id("kappa-slider").fill(kappa)
            expect(page.get_by_test_id("kappa-value")).to_have_text(kappa)
            field = post(
                server,
                "/api/field",
                {
                    "world": disk,
                    "kind": "navigation",
                    "params": {"kappa": float(kappa)},
                    "resolution": 8,
                    "arrows": 1,
                },
            )
            count = len(field["critical_points"])
            expect(status).to_contain_text(f"{count} critical points", timeout=60_000)
            expect(status).to_contain_text(f"descent: {field['descent']['status']}")
            expect(page.locator("[data-testid^='critical-'][data-kind]")).to_have_count(count)
        expect(page.get_by_test_id("field-image")).to_be_visible()
        page.screenshot(path=str(tmp_path / "fields.png"))

        # C-space of problem 1: hovering the torus poses the arm (forward kinematics).
        page.get_by_test_id("example-select").select_option("problem1_rr_arm")
        expect(page.get_by_test_id("cspace-status")).to_contain_text(
            "3 free components", timeout=60_000
        )
        arm = RRArm(base=(0.0, 0.0), links=(1.0, 1.2))
        poses = []
        for q in ((1.0, 2.0), (4.0, 0.5)):
            page.mouse.move(*to_screen(page, "torus-canvas", q[0], -q[1]))
            expect(page.get_by_test_id("config")).to_contain_text(f"q1 = {q[0]:.2f}", timeout=5000)
            shown = circle_centre(page, "torus-q")
            assert shown == pytest.approx(q, abs=0.02)
            drawn = page.get_by_test_id("arm-pose").get_attribute("points")
            joints = np.array([[float(v) for v in pt.split(",")] for pt in drawn.split()])
            joints[:, 1] *= -1
            np.testing.assert_allclose(joints, forward_kinematics(arm, shown), atol=1e-9)
            poses.append(joints)
        assert not np.allclose(poses[0], poses[1])

        # Dragging the tip moves the configuration: inverse kinematics, tip on target,
        # the elbow on the side chosen, the other elbow marked on the torus too.
        tip = circle_centre(page, "arm-tip")
        target = (-1.2, 1.1)
        page.mouse.move(*to_screen(page, "arm-canvas", tip[0], -tip[1]))
        page.mouse.down()
        page.mouse.move(*to_screen(page, "arm-canvas", target[0], -target[1]), steps=4)
        page.mouse.up()
        dragged = circle_centre(page, "torus-q")
        np.testing.assert_allclose(forward_kinematics(arm, dragged)[2], target, atol=2e-2)
        both = [circle_centre(page, f"ik-{side}") for side in ("up", "down")]
        for q in both:
            np.testing.assert_allclose(forward_kinematics(arm, q)[2], target, atol=2e-2)
        assert not np.allclose(both[0], both[1])
        page.screenshot(path=str(tmp_path / "cspace.png"))

        # Upload a bad world: the library's message, and the last result stays.
        page.get_by_test_id("tab-plan").click()
        page.get_by_test_id("example-select").select_option("problem2_polygons")
        expect(length).to_have_text(f"{bug1['length']:.6f}")
        bad = tmp_path / "overlap.yaml"
        bad.write_text(
            "start: [-9, 0]\ngoal: [9, 0]\nobstacles:\n"
            "  - {circle: {center: [0, 0], radius: 2}}\n"
            "  - {circle: {center: [1, 0], radius: 2}}\n",
            encoding="utf-8",
        )
        message = post(server, "/api/check", {"world": bad.read_text(encoding="utf-8")})["error"]
        page.get_by_test_id("upload").set_input_files(str(bad))
        expect(page.get_by_test_id("error")).to_have_text(message)
        expect(length).to_have_text(f"{bug1['length']:.6f}")
        page.screenshot(path=str(tmp_path / "bad-upload.png"))

        # Add an obstacle, then delete it: the world and the length come back.
        page.get_by_test_id("add-circle").click()
        expect(page.get_by_test_id("obstacle-4")).to_be_visible()
        page.get_by_test_id("delete-obstacle").click()
        expect(page.get_by_test_id("obstacle-4")).to_have_count(0)
        expect(length).to_have_text(f"{bug1['length']:.6f}")
        expect(page.get_by_test_id("error")).to_be_hidden()

        # Download the world: a file `motionlab check` accepts, the same world.
        with page.expect_download() as download:
            page.get_by_test_id("download").click()
        saved = tmp_path / "downloaded.yaml"
        download.value.save_as(saved)
        checked = run("check", str(saved), timeout=60)
        assert checked.returncode == 0, checked.stderr
        assert world_to_dict(load_world(saved)) == world_to_dict(
            load_world(ROOT / "examples" / "problem2_polygons.yaml")
        )

    # The only failed request is the bad upload's check (a 400 the browser logs).
    assert session.failed == [f"400 {server}api/check"], session.failed
    assert all("status of 400" in text for text in session.problems), session.problems
    assert len(session.problems) <= 1, session.problems
    for name in ("plan", "fields", "cspace"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000


def point_along(pieces: tuple[Any, ...], s: float) -> np.ndarray:
    """The point at arc length ``s`` along exact pieces (the library's own, not the page's)."""
    for piece in pieces:
        if s <= piece.length or piece is pieces[-1]:
            return np.asarray(piece.point_at(min(s, piece.length)), dtype=float)
        s -= piece.length
    raise AssertionError("no pieces")


def test_compare_four_planners_and_animate_along_the_exact_path(server: str) -> None:
    from playwright.sync_api import expect

    import motionlab as ml

    world = ml.default_world()
    data = world_to_dict(world)
    optimum = post(server, "/api/plan", {"world": data, "planner": "shortest"})
    with playground(server) as session:
        page = session.page
        # Four planners side by side; a fifth cannot be ticked.
        chosen = ("bug1", "bug2", "tangent-bug", "potential")
        for name in chosen:
            page.get_by_test_id(f"compare-{name}").check()
        expect(page.get_by_test_id("compare-navigation")).to_be_disabled()
        for name in chosen:
            api = post(server, "/api/plan", {"world": data, "planner": name})
            row = page.get_by_test_id(f"compare-row-{name}").locator("td")
            expect(row.nth(1)).to_have_text(api["status"])
            expect(row.nth(2)).to_have_text(f"{api['length']:.3f}")
            ratio = api["length"] / optimum["length"] if api["status"] == "reached" else None
            expect(row.nth(3)).to_have_text("–" if ratio is None else f"{ratio:.3f}")
            expect(row.nth(4)).to_have_text(str(api["steps"]))
        page.get_by_test_id("compare-bug1").uncheck()
        expect(page.get_by_test_id("compare-navigation")).to_be_enabled()
        expect(page.get_by_test_id("compare-row-bug1")).to_have_count(0)

        # The animation slider puts the robot at that fraction of the exact path's length.
        page.get_by_test_id("planner-select").select_option("bug2")
        bug2 = ml.plan("bug2", world)
        expect(page.get_by_test_id("length")).to_have_text(f"{bug2.length:.6f}")
        slider = page.get_by_test_id("anim-slider")
        for permille in (250, 500, 900):
            slider.fill(str(permille))
            expected = point_along(bug2.pieces, permille / 1000 * bug2.length)
            np.testing.assert_allclose(circle_centre(page, "robot"), expected, atol=1e-6)

        # Play runs to the goal and stops there.
        play = page.get_by_test_id("play")
        play.click()
        expect(play).to_have_text("❚❚ pause")
        expect(play).to_have_text("▶ play", timeout=20_000)
        np.testing.assert_allclose(circle_centre(page, "robot"), world.goal, atol=1e-6)
        assert slider.input_value() == "1000"
    assert session.problems == [], session.problems


def test_pasted_world_components_and_the_torus_path_played_in_both_views(server: str) -> None:
    from playwright.sync_api import expect

    arm_world = get(server, "/api/examples/problem1_rr_arm")["world"]
    # the page asks for a 128 x 128 raster
    api = post(server, "/api/cspace", {"world": arm_world, "resolution": 128})
    with playground(server) as session:
        page = session.page
        # A pasted world file is the world planned on.
        text = (
            "start: [-9, 0]\ngoal: [9, 1]\nobstacles:\n  - {circle: {center: [0, 0], radius: 2}}\n"
        )
        page.get_by_test_id("paste-toggle").click()
        page.get_by_test_id("paste").fill(text)
        page.get_by_test_id("paste-load").click()
        planner = page.get_by_test_id("planner-select").input_value()
        pasted = post(server, "/api/plan", {"world": text, "planner": planner})
        expect(page.get_by_test_id("length")).to_have_text(f"{pasted['length']:.6f}")
        assert circle_centre(page, "goal") == pytest.approx((9.0, 1.0))

        # The arm world: every component listed with the API's cells and representative.
        page.get_by_test_id("example-select").select_option("problem1_rr_arm")
        page.get_by_test_id("tab-cspace").click()
        expect(page.get_by_test_id("cspace-status")).to_contain_text(
            f"{len(api['components'])} free components", timeout=60_000
        )
        for c in api["components"]:
            rep = c["representative"]
            expect(page.get_by_test_id(f"component-{c['id']}")).to_have_text(
                f"component {c['id']}: {c['cells']} cells, "
                f"representative ({rep[0]:.3f}, {rep[1]:.3f})"
            )

        # Playing the torus path moves the configuration along it, in both views, to its end.
        configurations = np.array(api["path"]["configurations"])
        arm = RRArm(base=(0.0, 0.0), links=(1.0, 1.2))
        page.get_by_test_id("torus-play").click()
        page.wait_for_timeout(1500)
        # both coordinates in one read: the animation runs on between two reads
        midway = np.array(
            page.evaluate(
                """() => {
                    const c = document.querySelector("[data-testid='torus-q']");
                    return [Number(c.getAttribute("cx")), -Number(c.getAttribute("cy"))];
                }"""
            )
        )
        # drawn on the flat torus [0, 2 pi)^2; the path's configurations are unwrapped
        shifts = 2 * np.pi * np.array([[i, j] for i in (-1, 0, 1) for j in (-1, 0, 1)])
        gaps = [
            distance_to_segment(midway + shift, a, b)
            for shift in shifts
            for a, b in itertools.pairwise(configurations)
        ]
        assert min(gaps) < 1e-6
        for ends in (configurations[0], configurations[-1]):
            assert not np.allclose(midway, np.mod(ends, 2 * np.pi), atol=1e-3)
        page.wait_for_timeout(4000)
        end = circle_centre(page, "torus-q")
        np.testing.assert_allclose(end, np.mod(configurations[-1], 2 * np.pi), atol=1e-9)
        drawn = page.get_by_test_id("arm-pose").get_attribute("points")
        joints = np.array([[float(v) for v in pt.split(",")] for pt in drawn.split()])
        joints[:, 1] *= -1
        np.testing.assert_allclose(joints, forward_kinematics(arm, end), atol=1e-9)
    assert session.problems == [], session.problems


def distance_to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Euclidean distance from ``p`` to the segment ``ab`` (configurations unwrapped)."""
    d = b - a
    t = 0.0 if not d.any() else float(np.clip(np.dot(p - a, d) / np.dot(d, d), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * d)))
