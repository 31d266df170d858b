"""`train`: teach a robot with Q-learning (or SARSA, …) and show what it learned."""

from __future__ import annotations

import json
import warnings
from pathlib import Path
from typing import IO, Annotated, Any

import typer

from rewardlab.agents.learners import LEARNERS
from rewardlab.cli._common import GammaOption, JsonFlag, SeedOption, console, print_json
from rewardlab.cli.plot import check_folder
from rewardlab.errors import ConfigError

ALGORITHM_CHOICES = ", ".join(learner.cli_name for learner in LEARNERS.values())

MAX_Q_ROWS = 40
"""Q-table rows printed in the terminal; ``--json`` or ``--export`` give all of them."""
FIGURE_SUFFIXES = (".png", ".svg")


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
        # Gymnasium warns on stderr before raising (an old version, say); its message
        # reaches the learner once, inside our one error line.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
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
        typer.Option("--algo", help=f"The learner: {ALGORITHM_CHOICES}."),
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
    seeds: Annotated[
        str | None,
        typer.Option("--seeds", help="Train many seeds in parallel, e.g. 0-99 or 0-4,10."),
    ] = None,
    plot: Annotated[
        str | None,
        typer.Option("--plot", help="With --seeds: write the mean ± band curve (PNG or SVG)."),
    ] = None,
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
    if seeds is None and plot is not None:
        raise ConfigError("--plot draws the mean over --seeds; add --seeds, e.g. 0-9", field="plot")
    if seeds is not None and (save is not None or export is not None):
        raise ConfigError(
            "--save and --export keep one run; drop --seeds or use --seed", field="seeds"
        )
    if plot is not None:
        check_figure_path(plot)
    if export is not None:
        check_folder(Path(export), "--export", "q.csv, curves.csv and run.json")
    settings: dict[str, Any] = dict(
        algo=algo,
        episodes=episodes,
        alpha=alpha,
        gamma=gamma,
        epsilon=epsilon,
        schedule=schedule,
        epsilon_min=epsilon_min,
        temperature=temperature,
        max_steps=max_steps,
        backend=backend,
    )
    if seeds is not None:
        train_seeds(env, seeds, settings, plot=plot, as_json=as_json)
        return
    settings["seed"] = seed
    # A progress bar on the terminal; nothing but the JSON object with --json.
    result = run_training(env, **settings) if as_json else train_with_progress_bar(env, settings)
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


