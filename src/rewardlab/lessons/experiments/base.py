"""What an experiment is, what it returns, and the one way every experiment trains.

An experiment trains the same learner under a few settings ("arms"), each over several
seeds, measures each run with the same function, and states a two-line conclusion built
from the seeds' numbers, each with its 95 % interval (:mod:`.stats`), so the claim is
about many runs, never one lucky one, and says how sure it can be. Experiment modules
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
from rewardlab.lessons.experiments.stats import (
    LEVEL,
    Difference,
    Interval,
    Style,
    difference_said,
    estimate,
    mean_difference,
    mean_interval,
    said,
    share_difference,
    share_interval,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from rewardlab.agents.result import TrainResult

Measure = Callable[["TrainResult"], dict[str, float | bool]]
"""Numbers taken from one training run, e.g. ``{"reaches_goal": True, "path_steps": 8.0}``.
A ``bool`` is a yes/no outcome, summed up over seeds as a share (Wilson interval); a
``float`` is a number, summed up as a mean (t interval); NaN where it does not apply."""


@dataclass(frozen=True)
class Arm:
    """One setting of an experiment, trained once per seed."""

    label: str
    returns: NDArray[np.float64]
    """Return of every training episode, shape ``(n_seeds, episodes)``."""
    per_seed: dict[str, list[float]]
    """Each measure, one value per seed (a yes/no outcome as 1 or 0)."""
    shares: frozenset[str] = frozenset()
    """The measures that are yes/no outcomes per seed."""
    greedy_episodes: NDArray[np.int64] | None = None
    greedy_returns: NDArray[np.float64] | None = None
    """Each seed's greedy curve (the greedy policy's exact return as it learned, no
    exploring), shape ``(n_seeds, points)``, measured after ``greedy_episodes``."""

    def mean(self, measure: str) -> float:
        """The measure's mean over the seeds where it applies (a seed marks NaN where not)."""
        return self.interval(measure).mean

    def interval(self, measure: str) -> Interval:
        """The measure over the seeds with its 95 % interval: Wilson for a yes/no outcome,
        Student's t for a number."""
        values = self.per_seed[measure]
        return share_interval(values) if measure in self.shares else mean_interval(values)

    def difference(self, measure: str, other: Arm) -> Difference:
        """This arm's measure minus ``other``'s, with its 95 % interval: Newcombe's for two
        shares, Welch's t for two means."""
        if measure in self.shares:
            return share_difference(self.interval(measure), other.interval(measure))
        return mean_difference(self.per_seed[measure], other.per_seed[measure])

    def to_dict(self) -> dict[str, Any]:
        return {
            "label": self.label,
            "means": {name: self.mean(name) for name in self.per_seed},
            "intervals": {name: self.interval(name).to_dict() for name in self.per_seed},
            "per_seed": self.per_seed,
        }


def run_arm(
    label: str, env: Any, seeds: Sequence[int], measure: Measure, **train_settings: Any
) -> Arm:
    """Train on ``env`` once per seed with ``rewardlab.train`` and measure every run."""
    from rewardlab.agents.training import train

    returns: list[NDArray[np.float64]] = []
    greedy: list[NDArray[np.float64]] = []
    points: NDArray[np.int64] | None = None
    per_seed: dict[str, list[float]] = {}
    shares: set[str] = set()
    for seed in seeds:
        result = train(env, seed=seed, **train_settings)
        returns.append(result.returns)
        if result.greedy is not None:
            greedy.append(result.greedy.returns)
            points = result.greedy.episodes
        for name, value in measure(result).items():
            if isinstance(value, bool | np.bool_):
                shares.add(name)
            per_seed.setdefault(name, []).append(float(value))
    curve = np.asarray(greedy) if points is not None and len(greedy) == len(returns) else None
    return Arm(
        label, np.asarray(returns), per_seed, frozenset(shares), points if curve is not None
        else None, curve,
    )


