"""hush.synthesize, hush.Policy, hush.evaluate, hush.rollout and
hush.Statistics, against the command line where it computes the same."""

import json
import math
import subprocess

import numpy as np
import pytest

import hush
from conftest import TWO_AGENT, wilson

EPISODES = 300


def transient_rows(world, table):
    return table[world.grid().transient_states]


def test_policies_are_distributions_with_their_figures(world, baseline, min_dependency):
    grid = world.grid()
    for policy in (baseline, min_dependency):
        assert policy.table.shape == (grid.num_joint_states, grid.num_joint_actions)
        assert np.allclose(transient_rows(world, policy.table).sum(axis=1), 1.0)
        assert 0.0 <= policy.v <= 1.0
        assert policy.total_correlation >= 0.0
        bound = policy.v - math.sqrt(1 - math.exp(-policy.total_correlation))
        assert policy.bound == pytest.approx(max(0.0, bound), abs=1e-12)
        # Every robot's occupancy sums to the expected length (with the end action).
        for x in policy.occupancy:
            assert x.shape == (grid.rows, grid.cols)
            assert x.sum() == pytest.approx(policy.expected_length, rel=1e-9)
    # The point of pi_MD: less correlation than pi_base, a higher Theorem 1 bound.
    assert min_dependency.total_correlation < baseline.total_correlation
    assert min_dependency.bound > baseline.bound


def test_synthesis_options_change_the_policy(world, min_dependency):
    weak = hush.synthesize(world, policy="min_dependency", correlation_weight=0.05)
    assert weak.total_correlation > min_dependency.total_correlation
    # beta = 0 leaves the CCP's soft value iteration without entropy: its solver fails.
    with pytest.raises(hush.SolverError, match="no pi_MD was found"):
        hush.synthesize(world, policy="min_dependency", correlation_weight=0.0)
    with pytest.raises(ValueError, match="policy must be"):
        hush.synthesize(world, policy="greedy")
    with pytest.raises(ValueError, match="correlation_weight"):
        hush.synthesize(world, correlation_weight=-1.0)


def test_synthesis_warnings_are_the_command_lines(world, baseline, min_dependency):
    assert baseline.warnings == []
    # On this map the paper's single start is a worse local optimum than the best.
    assert any("local optima" in w for w in min_dependency.warnings), min_dependency.warnings
    failing = hush.synthesize(world, policy="min_dependency", correlation_weight=30.0)
    assert failing.v < 0.1
    assert any("'fail fast'" in w and "Lower the correlation weight" in w
               for w in failing.warnings), failing.warnings
    # hush.evaluate reports them with the physics' own.
    stats = hush.evaluate(world, policy="min_dependency", episodes=20)
    assert set(min_dependency.warnings) <= set(stats.warnings)
    # A hush.Policy evaluated keeps its own synthesis' warnings.
    assert set(failing.warnings) <= set(hush.evaluate(world, failing, episodes=20).warnings)


def test_to_csv_is_what_hush_evaluate_reads(tmp_path, world, baseline, binary):
    csv = tmp_path / "policy.csv"
    baseline.to_csv(csv)
    assert csv.read_text().startswith("# hush policy: agents 2, joint states 625")
    out = tmp_path / "cli"
    subprocess.run([binary, "evaluate", str(TWO_AGENT), "--policy", str(csv), "--comm", "none",
                    "--episodes", str(EPISODES), "--out", str(out), "--quiet"], check=True,
                   capture_output=True)
    cli = json.loads((out / "report.json").read_text())
    python = hush.evaluate(world, policy=str(csv), comm="none", episodes=EPISODES).report()
    for report in (cli, python):
        del report["hush_version"]
    assert python == cli


def test_evaluate_by_name_matches_the_command_line(tmp_path, binary):
    out = tmp_path / "cli"
    subprocess.run([binary, "evaluate", str(TWO_AGENT), "--policy", "baseline", "--comm",
                    "bernoulli:0.3", "--episodes", str(EPISODES), "--seed", "7", "--out", str(out),
                    "--quiet"], check=True, capture_output=True)
    cli = json.loads((out / "report.json").read_text())
    stats = hush.evaluate(str(TWO_AGENT), policy="baseline", comm="bernoulli:0.3",
                          episodes=EPISODES, seed=7)
    assert stats.success.physics.rate == cli["success"]["physics"]["rate"]
    assert [stats.success.grid.low, stats.success.grid.high] == cli["success"]["grid"]["ci95"]
    assert stats.failures == cli["failures"]
    assert stats.closest_gap_m == cli["closest_gap_m"]


