"""Sutton & Barto's cliff walk (Example 6.6): SARSA's safe path against Q-learning's edge.

Both learners explore with ε = 0.1 (α = 0.5, γ = 1). Q-learning learns the values of the
greedy policy, so it finds the shortest path right along the cliff, but while exploring it
keeps falling off (−100, back to the start): its online return is poor. SARSA learns the
values of the ε-greedy policy it follows, falls less, and learns a longer, safer path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from rewardlab.agents.learners import LEARNERS
from rewardlab.envs.maps import load_map
from rewardlab.lessons.experiments.base import Arm, Experiment, ExperimentResult, Stated, run_arm
from rewardlab.lessons.experiments.stats import LEVEL, said

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from rewardlab.agents.result import TrainResult

SETTINGS: dict[str, Any] = {"alpha": 0.5, "gamma": 1.0, "epsilon": 0.1}
EDGE_STEPS = 13
"""The shortest route: up from the start, 11 cells along the cliff's edge, down to the goal."""


def _measure(result: TrainResult) -> dict[str, float | bool]:
    path = result.path
    assert path is not None
    late = result.returns[_after(len(result.returns)) :]
    return {
        "online_return": float(np.mean(late)),
        "path_reaches_goal": path.reached_goal,
        # A greedy path that loops says nothing about the route's length: NaN, left out.
        "goal_path_steps": float(path.steps) if path.reached_goal else math.nan,
        "edge_path": path.reached_goal and path.steps == EDGE_STEPS,
    }


def _after(episodes: int) -> int:
    """The online return is measured after the first fifth of training."""
    return episodes // 5


def _goal_paths(arm: Arm) -> dict[str, Any]:
    """How many seeds' greedy paths reach the goal, and how long those paths are."""
    reached = int(sum(arm.per_seed["path_reaches_goal"]))
    return {
        "seeds": len(arm.per_seed["path_reaches_goal"]),
        "paths_reaching_goal": reached,
        "mean_steps_of_those": arm.mean("goal_path_steps") if reached else None,
    }


