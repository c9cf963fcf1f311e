"""Fixtures of the Python module's tests: the source tree, the hush binary
(ctest sets HUSH_SOURCE_DIR and HUSH_BINARY) and policies synthesized once."""

import math
import os
import pathlib

import pytest

import hush

SOURCE = pathlib.Path(os.environ.get("HUSH_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
WORLDS = SOURCE / "worlds"
TWO_AGENT = WORLDS / "paper_two_agent.yaml"


def wilson(successes, n, z=1.959963984540054):
    """The Wilson 95% interval, written out independently of hush."""
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return centre - half, centre + half


def margin(n):
    """Four standard errors of a rate over n episodes at its widest (p = 1/2)."""
    return 4 * math.sqrt(0.25 / n)


@pytest.fixture(scope="session")
def binary():
    path = os.environ.get("HUSH_BINARY", str(SOURCE / "build" / "app" / "hush"))
    if not os.path.exists(path):
        pytest.skip(f"no hush binary at {path}")
    return path


@pytest.fixture(scope="session")
def world():
    return hush.load_world(TWO_AGENT)


@pytest.fixture(scope="session")
def baseline(world):
    return hush.synthesize(world, policy="baseline")


@pytest.fixture(scope="session")
def min_dependency(world):
    return hush.synthesize(world, policy="min_dependency")
