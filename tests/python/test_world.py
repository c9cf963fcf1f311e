"""hush.load_world, hush.World and hush.Grid, and the world errors."""

import re

import numpy as np
import pytest

import hush
from conftest import TWO_AGENT, WORLDS


def test_world_has_the_files_robots_terrain_and_bounds(world):
    assert world.name == "paper_two_agent"
    assert [r["name"] for r in world.robots] == ["robot1", "robot2"]
    for robot in world.robots:
        assert robot["radius"] == pytest.approx(0.25)
        assert robot["start"].shape == (2,) and robot["goal"].shape == (2,)
    # Grid world: 1 m cells, robot1 starts in the bottom-left cell (row 4, col 0).
    assert world.robots[0]["start"] == pytest.approx([0.5, 0.5])
    assert world.bounds.tolist() == [[0.0, 0.0], [5.0, 5.0]]
    kinds = sorted(t["kind"] for t in world.terrain)
    layout = world.grid().layout
    assert kinds.count("mountain") == "".join(layout).count("M")
    assert kinds.count("water") == "".join(layout).count("W")
    for item in world.terrain:
        assert item["vertices"].ndim == 2 and item["vertices"].shape[1] == 2


def test_continuous_world_gives_polygons_and_coverage():
    world = hush.load_world(WORLDS / "paper_two_agent_continuous.yaml")
    assert world.continuous
    grid = world.grid()
    assert grid.mountain_coverage.shape == (grid.rows, grid.cols)
    assert np.all((grid.mountain_coverage >= 0) & (grid.mountain_coverage <= 1))
    assert np.all((grid.water_coverage >= 0) & (grid.water_coverage <= 1))
    # A cell is classified as terrain when its coverage is above the threshold (0.5).
    classes = grid.cell_classes
    assert np.array_equal(classes == 1, grid.mountain_coverage > 0.5)


def test_grid_arrays(world):
    grid = world.grid()
    assert (grid.rows, grid.cols, grid.num_agents) == (5, 5, 2)
    assert grid.layout[0].replace(" ", "") == "WWMW."
    assert grid.cell_classes.dtype == np.uint8 and grid.cell_classes[0, 2] == 1
    assert grid.num_joint_states == 25 ** 2 and grid.num_joint_actions == 5 ** 2
    assert grid.starts == [20, 24] and grid.goals == [23, 21]
    assert grid.decode_state(grid.initial_state) == grid.starts
    assert grid.encode_state(grid.starts) == grid.initial_state
    for agent in range(grid.num_agents):
        t = grid.transitions(agent)
        assert t.shape == (25, 5, 25)
        assert np.allclose(t.sum(axis=2), 1.0)
        assert np.all(t >= 0)
    # The slip: moving right from a free cell with a free right neighbour
    # arrives with probability 1 - slip (row 1, col 0 -> col 1).
    assert grid.transitions(0)[5, 0, 6] == pytest.approx(1 - grid.slip)


def test_grid_arrays_view_the_games_memory(world):
    grid = world.grid()
    a, b = grid.mountain_coverage, grid.mountain_coverage
    assert np.shares_memory(a, b)  # no copy per access
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 1.0


def test_bad_world_file_raises_world_error_with_file_and_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(TWO_AGENT.read_text().replace("slip: 0.05", "slip: 1.5"))
    with pytest.raises(hush.WorldError) as error:
        hush.load_world(bad)
    text = str(error.value)
    line = 1 + TWO_AGENT.read_text().splitlines().index("  slip: 0.05")
    assert text.startswith(f"{bad}:{line}:"), text
    assert isinstance(error.value, ValueError)


def test_missing_world_file_and_every_function_raise_world_error(tmp_path):
    missing = tmp_path / "none.yaml"
    for call in (lambda: hush.load_world(missing),
                 lambda: hush.synthesize(str(missing), policy="baseline"),
                 lambda: hush.evaluate(str(missing), policy="baseline", episodes=10)):
        # A problem of the whole file names no line: "FILE: cannot open ...".
        with pytest.raises(hush.WorldError, match=re.escape(str(missing) + ": cannot open")):
            call()


def test_unknown_key_names_its_line(tmp_path):
    bad = tmp_path / "unknown.yaml"
    bad.write_text(TWO_AGENT.read_text() + "colour: blue\n")
    line = len(TWO_AGENT.read_text().splitlines()) + 1
    with pytest.raises(hush.WorldError, match=rf"unknown\.yaml:{line}: unknown key `colour`"):
        hush.load_world(bad)


def test_continuous_world_errors_name_line_and_column(tmp_path):
    source = (WORLDS / "ridge_crossing.yaml").read_text()
    lines = source.splitlines()
    row = next(k for k, text in enumerate(lines) if "name: south, radius: 0.25" in text)
    column = lines[row].index("0.25") + 1
    bad = tmp_path / "radius.yaml"
    bad.write_text(source.replace("name: south, radius: 0.25", "name: south, radius: -1", 1))
    with pytest.raises(hush.WorldError, match=rf"radius\.yaml:{row + 1}:{column}: .*radius"):
        hush.load_world(bad)


def test_error_classes():
    assert issubclass(hush.WorldError, ValueError)
    assert issubclass(hush.SolverError, RuntimeError)
    assert issubclass(hush.OutputError, ValueError)
