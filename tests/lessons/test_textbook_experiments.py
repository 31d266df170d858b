"""Sutton & Barto's cliff walk and maximization bias, reproduced with rewardlab's learners."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rewardlab.lessons.experiments.cliff_walk import CLIFF_WALK, CliffResult
from rewardlab.lessons.experiments.max_bias import MAX_BIAS, bias_mdp
from rewardlab.planning import value_iteration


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
    assert "SARSA's reaches the goal in 16 of 20 seeds, in 17.1 steps" in result.conclusion
    assert result.paths is not None and len(result.paths["Q-learning"]) == 14
    assert "SARSA" in result.conclusion and len(result.conclusion.splitlines()) == 2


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


def test_experiment_figures_render(tmp_path: Path) -> None:
    for experiment in (CLIFF_WALK, MAX_BIAS):
        result = experiment.run(seeds=2, episodes=30)
        path = tmp_path / f"{experiment.name}.png"
        result.figure().savefig(path)
        assert path.stat().st_size > 10_000
