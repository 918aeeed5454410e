"""The playground's JSON API against the command line and the library it wraps.

Every endpoint's answer is compared with an independent route to the same
numbers: the real ``motionlab`` command (``plan --json``, ``field
--critical-points --json``, ``cspace --json``, ``check``), or the library's
own functions evaluated here. Every kind of bad input and every budget gets a
400 whose message is the library's (or names the limit).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from starlette.testclient import TestClient

import motionlab as ml
from motionlab.cspace.raster import cspace_map
from motionlab.errors import MotionlabError
from motionlab.fields.potential import PotentialField
from motionlab.planners.registry import PLANNERS, WORKSPACE_PLANNERS, get_planner
from motionlab.serve import CONTENT_SECURITY_POLICY, Limits, create_app
from motionlab.worlds import default_world, load_world, world_from_dict, world_to_dict
from tests.cli_run import run
from tests.fields.star.out_of_reach import COMB

from .test_compute import decode

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


# The time budget has tests of its own (a small limit); the others run with a
# limit no loaded CI machine reaches, so that none of them times a computation.
UNTIMED = Limits(time_limit_s=600.0)


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    with TestClient(create_app(workers=1, limits=UNTIMED)) as c:
        yield c


def world_of(name: str) -> dict[str, Any]:
    data: dict[str, Any] = world_to_dict(load_world(EXAMPLES / f"{name}.yaml"))
    return data


def default() -> dict[str, Any]:
    data: dict[str, Any] = json.loads(json.dumps(world_to_dict(default_world())))
    return data


def error_of(response: Any) -> str:
    assert response.status_code == 400, response.text
    body = response.json()
    assert set(body) == {"error"}
    assert "\n" not in body["error"] and "Traceback" not in body["error"]
    message: str = body["error"]
    return message


def library_message(data: object) -> str:
    with pytest.raises(MotionlabError) as err:
        world_from_dict(data)
    return f"world: {err.value}"


def without_time(result: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in result.items() if k != "elapsed_s"}


# ------------------------------------------------------------------ static files


def test_page_and_script_with_csp(client: TestClient) -> None:
    page = client.get("/")
    assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
    assert page.headers["content-security-policy"] == CONTENT_SECURITY_POLICY
    assert "script-src 'self'" in CONTENT_SECURITY_POLICY
    assert "default-src 'none'" in CONTENT_SECURITY_POLICY
    assert 'data-testid="world-canvas"' in page.text
    script = client.get("/static/app.js")
    assert script.status_code == 200 and "javascript" in script.headers["content-type"]
    assert script.headers["content-security-policy"] == CONTENT_SECURITY_POLICY
    assert client.get("/static/style.css").status_code == 200


@pytest.mark.parametrize(
    "path",
    [
        "/static/../pyproject.toml",
        "/static/%2e%2e/%2e%2e/pyproject.toml",
        "/static/..%2F..%2Fpyproject.toml",
        "/static//etc/passwd",
        "/static/%2Fetc%2Fpasswd",
        "/static/index.html",
        "/static/",
        "/api/examples/../../pyproject",
        "/api/examples/%2e%2e%2Fcli%2F__init__",
        "/api/examples//etc/passwd",
        "/api/examples/problem2_polygons.yaml",
        "/etc/passwd",
        "/src/motionlab/serve/app.py",
    ],
)
def test_no_request_path_reaches_the_file_system(client: TestClient, path: str) -> None:
    assert client.get(path).status_code == 404


# ------------------------------------------------------------------ planners and examples


def test_planners_are_the_registry_with_real_options(client: TestClient) -> None:
    specs = client.get("/api/planners").json()
    # Exactly the registry's specs, as the command line lists them; the page keeps the
    # point robot's planners for its selector (the torus path is the C-space view's).
    assert specs == json.loads(run("planners", "--json").stdout)
    assert [s["name"] for s in specs] == list(PLANNERS)
    assert [s["name"] for s in specs if s["space"] == "workspace"] == list(WORKSPACE_PLANNERS)
    import inspect

    for spec in specs:
        assert set(spec) >= {"name", "summary", "budget_unit", "reference", "options"}
        keywords = inspect.signature(get_planner(spec["name"])).parameters
        for option in spec["options"]:
            assert option["name"] in keywords, (spec["name"], option["name"])
            assert set(option) >= {"name", "type", "default", "help"}


def test_examples_are_the_shipped_files(client: TestClient) -> None:
    listed = client.get("/api/examples").json()
    assert sorted(e["name"] for e in listed) == sorted(p.stem for p in EXAMPLES.glob("*.yaml"))
    for entry in listed:
        one = client.get(f"/api/examples/{entry['name']}").json()
        path = EXAMPLES / f"{entry['name']}.yaml"
        assert one["world"] == json.loads(json.dumps(world_to_dict(load_world(path))))
        assert one["yaml"] == path.read_text(encoding="utf-8")
        assert entry["arm"] == ("arm" in one["world"])
    assert client.get("/api/examples/nothing_here").status_code == 404


def test_initial_world_is_the_default(client: TestClient) -> None:
    assert client.get("/api/world").json() == default()


# ------------------------------------------------------------------ check


@pytest.mark.parametrize("name", ["problem2_polygons", "problem1_rr_arm", "problem3_potential"])
def test_check_says_what_motionlab_check_says(
    client: TestClient, name: str, tmp_path: Path
) -> None:
    path = EXAMPLES / f"{name}.yaml"
    cli = run("check", str(path))
    assert cli.returncode == 0
    for world in (path.read_text(encoding="utf-8"), world_of(name)):
        body = client.post("/api/check", json={"world": world}).json()
        assert body["valid"] is True
        assert cli.stdout.strip() == f"{path}: {body['summary']}"
    # The YAML it returns is a world file that `motionlab check` accepts, the same world.
    saved = tmp_path / "downloaded.yaml"
    saved.write_text(body["yaml"], encoding="utf-8")
    assert run("check", str(saved)).returncode == 0
    assert world_to_dict(load_world(saved)) == world_to_dict(load_world(path))


OVERLAP = {
    "boundary": {"circle": {"center": [0, 0], "radius": 10}},
    "start": [-9, 0],
    "goal": [9, 0],
    "obstacles": [
        {"circle": {"center": [0, 0], "radius": 2}},
        {"circle": {"center": [1, 0], "radius": 2}},
    ],
}
START_INSIDE = {**OVERLAP, "start": [0.5, 0.5], "obstacles": OVERLAP["obstacles"][:1]}
BAD_WORLDS = [
    OVERLAP,
    START_INSIDE,
    {"obstacles": [{"circle": {"center": [0, 0], "radius": -1}}]},
    {"obstacles": [{"polygon": [[0, 0], [1, 1], [1, 0], [0, 1]]}]},
    {"obstacles": [{"circel": {"center": [0, 0], "radius": 1}}]},
    {"bondary": {"circle": {"radius": 1}}},
    {"obstacles": "many"},
    [1, 2, 3],
]


@pytest.mark.parametrize("world", BAD_WORLDS)
def test_check_bad_world_is_the_library_message(client: TestClient, world: object) -> None:
    expected = library_message(world)
    assert error_of(client.post("/api/check", json={"world": world})) == expected
    # The same world as pasted YAML text gives the same message.
    text = yaml.safe_dump(world)
    assert error_of(client.post("/api/check", json={"world": text})) == expected


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        ({"world": "obstacles: [\n"}, "world: not valid YAML"),
        ({"world": "   "}, "world: file is empty"),
        ({"world": "!!python/object/apply:os.system ['true']"}, "world: not valid YAML"),
        ({}, "world: missing"),
    ],
)
def test_check_unparsable_text(client: TestClient, body: dict[str, Any], expected: str) -> None:
    assert error_of(client.post("/api/check", json=body)).startswith(expected)


def test_check_arm_start_in_collision(client: TestClient) -> None:
    world = world_of("problem1_rr_arm")
    world["arm"]["start"] = [5.46, 0.0]
    message = error_of(client.post("/api/check", json={"world": world}))
    assert message.startswith("world: arm.start") and "collides" in message


@pytest.mark.parametrize(
    ("content", "expected"),
    [(b"{not json", "body: not valid JSON"), (b"[1, 2]", "body: expected a JSON object")],
)
def test_body_not_a_json_object(client: TestClient, content: bytes, expected: str) -> None:
    for endpoint in ("check", "plan", "field", "cspace"):
        response = client.post(f"/api/{endpoint}", content=content)
        assert error_of(response) == expected


# ------------------------------------------------------------------ plan


@pytest.mark.parametrize(
    ("name", "planner", "options", "flags"),
    [
        (None, "bug2", {}, []),
        ("problem2_polygons", "bug2", {"turn": "right"}, ["--turn", "right"]),
        ("problem2_polygons", "bug1", {}, []),
        ("problem2_polygons", "tangent-bug", {"sensor_range": "inf"}, ["--sensor-range", "inf"]),
        ("problem3_potential", "potential", {}, []),
        (None, "navigation", {"kappa": 4}, ["--kappa", "4"]),
        ("problem2_polygons", "shortest", {}, []),
    ],
)
def test_plan_is_exactly_plan_json(
    client: TestClient, name: str | None, planner: str, options: dict[str, Any], flags: list[str]
) -> None:
    world = default() if name is None else world_of(name)
    files = [] if name is None else [str(EXAMPLES / f"{name}.yaml")]
    cli = run("plan", *files, "--planner", planner, *flags, "--json")
    assert cli.returncode in (0, 1), cli.stderr
    body = client.post("/api/plan", json={"world": world, "planner": planner, "options": options})
    assert body.status_code == 200, body.text
    assert without_time(body.json()) == without_time(json.loads(cli.stdout))


def test_plan_length_changes_with_the_goal(client: TestClient) -> None:
    world = world_of("problem2_polygons")
    first = client.post("/api/plan", json={"world": world, "planner": "bug2"}).json()
    world["goal"] = [19.0, 2.0]
    second = client.post("/api/plan", json={"world": world, "planner": "bug2"}).json()
    assert second["path"][-1] == pytest.approx([19.0, 2.0])
    assert not math.isclose(first["length"], second["length"])


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        ({"planner": "bug3"}, "planner: unknown planner 'bug3' (allowed: bug1, bug2"),
        ({"planner": 3}, "planner: expected a planner name, got 3"),
        ({"planner": "bug2", "options": {"sensor_range": 1}}, "options.sensor_range: not an"),
        (
            {"planner": "bug2", "options": {"turn": "up"}},
            "options.turn: expected one of 'left', 'right', got 'up'",
        ),
        (
            {"planner": "bug2", "options": {"max_steps": 0}},
            "options.max_steps: must be a whole number >= 1, got 0",
        ),
        ({"planner": "bug2", "options": {"max_steps": 2.5}}, "options.max_steps: expected a whole"),
        (
            {"planner": "bug2", "options": {"max_steps": "x"}},
            "options.max_steps: expected a whole number >= 1, got 'x'",
        ),
        ({"planner": "bug2", "options": [1]}, "options: expected a mapping"),
        (
            {"planner": "navigation", "options": {"kappa": 0.5}},
            "options.kappa: must be a number from 1 to 1e+06",
        ),
        ({"planner": "tangent-bug", "options": {"sensor_range": -1}}, "options.sensor_range: mu"),
    ],
)
def test_plan_bad_options(client: TestClient, body: dict[str, Any], expected: str) -> None:
    message = error_of(client.post("/api/plan", json={"world": default(), **body}))
    assert message.startswith(expected)


def test_plan_bad_worlds(client: TestClient) -> None:
    for world in BAD_WORLDS:
        response = client.post("/api/plan", json={"world": world, "planner": "bug2"})
        assert error_of(response) == library_message(world)
    no_goal = {k: v for k, v in default().items() if k != "goal"}
    message = error_of(client.post("/api/plan", json={"world": no_goal, "planner": "bug2"}))
    assert message.startswith("world: goal:")
    # A polygon world is planned through the star-world construction now; a comb-shaped
    # boundary is out of its reach (not star-shaped), with the library's message.
    comb = {
        "boundary": {"polygon": [list(v) for v in COMB]},
        "start": [0.5, 0.5],
        "goal": [4.5, 2.5],
    }
    message = error_of(client.post("/api/plan", json={"world": comb, "planner": "navigation"}))
    assert message.startswith("boundary: not star-shaped")


# ------------------------------------------------------------------ field


def test_field_grid_gradient_descent_and_critical_points(client: TestClient) -> None:
    path = EXAMPLES / "problem3_potential.yaml"
    world = world_of("problem3_potential")
    n = 41
    region = [-2.0, -3.0, 7.0, 3.0]
    body = client.post(
        "/api/field", json={"world": world, "resolution": n, "region": region, "arrows": 7}
    ).json()
    assert body["region"] == region and body["resolution"] == n
    # values[iy * n + ix] is the potential at (x[ix], y[iy]), null in obstacles.
    pot = PotentialField.from_world(load_world(path))
    xs, ys = np.linspace(-2, 7, n), np.linspace(-3, 3, n)
    ix, iy = np.meshgrid(np.arange(n), np.arange(n))
    points = np.stack([xs[ix], ys[iy]], axis=-1).reshape(-1, 2)
    inside = np.hypot(points[:, 0] - 2, points[:, 1]) <= 1
    got = np.array([np.nan if v is None else v for v in body["values"]])
    assert np.array_equal(np.isnan(got), inside)
    np.testing.assert_allclose(got[~inside], pot.value(points[~inside]), rtol=1e-6)
    # Arrows point down the gradient (central differences, independent of the analytic one).
    arrows = np.array(body["gradient"]["points"])
    directions = np.array(body["gradient"]["directions"])
    hx, hy = np.array([1e-6, 0.0]), np.array([0.0, 1e-6])
    fd = np.stack(
        [
            (pot.value(arrows + hx) - pot.value(arrows - hx)) / 2e-6,
            (pot.value(arrows + hy) - pot.value(arrows - hy)) / 2e-6,
        ],
        axis=-1,
    )
    np.testing.assert_allclose(np.linalg.norm(directions, axis=1), 1, atol=1e-9)
    cosine = np.sum(directions * -fd, axis=1) / np.linalg.norm(fd, axis=1)
    assert np.all(cosine > 1 - 1e-5)
    cli = run("field", str(path), "--kind", "potential", "--critical-points", "--json")
    cli_points = json.loads(cli.stdout)
    # Default region (the CLI's) for the critical points: ask again without a region.
    full = client.post("/api/field", json={"world": world, "resolution": 8}).json()
    assert full["critical_points"] == cli_points
    assert any(c["kind"] == "saddle" and abs(c["point"][0] - 3.6823) < 1e-3 for c in cli_points)
    descent = run("plan", str(path), "--planner", "potential", "--json")
    assert without_time(full["descent"]) == without_time(json.loads(descent.stdout))
    grid_only = client.post("/api/field", json={"world": world, "resolution": 8, "critical": False})
    assert grid_only.json()["critical_points"] is None


def test_field_navigation_kappa_and_morse(client: TestClient) -> None:
    world = default()
    for kappa in (2, 8):
        body = client.post(
            "/api/field",
            json={
                "world": world,
                "kind": "navigation",
                "params": {"kappa": kappa},
                "resolution": 8,
            },
        ).json()
        assert body["params"] == {"kappa": kappa}
        cli = run("field", "--kind", "navigation", "--kappa", str(kappa), "--critical-points")
        assert cli.returncode == 0
        count = {k: sum(c["kind"] == k for c in body["critical_points"]) for k in CRITICAL_KINDS}
        # Morse relation on a sphere world with 3 obstacles: min - saddle + max = 1 - 3.
        assert count["minimum"] - count["saddle"] + count["maximum"] == -2
        assert len(body["critical_points"]) == len(cli.stdout.strip().splitlines()) - 1


CRITICAL_KINDS = ("minimum", "saddle", "maximum")


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        ({"kind": "magnetic"}, "kind: unknown field 'magnetic' (allowed: potential, navigation)"),
        ({"params": {"kappa": 2}}, "params.kappa: not a parameter of kind 'potential'"),
        ({"params": [1]}, "params: expected a mapping"),
        ({"params": {"zeta": -1}}, "options.zeta: must be a number from 1e-06 to 1e+06, got -1"),
        ({"kind": "navigation", "params": {"kappa": "auto"}}, "params.kappa: the field needs"),
        (
            {"kind": "navigation", "params": {"kappa": 0}},
            "options.kappa: must be a number from 1 to 1e+06, got 0",
        ),
        ({"region": [0, 1, 2]}, "region: expected 4 numbers (xmin, ymin, xmax, ymax)"),
        ({"region": [1, 0, 0, 1]}, "region: need xmin < xmax"),
        ({"resolution": 1}, "resolution: must be >= 2"),
        ({"resolution": 10.5}, "resolution: expected a whole number"),
        ({"resolution": "many"}, "resolution: expected a whole number"),
        ({"critical": "yes"}, "critical: expected true or false"),
    ],
)
def test_field_bad_input(client: TestClient, body: dict[str, Any], expected: str) -> None:
    message = error_of(client.post("/api/field", json={"world": default(), **body}))
    assert message.startswith(expected)


def test_field_navigation_on_a_polygon_world_is_its_star_world_function(
    client: TestClient,
) -> None:
    world = world_of("problem2_polygons")
    n = 12
    body = client.post(
        "/api/field", json={"world": world, "kind": "navigation", "resolution": n}
    ).json()
    assert body["params"]["kappa"] == 8.0 and body["params"]["lam"] == 128.0
    assert body["params"]["certificate"]["holds"] is True
    kinds = [c["kind"] for c in body["critical_points"]]
    # The Morse relation of a navigation function with 4 obstacles.
    assert (kinds.count("minimum"), kinds.count("saddle"), kinds.count("maximum")) == (1, 4, 0)
    assert body["descent"]["status"] == "reached"
    fld = ml.field("navigation", load_world(EXAMPLES / "problem2_polygons.yaml"))
    box = body["region"]
    grid = np.stack(
        np.meshgrid(np.linspace(box[0], box[2], n), np.linspace(box[1], box[3], n)), axis=-1
    )
    expected = fld.value(grid)
    got = np.array([np.nan if v is None else v for v in body["values"]]).reshape(n, n)
    free = ~np.isnan(got)
    assert free.sum() > n * n // 2
    np.testing.assert_allclose(got[free], expected[free], rtol=2**-23)


def test_field_navigation_out_of_the_star_method_s_reach_is_a_400(client: TestClient) -> None:
    world = world_of("problem2_polygons")
    del world["boundary"]
    message = error_of(client.post("/api/field", json={"world": world, "kind": "navigation"}))
    assert "boundary" in message


# ------------------------------------------------------------------ cspace


def test_cspace_is_cspace_json_with_the_raster_and_path(client: TestClient) -> None:
    path = EXAMPLES / "problem1_rr_arm.yaml"
    n = 64
    body = client.post(
        "/api/cspace", json={"world": path.read_text(encoding="utf-8"), "resolution": n}
    ).json()
    cli = json.loads(run("cspace", str(path), "--resolution", str(n), "--path", "--json").stdout)
    for key in ("resolution", "free_fraction", "components", "obstacles"):
        assert body[key] == cli[key]
    assert body["path"] == cli["path"]
    cmap = cspace_map(load_world(path), n)
    labels = decode(body["labels"], n * n).reshape(n, n)
    assert np.array_equal(labels, cmap.labels)
    owner = decode(body["owner"], n * n).reshape(n, n)
    assert np.array_equal(owner > 0, cmap.occupied)
    for j, wall_mask in enumerate(cmap.masks):
        # The owner is a wall whose C-obstacle holds the cell, the first one listed.
        assert np.all(wall_mask[owner == j + 1])
        earlier = cmap.masks[:j].any(axis=0) if j else np.zeros_like(wall_mask)
        assert np.array_equal(owner == j + 1, wall_mask & ~earlier)
    assert body["arm"] == {
        "base": [0.0, 0.0],
        "links": [1.0, 1.2],
        "start": [1.2, 0.6],
        "goal": [5.8, 1.0],
    }
    no_path = client.post("/api/cspace", json={"world": world_of("problem1_rr_arm"), "path": False})
    assert no_path.json()["path"] is None


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        ({"resolution": 3}, "resolution: must be >= 4"),
        ({"resolution": True}, "resolution: expected a whole number"),
        ({"path": 1}, "path: expected true or false"),
    ],
)
def test_cspace_bad_input(client: TestClient, body: dict[str, Any], expected: str) -> None:
    world = world_of("problem1_rr_arm")
    message = error_of(client.post("/api/cspace", json={"world": world, **body}))
    assert message.startswith(expected)


def test_cspace_needs_an_arm(client: TestClient) -> None:
    message = error_of(client.post("/api/cspace", json={"world": default()}))
    cli = run("cspace", "--resolution", "16")
    assert cli.returncode == 2
    assert cli.stderr.strip() == f"motionlab: error: {message}"


# ------------------------------------------------------------------ budgets


SMALL = Limits(
    max_body_bytes=4000,
    max_obstacles=3,
    max_vertices=10,
    max_field_resolution=20,
    max_arrows=5,
    max_cspace_resolution=32,
    max_steps=50,
)


@pytest.fixture(scope="module")
def small() -> Iterator[TestClient]:
    with TestClient(create_app(limits=SMALL, workers=1)) as c:
        yield c


def circles(k: int) -> dict[str, Any]:
    return {
        "start": [-1, 0],
        "goal": [4 * k + 1, 0],
        "obstacles": [{"circle": {"center": [4 * i + 1.5, 0], "radius": 1}} for i in range(k)],
    }


def test_budget_obstacles(small: TestClient) -> None:
    for endpoint in ("check", "plan", "field", "cspace"):
        body = {"world": circles(4), "planner": "bug2", "resolution": 8, "arrows": 2}
        message = error_of(small.post(f"/api/{endpoint}", json=body))
        assert message == "budget: obstacles: 4 exceeds the limit of 3 per request"
    assert small.post("/api/plan", json={"world": circles(3), "planner": "bug2"}).status_code == 200


def test_budget_vertices(small: TestClient) -> None:
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    world = {
        "boundary": {"polygon": [[-5, -5], [5, -5], [5, 5], [-5, 5]]},
        "obstacles": [{"polygon": square}, {"polygon": [[x + 2, y] for x, y in square]}],
    }
    message = error_of(small.post("/api/check", json={"world": world}))
    assert message == "budget: vertices: 12 exceeds the limit of 10 per request"
    world["obstacles"] = world["obstacles"][:1]
    assert small.post("/api/check", json={"world": world}).status_code == 200
    holes = {"obstacles": [{"polygon": {"shell": square, "holes": [square, square]}}]}
    message = error_of(small.post("/api/check", json={"world": yaml.safe_dump(holes)}))
    assert message == "budget: vertices: 12 exceeds the limit of 10 per request"


def test_budget_body_size(small: TestClient) -> None:
    big = {"world": {"name": "x" * 5000}}
    message = error_of(small.post("/api/check", json=big))
    assert message.startswith("budget: body bytes:") and "limit of 4000" in message

    def chunks() -> Iterator[bytes]:
        yield b'{"world": "'
        for _ in range(10):
            yield b"x" * 1000
        yield b'"}'

    message = error_of(small.post("/api/check", content=chunks()))
    assert message.startswith("budget: body bytes:") and "limit of 4000" in message


@pytest.mark.parametrize(
    ("endpoint", "body", "expected"),
    [
        ("field", {"resolution": 21}, "budget: resolution: 21 exceeds the limit of 20"),
        ("field", {"arrows": 6, "resolution": 8}, "budget: arrows: 6 exceeds the limit of 5"),
        ("cspace", {"resolution": 33}, "budget: resolution: 33 exceeds the limit of 32"),
        ("plan", {"options": {"max_steps": 51}}, "budget: max_steps: 51 exceeds the limit of 50"),
    ],
)
def test_budget_sizes(
    small: TestClient, endpoint: str, body: dict[str, Any], expected: str
) -> None:
    world = world_of("problem1_rr_arm") if endpoint == "cspace" else default()
    message = error_of(
        small.post(f"/api/{endpoint}", json={"world": world, "planner": "bug2", **body})
    )
    assert message.startswith(expected)


def test_budget_time_limit_and_recovery() -> None:
    limits = Limits(time_limit_s=0.5)
    with TestClient(create_app(limits=limits, workers=1)) as c:
        pool = c.app.state.pool  # type: ignore[attr-defined]
        first = pool._all[0].process
        slow = {"world": world_of("problem1_rr_arm"), "resolution": 512}
        message = error_of(c.post("/api/cspace", json=slow))
        assert message == "budget: time limit: the computation ran past 0.5 s"
        assert not first.is_alive()
        # The killed worker is replaced: the next request is answered.
        quick = c.post("/api/check", json={"world": default()})
        assert quick.status_code == 200 and quick.json()["valid"] is True


def test_option_text_from_a_form_field_is_read_as_the_command_line_reads_it(
    client: TestClient,
) -> None:
    # The page sends what its text fields hold: "inf", "auto", "2".
    body = {"world": default(), "planner": "tangent-bug", "options": {"sensor_range": "inf"}}
    got = client.post("/api/plan", json=body).json()
    cli = run("plan", "--planner", "tangent-bug", "--sensor-range", "inf", "--json")
    assert without_time(got) == without_time(json.loads(cli.stdout))
    assert got["params"]["sensor_range"] == "inf"
    nav = {"world": default(), "planner": "navigation", "options": {"kappa": "auto"}}
    auto = client.post("/api/plan", json=nav).json()
    cli = run("plan", "--planner", "navigation", "--kappa", "auto", "--json")
    assert without_time(auto) == without_time(json.loads(cli.stdout))
