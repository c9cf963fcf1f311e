"""hush: multi-robot navigation that plans not to talk.

Worlds (``load_world``), their grid Markov game (``World.grid()``), the
policies pi_base and pi_MD (``synthesize``), their statistics in Box2D and on
the grid (``evaluate``, ``rollout``), the main job (``run``) and a
PettingZoo-shaped parallel environment over the physics closed loop
(``ParallelEnv``). Every function is one call into the C++ library;
docs/python.md documents them.
"""

import numpy as np

from ._hush import (ExpectationResult, Fraction, Grid, OutputError, Policy, Sides, SolverError,
                    Statistics, World, WorldError, evaluate, load_world, rollout, run,
                    set_log_level, synthesize)
from ._hush import _EnvCore
from .spaces import Box, Discrete

__all__ = [
    "Box", "Discrete", "ExpectationResult", "Fraction", "Grid", "OutputError", "ParallelEnv",
    "Policy", "Sides", "SolverError", "Statistics", "World", "WorldError", "evaluate", "load_world",
    "rollout", "run", "set_log_level", "synthesize",
]

#: The grid game's local actions, in index order (action_mode="cell").
ACTIONS = ("right", "up", "left", "down", "stay")

_REWARDS = {"success": 1.0, "contact": -1.0, "separation": -1.0, "water": -1.0}


class ParallelEnv:
    """The physics closed loop of a world as a PettingZoo Parallel API
    environment (without depending on PettingZoo); one agent per robot, named
    as in the world file, one decision epoch per ``step``.

    world: a World or a path. comm: full | none | bernoulli:Q | loss:P |
    los[:RANGE] (None: the world's link). action_mode: "cell" (an integer of
    ACTIONS, executed through the closed loop's waypoint controllers) or
    "velocity" (a (2,) float array in m/s held for the epoch, its length
    clipped to the robot's max_speed, approached under its acceleration
    limit). render_mode: "rgb_array" (``render()`` returns an H x W x 3
    uint8 frame) or None. max_steps: decision epochs before truncation (None:
    the world's evaluation.max_steps). stuck_epochs: an unchanged joint cell
    state for this many epochs ends the episode (0: never).

    Observations (float32, see docs/python.md): own x, y (m), vx, vy (m/s),
    cell; then per teammate in agent order: link up (0/1), the teammate's
    last heard x, y and cell, and the epochs since heard. Rewards: 1 to
    every agent at success, -1 at contact, separation or water, else 0.
    """

    metadata = {"name": "hush_parallel_v0", "render_modes": ["rgb_array"]}

    def __init__(self, world, comm=None, action_mode="cell", render_mode=None, max_steps=None,
                 stuck_epochs=20, width=640, height=360):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be 'rgb_array' or None, not {render_mode!r}")
        self.world = world if isinstance(world, World) else load_world(world)
        self.render_mode = render_mode
        self.action_mode = action_mode
        self._core = _EnvCore(self.world, comm or "", action_mode, max_steps or 0, stuck_epochs,
                              render_mode == "rgb_array", width, height)
        self.possible_agents = [robot["name"] for robot in self.world.robots]
        self.agents = []
        low, high = self._core.observation_low, self._core.observation_high
        self._observation_space = Box(low, high, low.shape, np.float32)
        self._action_spaces = {}
        for robot in self.world.robots:
            if action_mode == "cell":
                self._action_spaces[robot["name"]] = Discrete(len(ACTIONS))
            else:
                limit = robot["max_speed"]
                self._action_spaces[robot["name"]] = Box(-limit, limit, (2,), np.float32)
        self._next_seed = None

    def observation_space(self, agent):
        """The observation space of ``agent`` (a Box)."""
        self._check_agent(agent)
        return self._observation_space

    def action_space(self, agent):
        """The action space of ``agent``: Discrete(5) or a (2,) Box in m/s."""
        self._check_agent(agent)
        return self._action_spaces[agent]

    def reset(self, seed=None, options=None):
        """Starts an episode; returns (observations, infos). The same seed gives
        the same episode; without one, the world's evaluation.seed at first,
        then the last seed plus one."""
        if seed is None:
            seed = self.world_seed() if self._next_seed is None else self._next_seed
        self._next_seed = int(seed) + 1
        obs = self._core.reset(int(seed))
        self.agents = list(self.possible_agents)
        infos = {a: {"cell": int(o[4]), "epoch": 0} for a, o in zip(self.agents, obs)}
        return dict(zip(self.agents, obs)), infos

    def step(self, actions):
        """Runs one decision epoch of ``{agent: action}`` for every live agent;
        returns (observations, rewards, terminations, truncations, infos).
        After the episode ended, agents is empty and step returns five empty dicts."""
        if not self.agents:
            return {}, {}, {}, {}, {}
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"no action for {missing}")
        if self.action_mode == "cell":
            joint = np.array([int(actions[a]) for a in self.agents], dtype=np.int32)
        else:
            joint = np.array([np.asarray(actions[a], dtype=np.float64).reshape(2)
                              for a in self.agents])
        obs, outcome, infos = self._core.step(joint)
        agents = self.agents
        reward = _REWARDS.get(outcome, 0.0)
        terminated = outcome is not None and outcome != "timeout"
        truncated = outcome == "timeout"
        if outcome is not None:
            self.agents = []
        return (dict(zip(agents, obs)), {a: reward for a in agents},
                {a: terminated for a in agents}, {a: truncated for a in agents},
                dict(zip(agents, infos)))

    def render(self):
        """The current frame as an H x W x 3 uint8 RGB array, drawn by the
        renderer of hush's videos (None when render_mode is None)."""
        return self._core.render()

    def close(self):
        """Frees the episode and the renderer."""
        self._core = None
        self.agents = []

    def world_seed(self):
        """The world's evaluation.seed, the first reset's seed by default."""
        return self.world.evaluation_seed

    def _check_agent(self, agent):
        if agent not in self.possible_agents:
            raise KeyError(f"unknown agent {agent!r} (agents: {self.possible_agents})")