@dataclass(frozen=True)
class CliffResult(ExperimentResult):
    """The cliff walk's numbers plus one learned path per learner, for the picture."""

    paths: dict[str, list[int]] | None = None

    def figure(self) -> Figure:
        """Online return per episode (mean over seeds) and the two learned paths."""
        from matplotlib.figure import Figure

        from rewardlab.plots import draw_band

        fig = Figure(figsize=(12, 7), layout="constrained")
        curves, grid = fig.subplots(2, 1, height_ratios=(3, 2))
        start = _after(self.arms[0].returns.shape[1])
        for arm in self.arms:
            online = said(arm.interval("online_return"), style="signed", digits=1, named=False)
            label = f"{arm.label}: {online} after episode {start}"
            draw_band(curves, arm.returns, label=label, window=10)
        curves.axvline(start, color="grey", linestyle=":", linewidth=1)
        curves.set_ylim(-110, 0)
        curves.set_xlabel("episode")
        curves.set_ylabel("sum of rewards during the episode")
        curves.set_title(
            f"Online return (ε = 0.1), mean ± 1 s.d. over {len(self.seeds)} seeds; "
            f"legend: mean after episode {start}, {LEVEL}"
        )
        curves.grid(alpha=0.3)
        curves.legend(loc="lower right")
        rows, cols = 4, 12
        grid.set_xlim(-0.5, cols - 0.5)
        grid.set_ylim(rows - 0.5, -0.5)
        grid.set_aspect("equal")
        grid.set_xticks([])
        grid.set_yticks([])
        for col in range(1, cols - 1):
            grid.add_patch(_cell(3, col, "#d9534f"))
            grid.text(col, 3, "cliff" if col == 5 else "", ha="center", va="center", color="white")
        grid.text(0, 3, "S", ha="center", va="center", fontsize=14, weight="bold")
        grid.text(cols - 1, 3, "G", ha="center", va="center", fontsize=14, weight="bold")
        for (label, states), colour, shift in zip(
            (self.paths or {}).items(), ("C0", "C1"), (-0.12, 0.12), strict=False
        ):
            ys = [s // cols + shift for s in states]
            xs = [s % cols for s in states]
            grid.plot(
                xs, ys, "-o", color=colour, lw=2.5, ms=4, label=f"{label}: {len(states) - 1} steps"
            )
        grid.legend(loc="upper center", bbox_to_anchor=(0.5, -0.02), ncol=2, frameon=False)
        grid.set_title("Greedy paths learned by seed 0")
        fig.suptitle(self.title)
        return fig


def _cell(row: int, col: int, colour: str) -> object:
    from matplotlib.patches import Rectangle

    return Rectangle((col - 0.5, row - 0.5), 1, 1, color=colour)


_ARMS = tuple((LEARNERS[name].label, name) for name in ("q_learning", "sarsa"))


def _cliff_walk(seeds: list[int], episodes: int) -> CliffResult:
    world = load_map("cliff")
    settings = {"episodes": episodes, **SETTINGS}
    arms = [run_arm(label, world, seeds, _measure, algo=algo, **settings) for label, algo in _ARMS]
    q_learning, sarsa = arms
    from rewardlab.agents.training import train

    paths = {}
    for label, algo in _ARMS:
        path = train(world, algo=algo, seed=seeds[0], **settings).path
        assert path is not None
        paths[label] = path.states
    goal_paths = {arm.label: _goal_paths(arm) for arm in arms}
    conclusion, findings = cliff_walk_conclusion(q_learning, sarsa)
    return CliffResult(
        "cliff-walk",
        "Cliff walk: SARSA vs Q-learning (Sutton & Barto, Example 6.6)",
        seeds,
        arms,
        "online_return",
        "mean online return (episodes after the first fifth)",
        conclusion,
        {"map": "cliff", **settings},
        {**findings, "greedy_paths": goal_paths},
        paths=paths,
    )


def cliff_walk_conclusion(q_learning: Arm, sarsa: Arm) -> tuple[str, dict[str, Any]]:
    """The two lines and their findings, from the Q-learning and the SARSA arm."""
    stated = Stated()
    n = len(sarsa.per_seed["path_reaches_goal"])

    def online(arm: Arm) -> str:
        return stated.figure(arm, "online_return", style="signed", digits=1)

    finding = (
        "Online return after the first fifth of training (the book's figure: about −25 vs "
        f"−50): SARSA {online(sarsa)}, Q-learning {online(q_learning)}, "
        + stated.versus(
            sarsa,
            q_learning,
            "online_return",
            digits=1,
            more="higher for SARSA",
            less="lower for SARSA",
        )
        + f"; Q-learning's greedy path is the {EDGE_STEPS}-step edge in "
        f"{stated.figure(q_learning, 'edge_path', after=f' of {n} seeds')}, SARSA's reaches the "
        f"goal in {stated.figure(sarsa, 'path_reaches_goal')}"
    )
    reached = sarsa.interval("goal_path_steps").n
    if reached:
        steps = stated.figure(sarsa, "goal_path_steps", digits=1, after=" steps")
        finding += f", in {steps} on average"
    if reached == 0:
        finding += " (they loop)."
    elif reached < n:
        finding += " (the others loop)."
    else:
        finding += "."
    correction = (
        "Off-policy Q-learning learns the best path but pays for exploring next to the cliff; "
        "on-policy SARSA learns a path that is safe while it still explores."
    )
    return f"{finding}\n{correction}", stated.findings


CLIFF_WALK = Experiment(
    "cliff-walk",
    "Cliff walk: SARSA vs Q-learning",
    "Sutton & Barto, Example 6.6 (8.6 exploration has a price)",
    _cliff_walk,
    episodes=500,
    seeds=20,
)
