"""`sweep`: algorithms × hyper-parameters × seeds, locally or on a Ray cluster, in one table."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from rewardlab.cli._common import JsonFlag, MapOption, console, print_json


def sweep(
    map_name: MapOption = "chapter",
    algo: Annotated[
        list[str] | None,
        typer.Option("--algo", help="A learner; repeat for several (default q_learning)."),
    ] = None,
    grid: Annotated[
        list[str] | None,
        typer.Option("--grid", help="NAME=V1,V2 to sweep, e.g. alpha=0.1,0.5; repeatable."),
    ] = None,
    seeds: Annotated[str, typer.Option("--seeds", help="Seeds per setting: 0-9, 3 or 0-4,7.")] = (
        "0-4"
    ),
    episodes: Annotated[int, typer.Option("--episodes", help="Episodes per run.")] = 500,
    backend: Annotated[
        str, typer.Option("--backend", help="Where runs go: processes (this machine) or ray.")
    ] = "processes",
    workers: Annotated[
        int | None, typer.Option("--workers", help="Processes (default: one per core).")
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option("--out", help="Write sweep.csv, sweep.json and sweep.png into this folder."),
    ] = None,
    as_json: JsonFlag = False,
) -> None:
    """Train every algorithm with every setting and seed; print one row per run."""
    from rewardlab.fast.parallel import parse_seed_range
    from rewardlab.fast.sweep import parse_grid
    from rewardlab.fast.sweep import sweep as run_sweep

    result = run_sweep(
        map_name,
        algos=algo or ["q_learning"],
        grid=parse_grid(grid or []),
        seeds=parse_seed_range(seeds),
        executor=backend,
        workers=workers,
        episodes=episodes,
    )
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "sweep.csv").write_text(result.to_csv(), encoding="utf-8")
        (out / "sweep.json").write_text(result.to_json(), encoding="utf-8")
        result.plot().savefig(out / "sweep.png", dpi=120)
    if as_json:
        print_json({"executor": result.executor, "rows": result.rows})
        return
    from rich.table import Table

    table = Table(title=f"Sweep on {map_name} ({result.executor})")
    columns = list(result.rows[0])
    for column in columns:
        table.add_column(column)
    for row in result.rows:
        table.add_row(*(f"{v:.3g}" if isinstance(v, float) else str(v) for v in row.values()))
    console().print(table)
