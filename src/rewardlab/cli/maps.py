"""`maps`, `show` and `solve`: look at the built-in worlds and solve them exactly."""

from __future__ import annotations

from typing import Annotated, Any

import typer

from rewardlab.cli._common import GammaOption, JsonFlag, MapOption, console, print_json


def maps(as_json: JsonFlag = False) -> None:
    """List the built-in maps and what each one teaches."""
    from rewardlab.envs.maps import load_map, map_names, map_summary

    entries: list[dict[str, Any]] = []
    for name in map_names():
        world = load_map(name)
        rows, cols = world.shape
        entries.append({"name": name, "rows": rows, "cols": cols, "summary": map_summary(name)})
    if as_json:
        print_json({"maps": entries})
        return
    from rich.table import Table

    table = Table(title="Built-in maps")
    for column in ("name", "size", "what it teaches"):
        # Wrap, never crop: with the default "ellipsis", rich (15.0) cuts the last letter of
        # a wrapped line holding a wide emoji (⭐, 🏁) — Text.rstrip_end counts characters,
        # not cells, so a trailing space survives and the line looks one cell too long;
        # "fold" trims only that space.
        table.add_column(column, overflow="fold")
    for entry in entries:
        table.add_row(entry["name"], f"{entry['rows']} × {entry['cols']}", entry["summary"])
    console().print(table)


def show(map_name: MapOption = "chapter", as_json: JsonFlag = False) -> None:
    """Draw a map with its reward table."""
    from rewardlab.envs.layout import SMALL_GOAL
    from rewardlab.envs.maps import load_map
    from rewardlab.envs.render import LEGEND

    world = load_map(map_name)
    rewards = world.rewards.as_dict()
    if as_json:
        # Grid worlds are built from map text; the line is not, and says so with null.
        text = world.spec().get("map")
        print_json(
            {"name": world.name, "shape": list(world.shape), "map": text, "rewards": rewards}
        )
        return
    out = console()
    out.print(f"[bold]{world.name}[/]  {world.shape[0]} × {world.shape[1]}")
    out.print(world.render())
    out.print(LEGEND)
    # Each reward the map can pay: the small goal's only where the map has one.
    shown = ("goal", "small_goal", "step", "wall", "danger")
    has = {"small_goal": any(SMALL_GOAL in row for row in world.rows())}
    paid = [k for k in shown if has.get(k, True)]
    out.print(
        "rewards: " + "  ".join(f"{k.replace('_', ' ')} {rewards[k]:+g}" for k in paid),
        markup=False,
    )
    rules = world.rules()
    if rules:  # the line has no rules, and its picture stays the chapter's
        shown_rules = {**rules, "max steps": world.max_steps}
        out.print("  ".join(f"{name}: {_setting(value)}" for name, value in shown_rules.items()))


def _setting(value: object) -> str:
    """A rule's value as ``show`` prints it: numbers without trailing zeros."""
    return f"{value:g}" if isinstance(value, float) else str(value)


def solve(
    map_name: MapOption = "chapter",
    gamma: GammaOption = 0.9,
    method: Annotated[
        str, typer.Option("--method", help="value-iteration or policy-iteration.")
    ] = "value-iteration",
    as_json: JsonFlag = False,
) -> None:
    """Solve MAP exactly and show the optimal values and policy."""
    from rewardlab.cli.grids import value_table
    from rewardlab.envs.display import ties_of
    from rewardlab.envs.maps import load_map
    from rewardlab.errors import ConfigError
    from rewardlab.planning import policy_iteration, value_iteration

    planners = {"value-iteration": value_iteration, "policy-iteration": policy_iteration}
    if method not in planners:
        raise ConfigError(f"--method must be one of {', '.join(planners)}; got {method!r}")
    world = load_map(map_name)
    plan = planners[method](world, gamma=gamma)
    if as_json:
        print_json({"map": world.name, **plan.to_dict()})
        return
    out = console()
    title = f"{world.name}: optimal values and policy (γ = {gamma:g}, {plan.iterations} sweeps)"
    out.print(value_table(world, plan.v, ties_of(plan.mdp, plan.optimal_actions()), title))
    start = world.start_state
    out.print(f"value of the start state: [bold]{plan.v[start]:.4f}[/]")
    tied = sum(len(moves) > 1 for moves in ties_of(plan.mdp, plan.optimal_actions()))
    if tied:
        out.print(
            f"{tied} cell{'s have' if tied != 1 else ' has'} several arrows: there the best "
            "moves tie (equally good)"
        )
