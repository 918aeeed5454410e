"""Jupyter pictures (``motionlab.plotting.notebook``): each data class shows itself as SVG."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import motionlab as ml
from motionlab.plotting.notebook import plan_svg, world_svg

SVG = "{http://www.w3.org/2000/svg}"


def test_repr_svg_of_the_data_classes(examples_dir) -> None:
    from motionlab.cspace.raster import cspace_map
    from motionlab.fields.navigation import navigation_function
    from motionlab.fields.potential import PotentialField
    from motionlab.fields.star.star_navigation import star_navigation_function

    world = ml.default_world()
    star_world = ml.World(
        (ml.Polygon([[3, 1], [5, 2.5], [3, 4]]), ml.Circle((6.5, 3.5), 0.8)),
        ml.BoxBoundary([0, 0], [10, 6]),
        (1.5, 3),
        (9, 2),
    )
    objects = [
        world,
        ml.plan("bug1", world),
        cspace_map(ml.load_world(examples_dir / "problem1_rr_arm.yaml"), resolution=32),
        PotentialField.from_world(ml.load_world(examples_dir / "problem3_potential.yaml")),
        navigation_function(ml.load_world(examples_dir / "problem4_2_1.yaml"), 2.0),
        star_navigation_function(star_world, resolution=40),
    ]
    for obj in objects:
        svg = obj._repr_svg_()
        root = ET.fromstring(svg.encode())
        assert root.tag.endswith("svg")
        # Drawn content, not an empty canvas.
        assert len(list(root.iter(SVG + "path"))) > 5, type(obj)


def test_the_world_picture_is_titled_and_the_plan_marks_its_ends() -> None:
    world = ml.World(name="titled world")
    assert "titled world" in world_svg(world)
    result = ml.plan("bug2", ml.default_world())
    root = ET.fromstring(plan_svg(result).encode())
    # the start (a circle marker) and the end (a square marker) are drawn as marker paths
    markers = [g for g in root.iter(SVG + "g") if (g.get("id") or "").startswith("line2d")]
    assert len(markers) >= 3  # the path and the two end markers
