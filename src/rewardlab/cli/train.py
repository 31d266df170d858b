"""`train`: teach a robot with Q-learning (or SARSA, …) and show what it learned."""

from __future__ import annotations

import json
from typing import Annotated, Any

import typer

from rewardlab.cli._common import GammaOption, JsonFlag, SeedOption, console, print_json
from rewardlab.errors import ConfigError

MAX_Q_ROWS = 40
"""Q-table rows printed in the terminal; ``--json`` or ``--export`` give all of them."""


def make_env(map_name: str | None, env_id: str | None, env_kwargs: str | None) -> Any:
    """The environment named on the command line: a rewardlab map or a Gymnasium id."""
    if map_name is not None and env_id is not None:
        raise ConfigError("give either --map or --env, not both", field="env")
    if env_kwargs is not None and env_id is None:
        raise ConfigError("--env-kwargs needs --env GYM_ID", field="env-kwargs")
    if env_id is None:
        from rewardlab.envs.maps import load_map

        return load_map(map_name or "chapter")
    kwargs: dict[str, Any] = {}
    if env_kwargs:
        try:
            kwargs = json.loads(env_kwargs)
        except json.JSONDecodeError as error:
            raise ConfigError(
                f"--env-kwargs must be a JSON object such as '{{\"is_slippery\": false}}': {error}",
                field="env-kwargs",
            ) from None
        if not isinstance(kwargs, dict):
            raise ConfigError("--env-kwargs must be a JSON object", field="env-kwargs")
    import gymnasium as gym

    import rewardlab  # noqa: F401 - registers rewardlab's own ids

    try:
        return gym.make(env_id, **kwargs)
    except gym.error.Error as error:
        raise ConfigError(f"cannot make Gymnasium env {env_id!r}: {error}", field="env") from None
    except TypeError as error:
        raise ConfigError(
            f"--env-kwargs do not fit {env_id!r}: {error}", field="env-kwargs"
        ) from None


def train(
    map_name: Annotated[
        str | None, typer.Option("--map", "-m", help="A built-in map name or a map file.")
    ] = None,
    env_id: Annotated[
        str | None,
        typer.Option("--env", help="A Gymnasium id, e.g. FrozenLake-v1, CliffWalking-v1."),
    ] = None,
    env_kwargs: Annotated[
        str | None,
        typer.Option("--env-kwargs", help='JSON keywords for --env, e.g. \'{"map_name": "8x8"}\'.'),
    ] = None,
    algo: Annotated[
        str,
        typer.Option("--algo", help="q-learning, sarsa, expected-sarsa, double-q or monte-carlo."),
    ] = "q-learning",
    episodes: Annotated[int, typer.Option("--episodes", "-n", help="Training episodes.")] = 500,
    alpha: Annotated[float, typer.Option("--alpha", help="Learning rate α in (0, 1].")] = 0.1,
    gamma: GammaOption = 0.9,
    epsilon: Annotated[
        float, typer.Option("--epsilon", help="Exploration rate ε in [0, 1].")
    ] = 0.1,
    schedule: Annotated[
        str, typer.Option("--schedule", help="constant, linear, exponential, random or softmax.")
    ] = "constant",
    epsilon_min: Annotated[
        float, typer.Option("--epsilon-min", help="Floor of a decaying ε schedule.")
    ] = 0.01,
    temperature: Annotated[
        float, typer.Option("--temperature", help="Softmax temperature τ > 0.")
    ] = 1.0,
    max_steps: Annotated[
        int | None, typer.Option("--max-steps", help="Step cap per episode (default: the env's).")
    ] = None,
    seed: SeedOption = 0,
    backend: Annotated[str, typer.Option("--backend", help="auto, python or numba.")] = "auto",
    save: Annotated[
        str | None, typer.Option("--save", help="Save the run (.npz: Q-table, curves, metadata).")
    ] = None,
    export: Annotated[
        str | None, typer.Option("--export", help="Write q.csv, curves.csv and run.json into DIR.")
    ] = None,
    as_json: JsonFlag = False,
) -> None:
    """Train a learner on MAP (or a Gymnasium env) and show its Q-table, policy and path."""
    from rewardlab.agents import train as run_training

    env = make_env(map_name, env_id, env_kwargs)
    settings: dict[str, Any] = dict(
        algo=algo,
        episodes=episodes,
        seed=seed,
        alpha=alpha,
        gamma=gamma,
        epsilon=epsilon,
        schedule=schedule,
        epsilon_min=epsilon_min,
        temperature=temperature,
        max_steps=max_steps,
        backend=backend,
    )
    if as_json:
        result = run_training(env, **settings)
    else:
        with console().status(f"training {algo} for {episodes} episodes…"):
            result = run_training(env, **settings)
    saved = None
    if save is not None:
        from rewardlab.agents.saving import save_run

        saved = str(save_run(result, save))
    if export is not None:
        from rewardlab.agents.saving import export_run

        export_run(result, export)
    if as_json:
        print_json({**result.to_dict(), "saved": saved})
        return
    show_result(result)
    if saved:
        console().print(f"saved the run to {saved}")
    if export:
        console().print(f"wrote q.csv, curves.csv and run.json to {export}")


def show_result(result: Any) -> None:
    """Print a run the way a learner reads it: Q-table, policy on the grid, path, verdict."""
    from rewardlab.cli.grids import policy_grid, q_table_from_mdp

    out = console()
    out.print(
        f"[bold]{result.algo.replace('_', '-')}[/] on [bold]{result.env_name}[/]: "
        f"{len(result.returns)} episodes, {result.steps:,} steps in {result.seconds:.3f} s "
        f"({result.backend} backend)"
    )
    tail = max(1, len(result.returns) // 10)
    out.print(
        f"mean return of the last {tail} episodes: {result.returns[-tail:].mean():+.2f}; "
        f"goal reached in {result.successes.mean():.0%} of training episodes"
    )
    if result.mdp is None:
        out.print("(this env has no known model: no path or optimality check)")
        return
    out.print(q_table_from_mdp(result.mdp, result.q, limit=MAX_Q_ROWS))
    grid = policy_grid(result.mdp, result.policy)
    if grid:
        out.print("[bold]Greedy policy[/]")
        out.print(grid, markup=False)
    path = result.path
    labels = result.mdp.action_names
    steps = [f"{labels[a]} ({r:+g})" for a, r in zip(path.actions, path.rewards, strict=True)]
    out.print("[bold]Learned path[/]: " + (" → ".join(steps) if steps else "(none)"))
    evaluation = result.evaluate(100)
    verdict = "optimal" if result.optimal else "not optimal"
    out.print(
        f"[bold]Verdict[/]: {path.verdict()}; the greedy policy is [bold]{verdict}[/] "
        f"from the start (checked against value iteration, γ = {result.config.gamma:g}) and "
        f"picks an optimal action in {result.policy_agreement():.0%} of states; success rate "
        f"{evaluation.success_rate:.0%} over 100 greedy episodes."
    )
