"""`bench`: side-by-side speed figures (the usual env.step loop, our Python and numba kernels)."""

from __future__ import annotations

import sys
from typing import Annotated, Any

import typer

from rewardlab.cli._common import JsonFlag, print_json

SizeOption = Annotated[
    str,
    typer.Option("--size", help="full (the README's figures, about a minute) or tiny (seconds)."),
]


SMOKE_NOTE = (
    "SMOKE RUN (--size tiny): a few episodes each, checking that every side runs. Its "
    "speeds and ratios mean nothing; run `rewardlab bench` for real figures."
)


def bench(size: SizeOption = "full", as_json: JsonFlag = False) -> None:
    """Measure steps per second of each way to learn, and value iteration, on this machine."""
    from rewardlab.batch.bench import run_bench

    report = run_bench(size)
    if as_json:
        print_json(report)
        return
    # Plain text, never wrapped to the terminal's width: a Markdown table cut across two
    # lines is no table, and `rewardlab bench > file` would get rich's 80 columns.
    sys.stdout.write(markdown_tables(report) + "\n")


def markdown_tables(report: dict[str, Any]) -> str:
    """The report as Markdown tables (what the README shows)."""
    m = report["machine"]
    smoke = bool(report.get("smoke"))
    lines = [SMOKE_NOTE, ""] if smoke else []
    lines += [
        f"Machine: {m['cores']} cores, {m['cpu']}, Python {m['python']}; numba start "
        f"(import + load or compile): {report['numba_start_seconds']:.2f} s",
        "",
        "| Q-learning | usual env.step loop | rewardlab python | × usual | rewardlab numba "
        "| × usual |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for row in report["learning"]:
        lines.append(
            f"| {row['env']} | {_rate(row['usual'])} | {_rate(row['python'])} "
            f"| {row['python_ratio']:.0f}× | {_rate(row['numba'])} | {row['numba_ratio']:.0f}× |"
        )
    many = report["many_seeds"]
    lines += [
        "",
        f"| many seeds (numba) | seeds | 1 worker | {many['workers']} workers | speed-up |",
        "|---|---:|---:|---:|---:|",
        f"| {many['env']} | {many['seeds']} | {_rate(many['one_worker_steps_per_second'])} "
        f"| {_rate(many['all_workers_steps_per_second'])} | {many['speedup']:.2f}×"
        f"{' (smoke run)' if smoke else ''} |",
        "",
        "| value iteration (γ 0.9) | states | sweeps | seconds |",
        "|---|---:|---:|---:|",
    ]
    for row in report["value_iteration"]:
        grid, states, sweeps = row["grid"], row["states"], row["sweeps"]
        lines.append(f"| {grid} | {states} | {sweeps} | {row['seconds']:.3f} |")
    return "\n".join(lines)


def _rate(steps_per_second: float) -> str:
    """Steps per second, short: 61 k/s, 54.2 M/s."""
    if steps_per_second >= 1e6:
        return f"{steps_per_second / 1e6:.1f} M/s"
    return f"{steps_per_second / 1e3:.0f} k/s"
