"""What an experiment is, what it returns, and the one way every experiment trains.

An experiment trains the same learner under a few settings ("arms"), each over several
seeds, measures each run with the same function, and states a two-line conclusion built
from the means, so the claim is about many runs, never one lucky one. Experiment modules
import from here (not from the package ``__init__``), which keeps the registry free of
import cycles.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.checks import whole
from rewardlab.errors import ConfigError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from rewardlab.agents.result import TrainResult

Measure = Callable[["TrainResult"], dict[str, float]]
"""Numbers taken from one training run, e.g. ``{"reaches_goal": 1.0}``."""


@dataclass(frozen=True)
class Arm:
    """One setting of an experiment, trained once per seed."""

    label: str
    returns: NDArray[np.float64]
    """Return of every training episode, shape ``(n_seeds, episodes)``."""
    per_seed: dict[str, list[float]]
    """Each measure, one value per seed."""

    def mean(self, measure: str) -> float:
        """The measure's mean over the seeds where it applies (a seed marks NaN where not)."""
        values = np.asarray(self.per_seed[measure])
        applies = values[~np.isnan(values)]
        return float(applies.mean()) if applies.size else math.nan

    def to_dict(self) -> dict[str, Any]:
        return {
            "label": self.label,
            "means": {name: self.mean(name) for name in self.per_seed},
            "per_seed": self.per_seed,
        }


def run_arm(
    label: str, env: Any, seeds: Sequence[int], measure: Measure, **train_settings: Any
) -> Arm:
    """Train on ``env`` once per seed with ``rewardlab.train`` and measure every run."""
    from rewardlab.agents.training import train

    returns: list[NDArray[np.float64]] = []
    per_seed: dict[str, list[float]] = {}
    for seed in seeds:
        result = train(env, seed=seed, **train_settings)
        returns.append(result.returns)
        for name, value in measure(result).items():
            per_seed.setdefault(name, []).append(float(value))
    return Arm(label, np.asarray(returns), per_seed)


@dataclass(frozen=True)
class ExperimentResult:
    """Every arm's numbers, the conclusion drawn from them, and a figure of both."""

    name: str
    title: str
    seeds: list[int]
    arms: list[Arm]
    metric: str
    """The measure the bar chart shows and the conclusion leans on."""
    metric_label: str
    conclusion: str
    """Two lines: what was measured, then what to do about it (the chapter's correction)."""
    settings: dict[str, Any] = field(default_factory=dict)
    findings: dict[str, Any] = field(default_factory=dict)
    """The numbers the conclusion states, by name, for ``--json`` readers."""

    def arm(self, label: str) -> Arm:
        for arm in self.arms:
            if arm.label == label:
                return arm
        raise ConfigError(f"no arm {label!r}; the arms are {', '.join(a.label for a in self.arms)}")

    def figure(self) -> Figure:
        """Learning curves (mean ± band over seeds) beside the key measure per arm."""
        from matplotlib.figure import Figure

        from rewardlab.plots import draw_band

        fig = Figure(figsize=(12, 4.5), layout="constrained")
        curves, bars = fig.subplots(1, 2, width_ratios=(3, 2))
        for arm in self.arms:
            window = max(1, arm.returns.shape[1] // 30)
            draw_band(curves, arm.returns, label=arm.label, window=window)
        curves.set_xlabel("episode")
        curves.set_ylabel("total reward of the episode")
        curves.set_title("Training return (mean ± 1 s.d. over seeds)")
        curves.grid(alpha=0.3)
        curves.legend(loc="best", fontsize=8)
        labels = [arm.label for arm in self.arms]
        means = [arm.mean(self.metric) for arm in self.arms]
        values = [np.asarray(arm.per_seed[self.metric]) for arm in self.arms]
        # A share of yes/no outcomes is its own summary; a ±s.d. bar would leave [0, 1].
        binary = all(np.isin(v, (0.0, 1.0)).all() for v in values)
        spread = None if binary else [float(v.std()) for v in values]
        colours = [f"C{i}" for i in range(len(self.arms))]
        bars.bar(range(len(labels)), means, yerr=spread, color=colours, capsize=4)
        bars.set_xticks(range(len(labels)), labels, rotation=15, ha="right", fontsize=8)
        bars.set_ylabel(self.metric_label)
        bars.set_title(f"Mean over {len(self.seeds)} seeds" + ("" if binary else " (±1 s.d.)"))
        bars.grid(axis="y", alpha=0.3)
        bars.axhline(0, color="black", linewidth=0.8)
        for x, value in enumerate(means):
            below = value < 0
            bars.annotate(
                f"{value:.3g}",
                (x, value),
                ha="center",
                va="top" if below else "bottom",
                xytext=(0, -4 if below else 4),
                textcoords="offset points",
                fontsize=9,
            )
        fig.suptitle(self.title)
        return fig

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "title": self.title,
            "seeds": self.seeds,
            "settings": self.settings,
            "metric": self.metric,
            "arms": [arm.to_dict() for arm in self.arms],
            "findings": self.findings,
            "conclusion": self.conclusion,
        }


@dataclass(frozen=True)
class Experiment:
    """A named experiment: ``run(seeds=..., episodes=...)`` gives an :class:`ExperimentResult`."""

    name: str
    title: str
    section: str
    """Where the idea comes from, e.g. "8.15 Reward is poorly designed"."""
    runner: Callable[[list[int], int], ExperimentResult]
    """Does the work, given the seeds and the episodes per run."""
    episodes: int
    """Episodes per run when the caller does not say."""
    seeds: int = 10

    def run(self, *, seeds: int | None = None, episodes: int | None = None) -> ExperimentResult:
        """Run every arm over seeds ``0 … seeds−1``.

        Raises:
            ConfigError: fewer than 2 seeds (one run proves nothing) or episodes < 1.
        """
        n_seeds = self.seeds if seeds is None else seeds
        n_seeds = whole(n_seeds, "seeds", 2, why=" so the conclusion is not one lucky run")
        n_episodes = whole(self.episodes if episodes is None else episodes, "episodes", 1)
        return self.runner(list(range(n_seeds)), n_episodes)


def percent(fraction: float) -> str:
    """``0.95`` → ``"95%"``, for conclusions."""
    return f"{100 * fraction:.0f}%"


def greedy_walk(result: TrainResult) -> dict[str, float]:
    """The measures most experiments share: where the learned greedy walk ends."""
    path = result.path
    assert path is not None  # every experiment trains on a rewardlab world, which has a model
    return {
        "reaches_goal": float(path.reached_goal),
        "path_steps": float(path.steps),
        "late_return": float(np.mean(result.returns[-max(1, len(result.returns) // 10) :])),
    }
