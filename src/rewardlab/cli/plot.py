"""`plot`: train on a map and write every figure (learning curve, values, policy, Q, rewards)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from rewardlab.cli._common import JsonFlag, MapOption, SeedOption, console, print_json
from rewardlab.errors import ConfigError

FORMATS = ("png", "svg")


def check_folder(path: Path, option: str, contents: str) -> None:
    """Refuse an output folder that is, or lies under, an existing file (before any work).

    Raises:
        ConfigError: ``path`` or one of its parents exists and is not a folder.
    """
    for folder in (path, *path.parents):
        if not folder.exists():
            continue
        if folder.is_dir():
            return
        if folder == path:
            raise ConfigError(
                f"{option} {path} is a file; give a folder for {contents}", field=option.lstrip("-")
            )
        raise ConfigError(
            f"{option} {path}: {folder} is a file, so it cannot hold a folder; "
            f"give a folder for {contents}",
            field=option.lstrip("-"),
        )


def plot(
    out: Annotated[Path, typer.Option("--out", help="Directory to write the figures into.")],
    map_name: MapOption = "chapter",
    episodes: Annotated[int, typer.Option("--episodes", help="Training episodes.")] = 500,
    seed: SeedOption = 0,
    image_format: Annotated[str, typer.Option("--format", help="png or svg.")] = "png",
    as_json: JsonFlag = False,
) -> None:
    """Train Q-learning on MAP and write its figures into DIR (nothing opens a window)."""
    if image_format not in FORMATS:
        raise ConfigError(f"--format must be png or svg, got {image_format!r}", field="format")
    check_folder(out, "--out", "the figures")
    from rewardlab import plots
    from rewardlab.agents.training import train
    from rewardlab.envs.maps import load_map

    world = load_map(map_name)
    result = train(world, episodes=episodes, seed=seed)
    path = result.path
    if path is None:
        raise ConfigError(f"{world.name} has no model to walk the learned policy on")
    names = world.mdp().action_names
    figures = {
        "plot-learning-curve": plots.learning_curve(
            result, window=max(1, episodes // 25), title=f"Learning curve: {world.name}"
        ),
        "plot-values": plots.value_heatmap(
            world, result.q.max(axis=1), title=f"Learned values max_a Q(s, a): {world.name}"
        ),
        "plot-policy": plots.policy_arrows(
            world, result.policy, path=path.states, title=f"Learned greedy policy: {world.name}"
        ),
        "plot-q-triangles": plots.q_triangles(world, result.q),
        "plot-reward-graph": plots.reward_graph(
            path.rewards,
            labels=[names[a] for a in path.actions],
            title="Reward after each action of the learned path",
        ),
    }
    out.mkdir(parents=True, exist_ok=True)
    written: list[str] = []
    for stem, figure in figures.items():
        target = out / f"{stem}.{image_format}"
        figure.savefig(target)
        written.append(str(target))
    if as_json:
        print_json({"map": world.name, "episodes": episodes, "seed": seed, "files": written})
        return
    screen = console()
    screen.print(f"trained {episodes} episodes on {world.name}: {path.verdict()}", markup=False)
    for file in written:
        screen.print(f"  wrote {file}", markup=False)
