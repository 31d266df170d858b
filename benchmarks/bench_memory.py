"""Peak memory of building and training on a 1,000 × 1,000 maze (numba backend).

``python benchmarks/bench_memory.py [side]``; memory should grow with states × actions.
"""

import resource
import sys
import time

from rewardlab import train
from rewardlab.envs.mazes import generate_maze

if __name__ == "__main__":
    side = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    started = time.perf_counter()
    world = generate_maze(side, side, seed=0)
    mdp = world.mdp()
    built = time.perf_counter() - started
    result = train(mdp, episodes=20, max_steps=50_000, backend="numba")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(
        f"maze {side}×{side}: {mdp.n_states} states, built in {built:.2f} s, "
        f"{result.steps} steps at {result.steps / result.seconds / 1e6:.1f} M/s, "
        f"peak memory {peak:.0f} MiB"
    )
