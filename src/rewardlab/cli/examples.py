"""`examples`: run the chapter's Python examples and show their real output."""

from __future__ import annotations

from typing import Annotated

import typer

from rewardlab.cli._common import JsonFlag, SeedOption, console, print_json, print_listing


def examples(
    example_id: Annotated[
        str | None, typer.Argument(metavar="ID", help="Which example to run (omit to list them).")
    ] = None,
    seed: SeedOption = 0,
    as_json: JsonFlag = False,
) -> None:
    """List the chapter's examples, or run one (8.10, 8.11, 8.12, 8.13, activity-3)."""
    from rewardlab.lessons.examples import EXAMPLES, run_example

    if example_id is None:
        listing = [{"id": e.id, "section": e.section, "title": e.title} for e in EXAMPLES.values()]
        title = "The chapter's Python examples  (run one: rewardlab examples ID)"
        columns = {"id": "id", "section": "section", "title": "title"}
        print_listing("examples", listing, title, columns, as_json=as_json)
        return
    run = run_example(example_id, seed=seed)
    if as_json:
        print_json(run.to_dict())
        return
    from rich.panel import Panel
    from rich.syntax import Syntax

    out = console()
    example = run.example
    out.print(Panel(Syntax(example.code, "python"), title=f"{example.section} {example.title}"))
    out.print("[bold]Real output[/]" + (f" (seed {run.seed})" if run.seed is not None else ""))
    out.print(run.output, markup=False, end="")
    out.print("[bold]The chapter says[/]")
    out.print(example.chapter_output, markup=False, end="")
    if example.note:
        out.print(f"[italic]Why they differ:[/] {example.note}")
    if run.follow_up:
        out.print(run.follow_up, markup=False)
