"""`activity N [FILE]`: check your work on the chapter's hands-on activities (8.16).

1. a reward table, from ``--table FILE`` and/or ``--goal/--step/--wall/--danger/--small-goal``,
   tried on ``--map`` (the classroom by default); 2. a grid-world map file, with a reward
   table tried on it the same way; 3. a Q-table saved with ``np.save`` (or as .csv/.txt
   numbers); 4. exploration vs exploitation, which points to the experiments that show it.
The chapter's mini project, the Robot Path Learner, is ``rewardlab path``.

Exit code 1 means the checker found a problem; 2 a usage error, e.g. an option the
activity does not take or a file it cannot read (one line on stderr).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from rewardlab.cli._common import GammaOption, JsonFlag, console, print_json
from rewardlab.errors import ConfigError

REWARD_OPTIONS = {
    "goal": "--goal",
    "step": "--step",
    "wall": "--wall",
    "danger": "--danger",
    "small_goal": "--small-goal",
}
"""Each reward-table event and its option, in the order the chapter's table lists them."""
EVENT_WHEN = {
    "goal": "reaches the goal (G)",
    "step": "moves to a normal cell",
    "wall": "bumps into a wall or the edge",
    "danger": "steps on danger (X)",
    "small_goal": "reaches the small goal (g)",
}
"""What each event is, for the reward table the learner sees."""
OPTION_OF_PARAMETER = {
    "file": "FILE",
    "table": "--table",
    **REWARD_OPTIONS,
    "map_name": "--map",
    "gamma": "--gamma",
    "as_json": "--json",
}
_TABLE_OPTIONS = ("--table", *REWARD_OPTIONS.values())
TAKES: dict[int, tuple[str, ...]] = {
    1: (*_TABLE_OPTIONS, "--map", "--gamma", "--json"),
    2: ("FILE", *_TABLE_OPTIONS, "--gamma", "--json"),
    3: ("FILE", "--json"),
    4: ("--json",),
}
"""What each activity uses; anything else given is refused by name rather than ignored."""
MINI_PROJECT = "the mini project, the Robot Path Learner, is `rewardlab path`"

ACTIVITY_4 = (
    "Activity 4 is an explanation, so there is nothing to check. Gather evidence first:\n"
    "  rewardlab experiment no-exploration     ε = 0 settles for the small goal next to the start\n"
    "  rewardlab experiment too-much-exploration   ε = 1 finds everything and uses nothing\n"
    "Then say in your own words why a robot should sometimes try a new path."
)
TABLE_HELP = (
    'Activities 1 and 2: your reward table as a file, .json ({"goal": 10, "step": -1}), '
    ".toml (goal = 10, one per line) or .csv (rows event,reward,reason like the chapter's "
    "table). Events: goal, step, wall, danger, small_goal; left out, the map's default. "
    "Options such as --goal override the file."
)


def _reward(name: str, example: str) -> Any:
    return typer.Option(REWARD_OPTIONS[name], help=f"Your reward for: {example}.")


def _listing(options: tuple[str, ...]) -> str:
    if len(options) == 1:
        return f"only {options[0]}"
    return f"{', '.join(options[:-1])} and {options[-1]}"


def refuse_unused(number: int, given: list[str]) -> None:
    """Refuse, by name, the first option given that activity ``number`` does not use."""
    for option in given:
        if option not in TAKES[number]:
            hint = "; give a reward table file with --table FILE" if option == "FILE" else ""
            raise ConfigError(
                f"{option} does not apply to activity {number}; it takes "
                f"{_listing(TAKES[number])}{hint}",
                field=option.lstrip("-"),
            )


def _given_options(ctx: typer.Context) -> list[str]:
    # By the source's name: Typer carries its own copy of click, so its enum is not click's.
    sources = {name: ctx.get_parameter_source(name) for name in OPTION_OF_PARAMETER}
    return [
        OPTION_OF_PARAMETER[name]
        for name, source in sources.items()
        if source is not None and source.name != "DEFAULT"
    ]


def table_values(
    table: Path | None, flags: dict[str, float | None]
) -> tuple[dict[str, float], dict[str, str]]:
    """The learner's rewards (the file's, then the options over them) and where each came from."""
    from rewardlab.lessons import activities

    values: dict[str, float] = {}
    sources: dict[str, str] = {}
    if table is not None:
        values = activities.load_reward_table(table)
        sources = dict.fromkeys(values, table.name)
    for name, value in flags.items():
        if value is not None:
            values[name], sources[name] = value, REWARD_OPTIONS[name]
    return values, sources


def default_note(report: Any, map_name: str) -> str:
    """Activity 1 with nothing given: say whose table was checked, and how to give yours."""
    from rewardlab.envs.numbers import reward
    from rewardlab.envs.rewards import Rewards

    rewards = report.details["rewards"]
    values = ", ".join(f"{name} {reward(rewards[name])}" for name in report.details["events"])
    whose = (
        "the chapter's default table"
        if rewards == Rewards().as_dict()
        else f"the {map_name} map's own table"
    )
    return (
        f"No values given, so this checks {whose} ({values}). Give your own: rewardlab "
        "activity 1 --table my-rewards.json, or e.g. --goal 20 --step -1 --wall -3 --danger -15"
    )


