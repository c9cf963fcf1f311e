"""hush.ParallelEnv: the checks of PettingZoo's parallel_api_test, written
out here (hush does not depend on PettingZoo), and the physics behind it."""

import numpy as np
import pytest

import hush
from conftest import TWO_AGENT, WORLDS

STAY, RIGHT, UP = 4, 0, 1


def random_episode(env, seed, rng_seed):
    """Observations and infos of an episode of seeded random actions."""
    rng = np.random.default_rng(rng_seed)
    obs, infos = env.reset(seed=seed)
    trajectory = [obs]
    while env.agents:
        actions = {a: env.action_space(a).sample(rng) for a in env.agents}
        obs, rewards, terms, truncs, infos = env.step(actions)
        trajectory.append(obs)
    return trajectory


def test_parallel_api(world):
    env = hush.ParallelEnv(world, comm="bernoulli:0.3", max_steps=30)
    assert env.possible_agents == ["robot1", "robot2"]
    assert env.agents == []
    obs, infos = env.reset(seed=1)
    assert env.agents == env.possible_agents
    assert set(obs) == set(infos) == set(env.agents)
    for agent in env.agents:
        assert env.observation_space(agent).contains(obs[agent])
        assert env.observation_space(agent).shape == (10,)
        assert isinstance(env.action_space(agent), hush.Discrete)
    rng = np.random.default_rng(0)
    steps = 0
    while env.agents:
        live = list(env.agents)
        actions = {a: env.action_space(a).sample(rng) for a in live}
        obs, rewards, terms, truncs, infos = env.step(actions)
        steps += 1
        for d in (obs, rewards, terms, truncs, infos):
            assert set(d) == set(live)
        for agent in live:
            assert env.observation_space(agent).contains(obs[agent])
            assert set(infos[agent]) >= {"contacts", "water", "separations", "links", "gaps"}
            if terms[agent] or truncs[agent]:
                assert agent not in env.agents  # finished agents leave
            else:
                assert agent in env.agents
        assert steps <= 30
    # The last step ended the episode for everyone: terminated, or truncated at max_steps.
    assert all(terms.values()) or (all(truncs.values()) and steps == 30)
    assert rewards["robot1"] in (1.0, -1.0, 0.0)
    # Stepping after all are done: nothing happens.
    assert env.step({}) == ({}, {}, {}, {}, {})
    with pytest.raises(KeyError):
        env.observation_space("robot3")
    env.close()


def test_seeding_determinism(world):
    env = hush.ParallelEnv(world, comm="bernoulli:0.5", max_steps=25)
    first = random_episode(env, seed=3, rng_seed=11)
    again = random_episode(env, seed=3, rng_seed=11)
    other = random_episode(env, seed=4, rng_seed=11)
    assert len(first) == len(again)
    for a, b in zip(first, again):
        assert a.keys() == b.keys()
        for agent in a:
            assert np.array_equal(a[agent], b[agent])

    def flat(trajectory):
        return np.concatenate([np.concatenate(list(o.values())) for o in trajectory])
    assert len(first) != len(other) or not np.array_equal(flat(first), flat(other))


def test_cell_actions_move_through_the_waypoint_controllers():
    world = hush.load_world(TWO_AGENT)
    env = hush.ParallelEnv(world, comm="full")
    obs, _ = env.reset(seed=1)
    start = obs["robot1"][:2].copy()
    assert obs["robot1"][4] == 20
    # robot1 goes up (row 4 -> 3) unless it slips; robot2 stays.
    moved = 0
    for seed in range(20):
        obs, _ = env.reset(seed=seed)
        obs, rewards, terms, truncs, infos = env.step({"robot1": UP, "robot2": STAY})
        moved += infos["robot1"]["cell"] == 15
        assert infos["robot2"]["cell"] == 24
    slip = world.grid().slip
    assert moved >= 20 * (1 - slip) - 4 * np.sqrt(20 * slip * (1 - slip)) - 1
    assert start == pytest.approx([0.5, 0.5])