class Stated:
    """The figures a conclusion states: each said in words with its interval, and kept.

    Saying a figure records it under ``findings[measure][arm label]`` (a comparison under
    ``findings[measure + "_difference"]["first − second"]``), so the JSON holds exactly the
    numbers the text gives. The first figure names its "95% interval"; the rest give the
    range alone.
    """

    def __init__(self) -> None:
        self.findings: dict[str, Any] = {}
        self._named = False

    def figure(
        self,
        arm: Arm,
        measure: str,
        *,
        style: Style | None = None,
        digits: int = 2,
        after: str = "",
    ) -> str:
        """``arm``'s ``measure`` with its interval: ``45% of 20 seeds (95% interval 26–66%)``
        (see :func:`~.stats.said`)."""
        interval = arm.interval(measure)
        self.findings.setdefault(measure, {})[arm.label] = interval.to_dict()
        named = self._name(ranged=interval.n > 1 and not interval.exact)
        return said(interval, style=style, digits=digits, after=after, named=named)

    def versus(
        self,
        first: Arm,
        second: Arm,
        measure: str,
        *,
        style: Style | None = None,
        digits: int = 2,
        more: str = "more",
        less: str = "less",
    ) -> str:
        """``first`` against ``second``: ``55 points more (31–72)``, or ``no clear difference
        (…)`` when the interval of the difference contains 0."""
        difference = first.difference(measure, second)
        key = f"{first.label} − {second.label}"
        self.findings.setdefault(f"{measure}_difference", {})[key] = difference.to_dict()
        named = self._name(ranged=not math.isnan(difference.low) and not difference.exact)
        return difference_said(
            difference, style=style, digits=digits, more=more, less=less, named=named
        )

    def _name(self, *, ranged: bool) -> bool:
        """Whether this figure names its "95% interval": the first one that shows a range."""
        named = ranged and not self._named
        self._named = self._named or ranged
        return named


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
    """The numbers the conclusion states, by name, for ``--json`` readers (see
    :class:`Stated`)."""
    more_metrics: tuple[tuple[str, str], ...] = ()
    """Further measures the conclusion leans on, ``(measure, label)``, a bar chart each."""
    curve_label: str = "total reward of the episode"
    """What the learning curves' y-axis shows."""

    def arm(self, label: str) -> Arm:
        for arm in self.arms:
            if arm.label == label:
                return arm
        raise ConfigError(f"no arm {label!r}; the arms are {', '.join(a.label for a in self.arms)}")

    def figure(self) -> Figure:
        """Learning curves (mean ± 1 s.d. over seeds) beside each measure the conclusion
        leans on, per arm, with its 95 % interval as the error bar."""
        from matplotlib.figure import Figure

        from rewardlab.plots import draw_band

        measures = ((self.metric, self.metric_label), *self.more_metrics)
        fig = Figure(figsize=(7 + 5 * len(measures), 4.8), layout="constrained")
        curves, *panels = fig.subplots(1, 1 + len(measures), width_ratios=(3, *[2] * len(measures)))
        greedy = False
        for index, arm in enumerate(self.arms):
            window = max(1, arm.returns.shape[1] // 30)
            colour = f"C{index}"
            draw_band(curves, arm.returns, label=arm.label, window=window, colour=colour)
            if arm.greedy_returns is not None and arm.greedy_episodes is not None:
                # The greedy policy's return tells what the robot learned; the training
                # return includes its exploring (on two-goals the two disagree).
                curves.plot(
                    arm.greedy_episodes, arm.greedy_returns.mean(axis=0), color=colour,
                    linestyle="--", linewidth=1.6, marker=".", markersize=4,
                    label=f"{arm.label}: greedy policy, no exploring (mean)",
                )
                greedy = True
        curves.set_xlabel("episode")
        curves.set_ylabel(self.curve_label)
        curves.set_title(
            "Training return (mean ± 1 s.d.)" + ("; dashed: greedy policy" if greedy else "")
        )
        curves.grid(alpha=0.3)
        curves.legend(loc="best", fontsize=8)
        for bars, (measure, label) in zip(panels, measures, strict=True):
            self._bars(bars, measure, label)
        fig.suptitle(self.title)
        return fig

    def _bars(self, bars: Any, measure: str, label: str) -> None:
        """Each arm's ``measure`` as a bar, its 95 % interval as the error bar; a number's
        bar carries its seeds as dots, and says how many seeds it rests on when fewer than
        all (a measure that does not apply to a seed is NaN there)."""
        intervals = [arm.interval(measure) for arm in self.arms]
        share = all(interval.share for interval in intervals)
        scale = 100.0 if share else 1.0
        means = np.array([scale * interval.mean for interval in intervals])
        lows = np.array([scale * (i.low if math.isfinite(i.low) else i.mean) for i in intervals])
        highs = np.array([scale * (i.high if math.isfinite(i.high) else i.mean) for i in intervals])
        colours = [f"C{i}" for i in range(len(self.arms))]
        labels = [arm.label for arm in self.arms]
        xs = np.arange(len(labels))
        spread = np.nan_to_num(np.vstack([means - lows, highs - means]))
        bars.bar(xs, np.nan_to_num(means), yerr=spread, color=colours, capsize=5, alpha=0.85)
        seeds = len(self.seeds)
        if not share:
            jitter = np.random.default_rng(0)
            for place, arm in enumerate(self.arms):
                values = np.asarray(arm.per_seed[measure], dtype=np.float64)
                values = values[~np.isnan(values)]
                offsets = jitter.uniform(-0.25, 0.25, values.size)
                bars.scatter(place + offsets, values, s=9, color="black", alpha=0.5, zorder=3)
                if values.size:
                    lows[place] = min(lows[place], values.min())
                    highs[place] = max(highs[place], values.max())
        bars.set_xticks(xs, labels, rotation=15, ha="right", fontsize=8)
        bars.set_ylabel(f"{label} (%)" if share else label)
        what = "Share" if share else "Mean (dots: seeds)"
        bars.set_title(f"{what} over {seeds} seeds, bars: {LEVEL}", fontsize=10)
        bars.grid(axis="y", alpha=0.3)
        bars.axhline(0, color="black", linewidth=0.8)
        for x, interval in enumerate(intervals):
            if math.isnan(interval.mean):
                continue
            text = estimate(interval)
            if interval.n < seeds:
                text += f"\n({interval.n} seeds)"
            below = interval.mean < 0
            bars.annotate(
                text,
                (x, lows[x] if below else highs[x]),
                ha="center",
                va="top" if below else "bottom",
                xytext=(0, -4 if below else 4),
                textcoords="offset points",
                fontsize=9,
            )
        # Room beyond the error bars and the dots for the numbers written there.
        finite = np.concatenate([lows, highs, [0.0]])
        finite = finite[np.isfinite(finite)]
        bottom, top = float(finite.min()), float(finite.max())
        room = 0.15 * (top - bottom or 1.0)
        bars.set_ylim(bottom - (room if bottom < 0 else 0.0), top + (room if top > 0 else 0.0))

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


def greedy_walk(result: TrainResult) -> dict[str, float | bool]:
    """The measures most experiments share: where the learned greedy walk ends (the goal
    only: a small goal is no success), its steps, and the return of late training."""
    path = result.path
    assert path is not None  # every experiment trains on a rewardlab world, which has a model
    return {
        "reaches_goal": path.reached_goal,
        "path_steps": float(path.steps),
        "late_return": float(np.mean(result.returns[-max(1, len(result.returns) // 10) :])),
    }
