"""The example worlds shipped as package data are exactly the files in ``examples/``."""

from __future__ import annotations

from pathlib import Path

import pytest

from motionlab.demo.sections import example_world
from motionlab.worlds import load_world

DATA = Path(__file__).resolve().parents[2] / "src" / "motionlab" / "data"


def test_every_packaged_world_is_a_copy_of_an_example(examples_dir: Path) -> None:
    packaged = sorted(p.name for p in DATA.glob("*.yaml"))
    assert packaged, "no packaged worlds"
    for name in packaged:
        assert (DATA / name).read_bytes() == (examples_dir / name).read_bytes(), name


def test_every_example_is_packaged(examples_dir: Path) -> None:
    examples = sorted(p.name for p in examples_dir.glob("*.yaml"))
    assert examples == sorted(p.name for p in DATA.glob("*.yaml"))


@pytest.mark.parametrize("name", ["problem1_rr_arm", "problem3_potential", "problem4_2_2"])
def test_example_world_loads_the_packaged_file(name: str, examples_dir: Path) -> None:
    assert example_world(name) == load_world(examples_dir / f"{name}.yaml")
