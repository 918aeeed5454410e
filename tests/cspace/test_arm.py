"""Forward kinematics of the RR arm (``motionlab.cspace.arm``) against its definition.

q1 is link 1's absolute angle, q2 link 2's relative angle (Spong, Hutchinson &
Vidyasagar, section 3.2): the elbow is base + l1 (cos q1, sin q1), the tip the
elbow + l2 (cos(q1 + q2), sin(q1 + q2)).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import motionlab as ml
from motionlab.cspace.arm import elbow_positions, forward_kinematics, require_arm
from motionlab.worlds.world import RRArm

angles = st.floats(-20.0, 20.0, allow_nan=False)
lengths = st.floats(0.1, 10.0)
coordinates = st.floats(-10.0, 10.0)
configurations = hnp.arrays(
    np.float64,
    hnp.array_shapes(min_dims=1, max_dims=3, max_side=4).map(lambda s: (*s, 2)),
    elements=angles,
)


@given(
    base=st.tuples(coordinates, coordinates), links=st.tuples(lengths, lengths), q=configurations
)
def test_links_keep_their_lengths_and_angles(
    base: tuple[float, float], links: tuple[float, float], q: np.ndarray
) -> None:
    arm = RRArm(base, links)
    chain = forward_kinematics(arm, q)
    assert chain.shape == (*q.shape[:-1], 3, 2)
    np.testing.assert_array_equal(chain[..., 0, :], np.broadcast_to(base, q.shape))
    link1 = chain[..., 1, :] - chain[..., 0, :]
    link2 = chain[..., 2, :] - chain[..., 1, :]
    scale = 1e-12 * (1 + max(map(abs, base)) + sum(links))
    np.testing.assert_allclose(np.hypot(*np.moveaxis(link1, -1, 0)), links[0], atol=scale)
    np.testing.assert_allclose(np.hypot(*np.moveaxis(link2, -1, 0)), links[1], atol=scale)
    # each link's direction is its absolute angle: q1, then q1 + q2
    np.testing.assert_allclose(
        link1, links[0] * np.stack([np.cos(q[..., 0]), np.sin(q[..., 0])], -1), atol=scale
    )
    absolute = q[..., 0] + q[..., 1]
    np.testing.assert_allclose(
        link2, links[1] * np.stack([np.cos(absolute), np.sin(absolute)], -1), atol=scale
    )
    np.testing.assert_array_equal(elbow_positions(arm, q[..., 0]), chain[..., 1, :])


@given(q1=angles, q2=angles, turns=st.tuples(st.integers(-3, 3), st.integers(-3, 3)))
def test_both_angles_wrap(q1: float, q2: float, turns: tuple[int, int]) -> None:
    arm = RRArm((0.5, -1.0), (2.0, 1.5))
    wrapped = [q1 + 2 * math.pi * turns[0], q2 + 2 * math.pi * turns[1]]
    np.testing.assert_allclose(
        forward_kinematics(arm, wrapped), forward_kinematics(arm, [q1, q2]), atol=1e-11
    )


def test_the_folded_and_stretched_poses() -> None:
    arm = RRArm((1.0, 2.0), (3.0, 1.0))
    stretched = forward_kinematics(arm, [math.pi / 2, 0.0])
    assert stretched[2] == pytest.approx((1.0, 6.0), abs=1e-15)
    folded = forward_kinematics(arm, [0.0, math.pi])
    assert folded[1] == pytest.approx((4.0, 2.0)) and folded[2] == pytest.approx(
        (3.0, 2.0), abs=1e-15
    )


def test_a_world_without_an_arm_is_refused_by_name() -> None:
    named = ml.World(name="plain")
    with pytest.raises(ml.WorldError, match=r"^arm: world 'plain' has no arm; .*links: \[l1, l2\]"):
        require_arm(named)
    with pytest.raises(ml.WorldError, match=r"^arm: this world has no arm"):
        require_arm(ml.World())
    arm = RRArm((0, 0), (1, 2))
    assert require_arm(ml.World(arm=arm)) == arm


def test_bad_configurations_name_q() -> None:
    with pytest.raises(ml.MotionlabError, match="q"):
        forward_kinematics(RRArm(), [[0.0, 1.0, 2.0]])
