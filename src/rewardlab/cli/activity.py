"""`activity N [FILE]`: check your work on the chapter's hands-on activities (8.16).

1. a reward table, given as ``--goal/--step/--wall/--danger`` (checked on ``--map``,
   the classroom by default); 2. a grid-world map file; 3. a Q-table saved with
   ``np.save`` (or as .csv/.txt numbers); 4. exploration vs exploitation, which points to
   the experiments that show it. Exit code 1 means the checker found a problem.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from rewardlab.cli._common import GammaOption, JsonFlag, console, print_json
from rewardlab.errors import ConfigError

REWARD_NAMES = ("goal", "step", "wall", "danger")
"""The reward-table options of activity 1, in the order the chapter lists them."""


def _reward(name: str, example: str) -> object:
    return typer.Option(f"--{name}", help=f"Your reward for: {example}.")


ACTIVITY_4 = (
    "Activity 4 is an explanation, so there is nothing to check. Gather evidence first:\n"
    "  rewardlab experiment no-exploration     ε = 0 settles for the small goal next to the start\n"
    "  rewardlab experiment too-much-exploration   ε = 1 finds everything and uses nothing\n"
    "Then say in your own words why a robot should sometimes try a new path."
)


def default_note(defaulted: list[str], rewards: object) -> str:
    """Activity 1: say which values were not given, so the check used the chapter's own."""
    if not defaulted:
        return ""
    values = ", ".join(f"{name} {getattr(rewards, name):+g}" for name in defaulted)
    if len(defaulted) == len(REWARD_NAMES):
        return (
            f"No values given, so this checks the chapter's default table ({values}). "
            "Give your own, e.g.: rewardlab activity 1 --goal 20 --step -1 --wall -3 --danger -15"
        )
    missing = " ".join(f"--{name}" for name in defaulted)
    return f"Not given ({missing}), so the chapter's defaults are used: {values}."


def activity(
    number: Annotated[int, typer.Argument(metavar="N", help="Activity number, 1 to 4.")],
    file: Annotated[
        Path | None,
        typer.Argument(
            metavar="[FILE]", help="Activity 2: a map file. Activity 3: a .npy/.csv file."
        ),
    ] = None,
    goal: Annotated[float | None, _reward("goal", "reaching the charging station")] = None,
    step: Annotated[float | None, _reward("step", "a move to a normal cell")] = None,
    wall: Annotated[float | None, _reward("wall", "bumping into a wall or desk")] = None,
    danger: Annotated[float | None, _reward("danger", "stepping on the wet floor")] = None,
    map_name: Annotated[
        str, typer.Option("--map", "-m", help="Activity 1: the map to try the table on.")
    ] = "classroom",
    gamma: GammaOption = 0.9,
    as_json: JsonFlag = False,
) -> None:
    """Check an activity: 1 reward table, 2 grid file, 3 Q-table file, 4 exploration."""
    from rewardlab.envs.rewards import Rewards
    from rewardlab.lessons import activities

    if number == 4:
        if as_json:
            print_json({"activity": 4, "title": "Exploration vs exploitation", "text": ACTIVITY_4})
        else:
            console().print(ACTIVITY_4, markup=False)
        return
    given = {"goal": goal, "step": step, "wall": wall, "danger": danger}
    rewards = Rewards(**{k: v for k, v in given.items() if v is not None})
    defaulted = [name for name, value in given.items() if value is None]
    note = ""
    if number == 1:
        report = activities.check_reward_table(rewards, map_name=map_name, gamma=gamma)
        note = default_note(defaulted, rewards)
    elif number in (2, 3):
        if file is None:
            what = "your map file" if number == 2 else "your Q-table saved with np.save"
            raise ConfigError(
                f"activity {number} checks a file: rewardlab activity {number} FILE ({what})"
            )
        if number == 2:
            report = activities.check_grid(file, rewards=rewards, gamma=gamma)
        else:
            report = activities.check_q_table(activities.load_table(file))
    else:
        raise ConfigError(f"there is no activity {number}; the chapter has activities 1 to 4")
    if as_json:
        extra = {"defaults_used": defaulted} if number == 1 else {}
        print_json({**report.to_dict(), **extra})
    else:
        out = console()
        out.print(f"[bold]Activity {report.activity}: {report.title}[/]")
        if note:
            out.print(note, markup=False, soft_wrap=True)
        marks = {"ok": "[green]✔[/]", "advice": "[yellow]![/]", "problem": "[red]✘[/]"}
        for finding in report.findings:
            out.print(f" {marks[finding.level]} {finding.message}", soft_wrap=True)
        if report.drawing:
            out.print("\nThe best robot's path:")
            out.print(report.drawing, markup=False, end="")
        verdict = "[green]passed[/]" if report.passed else "[red]not yet: fix the ✘ lines[/]"
        if number == 1 and len(defaulted) == len(REWARD_NAMES):
            verdict += " (the chapter's default table, not yours)"
        out.print(verdict)
    if not report.passed:
        raise typer.Exit(code=1)