def test_teammates_heard_only_over_the_link(world):
    env = hush.ParallelEnv(world, comm="none")
    obs, _ = env.reset(seed=2)
    heard_at_start = obs["robot1"][6:8].copy()
    for _ in range(3):
        obs, *_ = env.step({"robot1": STAY, "robot2": 2})  # robot2 heads left
    link, x, y, cell, age = obs["robot1"][5:10]
    assert link == 0.0 and age == 3.0
    assert [x, y] == pytest.approx(heard_at_start)  # the start: heard before the loss
    env = hush.ParallelEnv(world, comm="full")
    obs, _ = env.reset(seed=2)
    obs, *_ = env.step({"robot1": STAY, "robot2": 2})
    link, x, y, cell, age = obs["robot1"][5:10]
    assert link == 1.0 and age == 0.0
    assert [x, y] == pytest.approx(obs["robot2"][:2])


def test_velocity_actions_are_held_and_clipped(world):
    env = hush.ParallelEnv(world, action_mode="velocity", comm="full")
    space = env.action_space("robot1")
    assert space.shape == (2,) and space.high[0] == world.robots[0]["max_speed"]
    obs, _ = env.reset(seed=1)
    obs, *_ = env.step({"robot1": np.array([0.0, 100.0]), "robot2": np.zeros(2)})
    vx, vy = obs["robot1"][2:4]
    assert vy == pytest.approx(world.robots[0]["max_speed"], rel=1e-3)  # clipped, reached
    assert abs(vx) < 1e-6
    assert np.linalg.norm(obs["robot2"][2:4]) < 1e-6


def test_driving_into_water_terminates_with_a_penalty(world):
    env = hush.ParallelEnv(world, action_mode="velocity", comm="full")
    env.reset(seed=1)
    # robot2 (bottom right) drives up the right column into ... free cells; robot1
    # drives up the left column to the water in row 0.
    for _ in range(10):
        obs, rewards, terms, truncs, infos = env.step({"robot1": [0.0, 1.0], "robot2": [0.0, 0.0]})
        if not env.agents:
            break
    assert terms["robot1"] and rewards["robot1"] == -1.0
    assert infos["robot1"]["outcome"] == "water" and infos["robot1"]["water"]
    assert not infos["robot2"]["water"]
    # The step that ends the episode still shows the last epoch's link: up, under comm="full".
    assert obs["robot1"][5] == 1.0 and infos["robot1"]["links"] == [True]


def test_render_draws_rgb_frames(world):
    env = hush.ParallelEnv(world, render_mode="rgb_array", width=320, height=180)
    env.reset(seed=1)
    first = env.render()
    assert first.shape == (180, 320, 3) and first.dtype == np.uint8
    env.step({"robot1": UP, "robot2": UP})
    second = env.render()
    assert not np.array_equal(first, second)  # the robots moved
    assert len(np.unique(second.reshape(-1, 3), axis=0)) > 10  # a picture, not a fill
    assert hush.ParallelEnv(world).render() is None


def test_bad_settings_are_refused(world):
    with pytest.raises(ValueError, match="action_mode"):
        hush.ParallelEnv(world, action_mode="torque")
    with pytest.raises(ValueError, match="render_mode"):
        hush.ParallelEnv(world, render_mode="human")
    with pytest.raises(ValueError, match="--comm"):
        hush.ParallelEnv(world, comm="smoke")


def test_continuous_world_with_line_of_sight():
    env = hush.ParallelEnv(WORLDS / "ridge_crossing.yaml")
    obs, infos = env.reset(seed=1)
    assert len(env.agents) == 2
    obs, rewards, terms, truncs, infos = env.step({a: STAY for a in env.agents})
    for agent in env.agents:
        assert env.observation_space(agent).contains(obs[agent])
