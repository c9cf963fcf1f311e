"""The Python module's cost beside the C++ it calls, side by side in one run:

  (a) hush.ParallelEnv.step per decision epoch (random cell actions drawn up
      front, no communication, no rendering) against the C++ closed loop's
      epoch (build/bench/closed_loop_epoch_bench: ClosedLoop::RunEpisode on
      one thread under the uniform policy, no communication);
  (b) hush.rollout of a policy against `hush evaluate --policy FILE` (a new
      process: world, abstraction, policy file, physics and grid episodes) on
      the same world, episodes, link, seed and threads.

  PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [WORLD] [EPISODES] [REPETITIONS]

Prints the medians of the repetitions (alternating the two sides).
"""

import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import hush

ROOT = pathlib.Path(__file__).resolve().parents[1]
BUILD = ROOT / "build"


def env_epochs(world, episodes):
    """Seconds per env.step over `episodes` episodes of random cell actions."""
    env = hush.ParallelEnv(world, comm="none")
    rng = np.random.default_rng(1)
    moves = rng.integers(0, 5, size=(100_000, len(env.possible_agents)))
    epochs, k = 0, 0
    start = time.perf_counter()
    for e in range(episodes):
        env.reset(seed=e)
        while env.agents:
            env.step(dict(zip(env.agents, moves[k % len(moves)])))
            k += 1
            epochs += 1
    return (time.perf_counter() - start) / epochs, epochs


def cpp_epochs(world_path, episodes):
    out = subprocess.run([str(BUILD / "bench" / "closed_loop_epoch_bench"), str(world_path),
                          str(episodes)], check=True, capture_output=True, text=True).stdout
    return float(out.split(",")[-1].split()[0]) * 1e-6, out.strip()


def rollout_seconds(world, policy, episodes):
    start = time.perf_counter()
    hush.rollout(world, policy, episodes=episodes, comm="none", threads=2, seed=1)
    return time.perf_counter() - start


def evaluate_seconds(world_path, csv, episodes):
    start = time.perf_counter()
    subprocess.run([str(BUILD / "app" / "hush"), "evaluate", str(world_path), "--policy", str(csv),
                    "--comm", "none", "--episodes", str(episodes), "--threads", "2", "--seed", "1",
                    "--quiet"], check=True, capture_output=True)
    return time.perf_counter() - start


def main():
    world_path = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "worlds/paper_two_agent.yaml")
    episodes = int(sys.argv[2]) if len(sys.argv) > 2 else 200
    repetitions = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    world = hush.load_world(world_path)
    policy = hush.synthesize(world, policy="baseline")
    csv = pathlib.Path(tempfile.mkdtemp()) / "policy.csv"
    policy.to_csv(csv)
    env, cpp, rollout, evaluate = [], [], [], []
    for _ in range(repetitions):
        cpp_epoch, cpp_text = cpp_epochs(world_path, episodes)
        cpp.append(cpp_epoch)
        env_epoch, env_count = env_epochs(world, episodes)
        env.append(env_epoch)
        evaluate.append(evaluate_seconds(world_path, csv, 10 * episodes))
        rollout.append(rollout_seconds(world, policy, 10 * episodes))
    e, c = statistics.median(env), statistics.median(cpp)
    r, v = statistics.median(rollout), statistics.median(evaluate)
    print(f"world {world.name}, {repetitions} repetitions (medians)")
    print(f"(a) C++ closed loop: {c * 1e6:.1f} us per epoch ({cpp_text})")
    print(f"    hush.ParallelEnv.step: {e * 1e6:.1f} us per epoch ({env_count} epochs, "
          f"{episodes} episodes): {e / c:.2f}x the C++")
    print(f"(b) hush evaluate --policy FILE, {10 * episodes} episodes, 2 threads: {v:.3f} s")
    print(f"    hush.rollout(Policy), the same: {r:.3f} s: {r / v:.2f}x the command")


if __name__ == "__main__":
    main()
