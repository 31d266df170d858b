"""`path`: the chapter's mini project, Robot Path Learner: learn, walk, compare."""

from __future__ import annotations

from typing import Annotated

import typer

from rewardlab.cli._common import GammaOption, JsonFlag, MapOption, SeedOption, console, print_json

RANDOM_WALKS = 100
"""Random episodes averaged for the comparison, so one lucky walk does not decide it."""


def path(
    map_name: MapOption = "chapter",
    episodes: Annotated[int, typer.Option("--episodes", help="Training episodes.")] = 500,
    gamma: GammaOption = 0.9,
    seed: SeedOption = 0,
    as_json: JsonFlag = False,
) -> None:
    """Learn MAP with Q-learning; print the route step by step; compare with chance and optimum."""
    from rewardlab.agents.training import train
    from rewardlab.envs.maps import load_map
    from rewardlab.planning import greedy_rollout, value_iteration

    world = load_map(map_name)
    mdp = world.mdp()
    learned = train(world, episodes=episodes, gamma=gamma, seed=seed)
    walk = learned.path
    best = greedy_rollout(mdp, value_iteration(world, gamma=gamma).q, exact=True)
    # With ε = 1 every move is random whatever Q holds: training episodes are random walks.
    chance = train(world, episodes=RANDOM_WALKS, epsilon=1.0, gamma=gamma, seed=seed)
    random_walk = {
        "episodes": RANDOM_WALKS,
        "mean_return": float(chance.returns.mean()),
        "mean_steps": float(chance.lengths.mean()),
        "success_rate": float(chance.successes.mean()),
    }
    assert walk is not None  # a rewardlab world always has a model
    names = mdp.action_names
    if as_json:
        print_json(
            {
                "map": world.name,
                "episodes": episodes,
                "seed": seed,
                "learned": walk.to_dict(),
                "random_walk": random_walk,
                "optimum": best.to_dict(),
                "optimal": learned.optimal,
            }
        )
        return
    from rich.table import Table

    screen = console()
    cols = world.shape[1]
    table = Table(title=f"Robot Path Learner on {world.name}: the learned route")
    for column in ("step", "from", "action", "to", "what happened", "reward", "total"):
        table.add_column(
            column, justify="right" if column in ("step", "reward", "total") else "left"
        )
    total = 0.0
    for step, (state, action, reward, event) in enumerate(
        zip(walk.states, walk.actions, walk.rewards, walk.events, strict=False), start=1
    ):
        total += reward
        after = walk.states[step]
        table.add_row(
            str(step),
            f"({state // cols}, {state % cols})",
            names[action],
            f"({after // cols}, {after % cols})",
            event,
            f"{reward:+g}",
            f"{total:+g}",
        )
    screen.print(table)
    screen.print(world.render(walk.states[-1]), markup=False, end="")
    screen.print(f"learned ({episodes} episodes): {walk.verdict()}", markup=False)
    screen.print(
        f"random walk ({RANDOM_WALKS} episodes): mean total reward "
        f"{random_walk['mean_return']:+.1f}, {random_walk['mean_steps']:.1f} steps, "
        "reaches the goal in "
        f"{100 * random_walk['success_rate']:.0f}% of episodes",
        markup=False,
    )
    screen.print(f"optimum (value iteration): {best.verdict()}", markup=False)
    screen.print(
        "the learned route is optimal"
        if learned.optimal
        else "the learned route is not optimal yet: train longer (--episodes)",
        markup=False,
    )