def reward_table_view(report: Any, sources: dict[str, str]) -> Any:
    """The reward table the robot was judged under, with where each value came from."""
    from rich.table import Table

    from rewardlab.envs.numbers import reward

    rewards = report.details["rewards"]
    shown = [*report.details["events"], *(n for n in sources if n not in report.details["events"])]
    table = Table(title="Your reward table")
    table.add_column("event")
    table.add_column("when the robot…")
    table.add_column("reward", justify="right")
    table.add_column("from")
    for name in shown:
        table.add_row(name, EVENT_WHEN[name], reward(rewards[name]), sources.get(name, "default"))
    return table


MARKS = {"ok": "[green]✔[/]", "advice": "[yellow]![/]", "problem": "[red]✘[/]"}


def show_report(report: Any, sources: dict[str, str], note: str) -> None:
    """The report as a learner reads it: the map, the table, what the best robot does, its path."""
    out = console()
    where = f" on the {report.details['map']} map" if report.activity == 1 else ""
    out.print(f"[bold]Activity {report.activity}: {report.title}{where}[/]")
    if note:
        out.print(note, markup=False, soft_wrap=True)
    about_map = [f for f in report.findings if f.about == "map"]
    for finding in about_map:
        out.print(f" {MARKS[finding.level]} {finding.message}", soft_wrap=True)
    if "rewards" in report.details:
        out.print(reward_table_view(report, sources))
        gamma = report.details["gamma"]
        out.print(f"What the best robot does under this table (value iteration, γ = {gamma:g}):")
    elif report.activity == 2:
        out.print("Your reward table is tried once the map follows the rules.")
    for finding in report.findings:
        if finding.about != "map":
            out.print(f" {MARKS[finding.level]} {finding.message}", soft_wrap=True)
    if report.drawing:
        from rewardlab.envs.render import LEGEND

        out.print("\nThe best robot's path:")
        out.print(report.drawing, markup=False, end="")
        out.print(LEGEND, markup=False)
    verdict = "[green]passed[/]" if report.passed else "[red]not yet: fix the ✘ lines[/]"
    if note:
        verdict += " (the default table, not yours)"
    out.print(verdict)


def activity(
    ctx: typer.Context,
    number: Annotated[
        int,
        typer.Argument(
            metavar="N", help="Activity number, 1 to 4 (the mini project: rewardlab path)."
        ),
    ],
    file: Annotated[
        Path | None,
        typer.Argument(
            metavar="FILE", help="Activity 2: a map file. Activity 3: a .npy/.csv file."
        ),
    ] = None,
    table: Annotated[Path | None, typer.Option("--table", "-t", help=TABLE_HELP)] = None,
    goal: Annotated[float | None, _reward("goal", "reaching the goal (charging station)")] = None,
    step: Annotated[float | None, _reward("step", "a move to a normal cell")] = None,
    wall: Annotated[float | None, _reward("wall", "bumping into a wall or desk")] = None,
    danger: Annotated[float | None, _reward("danger", "stepping on danger (wet floor)")] = None,
    small_goal: Annotated[float | None, _reward("small_goal", "reaching a small goal")] = None,
    map_name: Annotated[
        str,
        typer.Option("--map", "-m", help="Activity 1: the map to try the table on (name or file)."),
    ] = "classroom",
    gamma: GammaOption = 0.9,
    as_json: JsonFlag = False,
) -> None:
    """Check an activity: 1 reward table, 2 grid file, 3 Q-table file, 4 exploration.

    Examples: rewardlab activity 1 --table my-rewards.json; rewardlab activity 1 --goal 4;
    rewardlab activity 2 my-grid.txt --danger -20; rewardlab activity 3 q_table.npy.
    The chapter's mini project, the Robot Path Learner, is rewardlab path.
    """
    from rewardlab.lessons import activities

    if number not in TAKES:
        raise ConfigError(
            f"there is no activity {number}; the chapter has activities 1 to 4, and {MINI_PROJECT}"
        )
    refuse_unused(number, _given_options(ctx))
    if number == 4:
        if as_json:
            print_json({"activity": 4, "title": "Exploration vs exploitation", "text": ACTIVITY_4})
        else:
            console().print(ACTIVITY_4, markup=False)
        return
    flags = {"goal": goal, "step": step, "wall": wall, "danger": danger, "small_goal": small_goal}
    note = ""
    sources: dict[str, str] = {}
    if number == 1:
        values, sources = table_values(table, flags)
        report = activities.check_reward_table(values, map_name=map_name, gamma=gamma)
        note = "" if values else default_note(report, map_name)
    elif file is None:
        what = "your map file" if number == 2 else "your Q-table saved with np.save"
        raise ConfigError(
            f"activity {number} checks a file: rewardlab activity {number} FILE ({what})"
        )
    elif number == 2:
        values, sources = table_values(table, flags)
        report = activities.check_grid(file, rewards=values, gamma=gamma)
    else:
        report = activities.check_q_table(activities.load_table(file))
    if as_json:
        print_json({**report.to_dict(), **({"sources": sources} if sources else {})})
    else:
        show_report(report, sources, note)
    if not report.passed:
        raise typer.Exit(code=1)
