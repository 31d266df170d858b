"""Sutton & Barto's cliff walk and maximization bias, reproduced with rewardlab's learners."""

from __future__ import annotations

import math
import re
from pathlib import Path
from statistics import NormalDist

import numpy as np
import pytest
from scipy import stats

from rewardlab.lessons.experiments.cliff_walk import CLIFF_WALK, CliffResult
from rewardlab.lessons.experiments.max_bias import MAX_BIAS, bias_mdp
from rewardlab.planning import value_iteration


def wilson(k: int, n: int) -> tuple[float, float]:
    """The Wilson score interval, written out."""
    z = NormalDist().inv_cdf(0.975)
    p = k / n
    centre = (p + z**2 / (2 * n)) / (1 + z**2 / n)
    half = z * math.sqrt(p * (1 - p) / n + z**2 / (4 * n**2)) / (1 + z**2 / n)
    return centre - half, centre + half


def t_interval(values: list[float]) -> tuple[float, float]:
    ends = stats.ttest_1samp(values, 0.0).confidence_interval(0.95)
    return float(ends.low), float(ends.high)


def one_decimal(value: float, *, sign: bool = False) -> str:
    text = f"{value:+.1f}" if sign else f"{value:.1f}"
    return text.replace("-", "−")


def test_the_bias_mdp_prefers_right_and_pays_minus_point_one_on_the_left() -> None:
    mdp = bias_mdp()
    assert float(mdp.expected_reward()[1].mean()) == pytest.approx(-0.1, abs=1e-12)
    assert float(np.std(mdp.reward[1, 0])) == pytest.approx(1.0, abs=1e-12)
    plan = value_iteration(mdp, gamma=1.0)
    assert plan.q[0, 0] == pytest.approx(-0.1, abs=1e-12)  # left: 0, then −0.1 on average
    assert plan.q[0, 1] == 0.0 and plan.policy[0] != 0


@pytest.mark.slow
def test_sarsa_earns_more_online_and_q_learning_walks_the_edge() -> None:
    result = CLIFF_WALK.run()
    assert isinstance(result, CliffResult)  # Experiment.run is typed as the base result
    q_learning, sarsa = result.arm("Q-learning"), result.arm("SARSA")
    assert sarsa.mean("online_return") > -35 > -42 > q_learning.mean("online_return")
    assert q_learning.mean("edge_path") >= 0.9
    # A looping greedy path has no length to speak of: only paths that reach the goal
    # count toward the mean (mixing in the loops gave a meaningless 15.6).
    paths = result.findings["greedy_paths"]
    reached = sarsa.per_seed["path_reaches_goal"]
    assert paths["SARSA"]["paths_reaching_goal"] == sum(reached) == 16
    lengths = [
        s for s, goal in zip(sarsa.per_seed["goal_path_steps"], reached, strict=True) if goal
    ]
    assert paths["SARSA"]["mean_steps_of_those"] == pytest.approx(sum(lengths) / 16) == 17.125
    assert paths["Q-learning"] == {
        "seeds": 20,
        "paths_reaching_goal": 20,
        "mean_steps_of_those": 13.0,
    }
    # The conclusion gives each figure with its 95 % interval, computed here independently.
    low, high = wilson(16, 20)
    steps_low, steps_high = t_interval(lengths)
    assert (
        f"SARSA's reaches the goal in 80% ({round(100 * low)}–{round(100 * high)}%), in 17.1 "
        f"steps ({one_decimal(steps_low)}–{one_decimal(steps_high)}) on average"
    ) in result.conclusion
    online = {arm.label: arm.per_seed["online_return"] for arm in result.arms}
    for label, values in online.items():
        low, high = t_interval(values)
        said = (
            f"{label} {one_decimal(float(np.mean(values)), sign=True)} "
            f"({'95% interval ' if label == 'SARSA' else ''}"
            f"{one_decimal(low, sign=True)} to {one_decimal(high, sign=True)})"
        )
        assert said in result.conclusion
    gap = stats.ttest_ind(online["SARSA"], online["Q-learning"], equal_var=False)
    ends = gap.confidence_interval(0.95)
    difference = float(np.mean(online["SARSA"]) - np.mean(online["Q-learning"]))
    assert ends.low > 0
    assert (
        f"{one_decimal(difference)} higher for SARSA "
        f"({one_decimal(ends.low)}–{one_decimal(ends.high)})"
    ) in result.conclusion
    recorded = result.findings["online_return_difference"]["SARSA − Q-learning"]
    assert (recorded["low"], recorded["high"]) == pytest.approx((ends.low, ends.high))
    assert "edge in 100% of 20 seeds (84–100%)" in result.conclusion
    assert not re.search(r"-\d", result.conclusion)  # every minus is a true minus
    assert result.paths is not None and len(result.paths["Q-learning"]) == 14
    assert len(result.conclusion.splitlines()) == 2


@pytest.mark.slow
def test_double_q_learning_removes_the_maximization_bias() -> None:
    result = MAX_BIAS.run(seeds=200)
    q_learning, double_q = result.arm("Q-learning"), result.arm("Double Q-learning")
    assert q_learning.mean("early_left") > 0.3
    assert q_learning.mean("early_left") > 2 * double_q.mean("early_left")
    assert q_learning.mean("late_left") < 0.1 and double_q.mean("late_left") < 0.05
    # A has ten actions here (the book's has two), so the optimal ε-greedy rate is 1 %.
    assert result.findings["actions_in_a"] == bias_mdp().n_actions == 10
    assert result.findings["optimal_left_rate"] == pytest.approx(0.01)
    assert result.findings["book_optimal_left_rate"] == pytest.approx(0.05)
    assert "1%, not the book's 5%, because A has 10 actions" in result.conclusion
    # Each run's share of left moves is one number per run: a t interval over the runs.
    for arm in result.arms:
        low, high = t_interval(arm.per_seed["early_left"])
        recorded = result.findings["early_left"][arm.label]
        assert (recorded["low"], recorded["high"], recorded["n"]) == pytest.approx((low, high, 200))
        said = f"{round(100 * arm.mean('early_left'))}% "
        assert said in result.conclusion
        assert f"{round(100 * low)}–{round(100 * high)}%)" in result.conclusion
    gap = stats.ttest_ind(
        double_q.per_seed["early_left"], q_learning.per_seed["early_left"], equal_var=False
    ).confidence_interval(0.95)
    size = round(100 * (q_learning.mean("early_left") - double_q.mean("early_left")))
    fewer = f"{size} points fewer ({round(-100 * gap.high)}–{round(-100 * gap.low)})"
    assert gap.high < 0 and fewer in result.conclusion


def test_experiment_figures_render(tmp_path: Path) -> None:
    for experiment in (CLIFF_WALK, MAX_BIAS):
        result = experiment.run(seeds=2, episodes=30)
        path = tmp_path / f"{experiment.name}.png"
        result.figure().savefig(path)
        assert path.stat().st_size > 10_000