def test_statistics_fields_and_wilson_intervals(world, min_dependency):
    stats = hush.evaluate(world, policy=min_dependency, comm="none", episodes=EPISODES)
    assert (stats.world, stats.comm, stats.episodes, stats.seed) == (
        "paper_two_agent", "none", EPISODES, world.evaluation_seed)
    for side in (stats.success.physics, stats.success.grid):
        assert side.episodes == EPISODES
        assert side.rate == side.count / EPISODES
        assert (side.low, side.high) == pytest.approx(wilson(side.count, EPISODES), abs=1e-12)
    assert stats.separation_rate.grid is None
    failures = stats.failures["physics"]
    ended = (stats.success.physics.count + failures["contact"] + failures["separation"] +
             failures["water"] + failures["stuck"] + failures["timeout"])
    assert ended == EPISODES
    assert len(stats.physics_outcomes) == EPISODES
    assert stats.physics_outcomes.count("success") == stats.success.physics.count
    gap = stats.closest_gap_m
    assert gap["min"] <= gap["q05"] <= gap["median"] <= gap["q95"] <= gap["max"]
    assert stats.report()["success"]["physics"]["count"] == stats.success.physics.count


def test_check_holds_only_with_the_whole_interval_on_the_side(world):
    stats = hush.evaluate(world, policy="baseline", comm="none", episodes=EPISODES)
    low, high = stats.success.physics.low, stats.success.physics.high
    assert 0 < low < high < 1
    assert stats.check(f"success>={low - 1e-9}")
    assert not stats.check(f"success>={(low + high) / 2}")
    assert stats.check(f"success<={high + 1e-9}")
    assert not stats.check(f"success<={high - 1e-9}")
    result = stats.check("success>=0.5")
    assert result.holds == (low >= 0.5) and result.figure.count == stats.success.physics.count
    assert "of 300 episodes" in str(result)
    with pytest.raises(ValueError, match="metric"):
        stats.check("speed>=1")


def test_evaluation_is_seeded_and_thread_independent(world):
    a = hush.evaluate(world, policy="baseline", comm="none", episodes=100, seed=3, threads=1)
    b = hush.evaluate(world, policy="baseline", comm="none", episodes=100, seed=3, threads=2)
    c = hush.evaluate(world, policy="baseline", comm="none", episodes=100, seed=4, threads=2)
    assert a.report() == b.report()
    assert a.physics_outcomes == b.physics_outcomes
    assert c.report()["closest_gap_m"] != a.report()["closest_gap_m"]


def test_rollout_of_a_policy_a_table_and_a_callable_agree(world, baseline):
    kwargs = dict(episodes=200, comm="none", seed=5, threads=2)
    by_name = hush.evaluate(world, policy="baseline", **kwargs)
    by_object = hush.rollout(world, baseline, **kwargs)
    by_table = hush.rollout(world, baseline.table, **kwargs)
    grid = world.grid()
    table = baseline.table
    calls = []

    def greedy(cells):  # pi_base (greedy) is deterministic: one joint action per state
        calls.append(cells)
        return int(np.argmax(table[grid.encode_state(list(cells))]))

    by_callable = hush.rollout(world, greedy, **kwargs)
    assert len(calls) == len(grid.transient_states)  # once per state, none per step
    for stats in (by_object, by_table, by_callable):
        assert stats.physics_outcomes == by_name.physics_outcomes
        assert stats.success.grid.count == by_name.success.grid.count


def test_rollout_refuses_bad_tables(world, baseline):
    with pytest.raises(ValueError, match="shape"):
        hush.rollout(world, np.ones((3, 3)), episodes=10)
    table = baseline.table.copy()
    table[world.grid().initial_state] *= 2
    with pytest.raises(ValueError, match="sums to"):
        hush.rollout(world, table, episodes=10)
    with pytest.raises(ValueError, match="joint action"):
        hush.rollout(world, lambda cells: 10 ** 6, episodes=10)


def test_a_policy_of_another_world_is_refused(baseline):
    other = hush.load_world(TWO_AGENT.parent / "long_valley.yaml")
    with pytest.raises(ValueError):
        hush.rollout(other, baseline, episodes=10)


def test_run_writes_the_main_jobs_directory(tmp_path, world):
    out = tmp_path / "run"
    result = hush.run(world, out=out, physics_episodes=20, episodes=500)
    assert result.min_dependency_found
    assert result.out == out and result.seconds > 0
    report = json.loads((out / "report.json").read_text())
    assert [p["policy"] for p in report["physics"]] == ["pi_base", "pi_MD"]
    assert all(point["episodes"] == 20 for p in report["physics"] for point in p["points"])
    assert (out / "index.html").exists()
    (tmp_path / "file").write_text("not a directory")
    with pytest.raises(hush.OutputError):
        hush.run(world, out=tmp_path / "file")