def train_seeds(
    env: Any, seeds: str, settings: dict[str, Any], *, plot: str | None, as_json: bool
) -> None:
    """Train one run per seed across the cores and report their mean and spread."""
    from rewardlab.batch.parallel import train_many

    if as_json:
        many = train_many(env, seeds=seeds, **settings)
    else:
        with console().status(f"training {settings['algo']} on seeds {seeds} across the cores…"):
            many = train_many(env, seeds=seeds, **settings)
    written = None
    if plot is not None:
        written = write_figure(many.plot(window=max(1, settings["episodes"] // 50)), Path(plot))
    summary = many.summary()
    if as_json:
        print_json({**summary, "plot": written})
        return
    tail = max(1, settings["episodes"] // 10)
    late = many.returns[:, -tail:].mean(axis=1)
    share = summary["optimal_share"]
    out = console()
    out.print(
        f"[bold]{LEARNERS[summary['algo']].label}[/] on [bold]{summary['env']}[/]: "
        f"{len(summary['seeds'])} seeds × {settings['episodes']} episodes, "
        f"{summary['steps']:,} steps in {summary['seconds']:.2f} s on {summary['workers']} "
        f"processes ({', '.join(summary['backends'])} backend)"
    )
    out.print(
        f"mean return of the last {tail} episodes: {late.mean():+.2f} ± {late.std():.2f} "
        f"(spread over seeds); worst seed {late.min():+.2f}, best {late.max():+.2f}"
    )
    if share is not None:
        out.print(f"greedy policy optimal for {share:.0%} of seeds (checked by value iteration)")
    if written:
        out.print(f"wrote the mean ± band curve to {written}")


def check_figure_path(plot: str) -> None:
    """Refuse a ``--plot`` path that could not be written, before any training starts."""
    path = Path(plot)
    if path.suffix.lower() not in FIGURE_SUFFIXES:
        raise ConfigError(
            f"--plot {plot} must end in .png or .svg (got {path.suffix or 'no suffix'!r}); "
            "e.g. --plot curve.png",
            field="plot",
        )
    if path.is_dir():
        raise ConfigError(
            f"--plot {plot} is a folder; give a file name such as {path / 'curve.png'}",
            field="plot",
        )
    folder = path.parent
    if not folder.is_dir():
        raise ConfigError(
            f"--plot {plot}: the folder {folder} does not exist; create it first "
            "or write the figure somewhere else",
            field="plot",
        )


def write_figure(figure: Any, path: Path) -> str:
    """Save ``figure`` to ``path`` atomically: a reader never sees half an image."""
    from rewardlab.agents.saving import atomic_write

    def write(file: IO[bytes]) -> None:
        figure.savefig(file, format=path.suffix.lower().lstrip("."))

    return str(atomic_write(path, write))


def train_with_progress_bar(env: Any, settings: dict[str, Any]) -> Any:
    """Train with a rich progress bar (episodes done, elapsed, time left)."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from rewardlab.agents import train as run_training

    out = console()
    if not out.is_terminal:
        # Piped output gets the results only, not a bar's control characters.
        return run_training(env, **settings)
    columns = (
        TextColumn("[bold]training {task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("episodes"),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
    )
    with Progress(*columns, console=out, transient=True) as bar:
        task = bar.add_task(str(settings["algo"]), total=settings["episodes"])

        def advance(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        return run_training(env, progress=advance, **settings)


def show_result(result: Any) -> None:
    """Print a run the way a learner reads it: Q-table, policy on the grid, path, verdict."""
    from rewardlab.agents.curves import late_count
    from rewardlab.cli.grids import policy_grid, q_table
    from rewardlab.envs.mdp import endings_said

    out = console()
    out.print(
        f"[bold]{LEARNERS[result.algo].label}[/] on [bold]{result.env_name}[/]: "
        f"{len(result.returns)} episodes, {result.steps:,} steps in {result.seconds:.3f} s "
        f"({result.backend} backend)"
    )
    tail = late_count(len(result.returns))
    out.print(
        f"last {tail} training episodes (exploring): mean return "
        f"{result.returns[-tail:].mean():+.2f}; {endings_said(result.late_endings(), result.mdp)}",
        markup=False,
    )
    if result.mdp is None:
        out.print("(this env has no known model: no path or optimality check)")
        return
    out.print(q_table(result.mdp, result.q, limit=MAX_Q_ROWS))
    grid = policy_grid(result.mdp, result.best_actions())
    if grid:
        out.print("[bold]Greedy policy[/] (↘ and the like: moves tied for best; ✛: three or more)")
        out.print(grid, markup=False)
    path = result.path
    labels = result.mdp.action_names
    steps = [f"{labels[a]} ({r:+g})" for a, r in zip(path.actions, path.rewards, strict=True)]
    out.print("[bold]Learned path[/]: " + (" → ".join(steps) if steps else "(none)"))
    evaluation = result.evaluate(100)
    out.print(
        f"[bold]Verdict[/]: the greedy walk {path.verdict()}; over 100 greedy test episodes "
        f"(no exploring) {endings_said(evaluation.endings, result.mdp)}."
    )
    if result.diagnosis is not None:
        out.print(f"[bold]Why[/]: {result.diagnosis.text}")
    out.print(
        f"It picks an optimal move in {result.policy_agreement():.0%} of the cells where it "
        f"decides (checked against value iteration, γ = {result.config.gamma:g})."
    )
