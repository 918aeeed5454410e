"""Trees of stars: problem 2's U decomposed, and the purge's defining properties."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motionlab.errors import ParameterError
from motionlab.fields.star.beta import kernel_center
from motionlab.fields.star.star_map import saturation_lengths
from motionlab.fields.star.star_navigation import star_walls
from motionlab.fields.star.trees import decompose, explicit_tree
from motionlab.worlds import load_world

U = np.array(
    [[11, 3], [15, 3], [15, 9], [11, 9], [11, 7.5], [13.5, 7.5], [13.5, 4.5], [11, 4.5]], float
)
WORLD = load_world("examples/problem2_polygons.yaml")


def test_u_is_a_tree_of_stars() -> None:
    tree = decompose(U, "obstacles[2]")
    u = shapely.Polygon(U)
    union = shapely.union_all([shapely.Polygon(p) for p in tree.pieces])
    # the tips reach into the parents: the union is the U itself
    assert union.symmetric_difference(u).area <= 1e-9 * u.area
    for k, piece in enumerate(tree.pieces):
        kernel_center(piece, f"piece {k}")  # every piece is a star
        if tree.parents[k] == -1:
            continue
        parent = shapely.Polygon(tree.pieces[tree.parents[k]])
        overlap = shapely.Polygon(piece).intersection(parent)
        assert overlap.area > 0
        assert parent.contains(shapely.Point(tree.centers[k]))
    assert tree.purge_order() and tree.root not in tree.purge_order()


def test_explicit_tree_and_bad_pieces() -> None:
    pieces = [
        [[13.5, 3], [15, 3], [15, 9], [13.5, 9]],
        [[11, 3], [13.5, 3], [13.5, 4.5], [11, 4.5]],
        [[11, 7.5], [13.5, 7.5], [13.5, 9], [11, 9]],
    ]
    tree = explicit_tree([np.array(p, float) for p in pieces], "obstacles[2]")
    assert tree.parents[tree.root] == -1 and sorted(tree.parents).count(-1) == 1
    assert tree.root == 0
    with pytest.raises(ParameterError, match="piece 0 is not star-shaped"):
        explicit_tree([U], "obstacles[2]")


def test_purge_is_identity_on_other_walls_and_pushes_the_leaf_onto_its_chord() -> None:
    sw = star_walls(WORLD)
    goal = np.array(WORLD.goal)
    sat, gs = saturation_lengths(sw.original, goal)
    for purge in sw.purges(sat, goal, gs, 10.0):
        for j, wall in enumerate(purge.walls):
            pts = wall.sample_boundary_normals(400)[0]  # no vertex: junctions are 0 / 0
            x, y = purge.jets(pts, second=False)
            moved = np.stack([x.v, y.v], axis=-1)
            if j == purge.index:
                # the leaf's free boundary lands on the chord's line, within the chord
                free = WORLD.clearance(pts) > -1e-12
                c = purge.leaf.center
                along = (moved[free] - c) @ purge.normal
                np.testing.assert_allclose(along, purge.height, atol=1e-9 * WORLD.scale)
            else:
                outside_leaf = purge.leaf.value(pts) > 1e-9
                np.testing.assert_allclose(moved[outside_leaf], pts[outside_leaf], atol=1e-12)
        gx, gy = purge.jets(goal[None], second=False)
        np.testing.assert_allclose([gx.v[0], gy.v[0]], goal, atol=1e-15)
        # analytic Jacobian and Hessian against finite differences in free space
        rng = np.random.default_rng(0)
        pts = rng.uniform([0, 0], [20, 12], (400, 2))
        pts = pts[WORLD.clearance(pts) > 0.2]
        jx, jy = purge.jets(pts)
        e = 1e-6
        for k in range(2):
            d = np.zeros(2)
            d[k] = e
            px, py = purge.jets(pts + d)
            mx, my = purge.jets(pts - d)
            np.testing.assert_allclose(jx.g[:, k], (px.v - mx.v) / (2 * e), rtol=1e-6, atol=1e-7)
            np.testing.assert_allclose(jy.g[:, k], (py.v - my.v) / (2 * e), rtol=1e-6, atol=1e-7)
            np.testing.assert_allclose(jx.H[:, :, k], (px.g - mx.g) / (2 * e), rtol=1e-5, atol=1e-5)


ROOT_AND_LEAVES = [
    [[13.5, 3], [15, 3], [15, 9], [13.5, 9]],
    [[11, 3], [13.5, 3], [13.5, 4.5], [11, 4.5]],
    [[11, 7.5], [13.5, 7.5], [13.5, 9], [11, 9]],
]


def test_a_world_file_may_give_the_tree(tmp_path) -> None:
    from pathlib import Path

    from motionlab.worlds import load_world, save_world

    text = Path("examples/problem2_polygons.yaml").read_text(encoding="utf-8")
    text = text.replace(
        "navigation: {kappa: 8, lam: 128}",
        f"navigation: {{kappa: 8, lam: 128, trees: {{2: {ROOT_AND_LEAVES}}}}}",
    )
    path = tmp_path / "given.yaml"
    path.write_text(text, encoding="utf-8")
    world = load_world(path)
    assert world.navigation is not None and world.navigation.trees[0][0] == 2
    sw = star_walls(world)
    tree = sw.trees[2]
    # the given pieces, not the automatic L + leaf: a root and two leaves
    assert len(tree.pieces) == 3 and tree.parents[tree.root] == -1
    assert shapely.Polygon(tree.pieces[tree.root]).equals(shapely.Polygon(ROOT_AND_LEAVES[0]))
    # the file round-trips
    again = tmp_path / "again.yaml"
    save_world(world, again)
    assert load_world(again).navigation == world.navigation


def test_a_bad_given_tree_is_named() -> None:
    from dataclasses import replace

    from motionlab.worlds import NavigationParams

    wrong_index = replace(
        WORLD,
        navigation=NavigationParams(
            8.0,
            128.0,
            (
                (
                    7,
                    ((0, 0),),
                ),
            ),
        ),
    )
    with pytest.raises(ParameterError, match=r"navigation.trees\[7\]: no polygon obstacle 7"):
        star_walls(wrong_index)
    short = tuple(tuple(map(tuple, p)) for p in ROOT_AND_LEAVES[:2])
    missing_leaf = replace(WORLD, navigation=NavigationParams(8.0, 128.0, ((2, short),)))
    with pytest.raises(ParameterError, match="union is not the polygon"):
        star_walls(missing_leaf)
