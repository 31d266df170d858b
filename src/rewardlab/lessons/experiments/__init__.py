"""Experiments you can run and see: the chapter's common mistakes (8.15), exploration (8.6),
and two of Sutton & Barto's classics (the cliff walk, maximization bias).

Each one trains with :func:`rewardlab.train` over several seeds, so its two-line
conclusion describes many runs: every figure it states comes with its 95 % interval over
the seeds, and a comparison whose interval contains 0 is said to show no clear difference
(:mod:`.stats`). Each draws a figure of the learning curves and the measures the
conclusion leans on, with those intervals as error bars. Run one with
``EXPERIMENTS["shaping"].run(seeds=10)`` or ``rewardlab experiment shaping``.

Adding an experiment is one import and one entry below. Write a module in this folder
that builds an :class:`Experiment` (importing from :mod:`.base`, never from this package,
so there is no import cycle)::

    # lessons/experiments/cliff_walk.py
    from rewardlab.lessons.experiments.base import Experiment, ExperimentResult, run_arm

    def _run(seeds: list[int], episodes: int) -> ExperimentResult: ...

    CLIFF_WALK = Experiment("cliff-walk", "SARSA vs Q-learning on the cliff",
                            "Sutton & Barto, Example 6.6", _run, episodes=500)

then add ``from rewardlab.lessons.experiments.cliff_walk import CLIFF_WALK`` and put
``CLIFF_WALK`` in the tuple that builds :data:`EXPERIMENTS`.
"""

from __future__ import annotations

from rewardlab.errors import ConfigError
from rewardlab.lessons.experiments.base import Arm, Experiment, ExperimentResult, run_arm
from rewardlab.lessons.experiments.cliff_walk import CLIFF_WALK
from rewardlab.lessons.experiments.exploration import (
    NO_EXPLORATION,
    TOO_FEW_EPISODES,
    TOO_MUCH_EXPLORATION,
)
from rewardlab.lessons.experiments.max_bias import MAX_BIAS
from rewardlab.lessons.experiments.rewards import NO_WALL_PENALTY, REWARD_PER_MOVE, SHAPING

EXPERIMENTS: dict[str, Experiment] = {
    experiment.name: experiment
    for experiment in (
        REWARD_PER_MOVE,
        SHAPING,
        NO_EXPLORATION,
        TOO_MUCH_EXPLORATION,
        TOO_FEW_EPISODES,
        NO_WALL_PENALTY,
        CLIFF_WALK,
        MAX_BIAS,
    )
}
"""Every experiment by name, in the order ``rewardlab experiment`` lists them."""


def experiment(name: str) -> Experiment:
    """The experiment called ``name``, or a ConfigError listing the ones there are."""
    try:
        return EXPERIMENTS[name]
    except KeyError:
        raise ConfigError(
            f"there is no experiment {name!r}; the experiments are {', '.join(EXPERIMENTS)}",
            field="name",
        ) from None


__all__ = ["EXPERIMENTS", "Arm", "Experiment", "ExperimentResult", "experiment", "run_arm"]
