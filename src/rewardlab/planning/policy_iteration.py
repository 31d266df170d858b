"""Policy iteration: evaluate the policy, make it greedy, repeat until it stops changing."""

from __future__ import annotations

from typing import Any

import numpy as np

from rewardlab.envs.convert import as_mdp
from rewardlab.errors import ConvergenceError
from rewardlab.planning.greedy import optimal_action_mask
from rewardlab.planning.reach import policy_toward_an_end
from rewardlab.planning.result import PlanResult
from rewardlab.planning.value_iteration import check_gamma, policy_evaluation


def policy_iteration(
    model: Any, *, gamma: float = 0.9, tolerance: float = 1e-10, max_iterations: int = 1_000
) -> PlanResult:
    """Policy iteration (Sutton & Barto §4.3).

    Starts from a policy that heads for an episode's end by the fewest moves (so it has
    finite values even with γ = 1); each round evaluates the policy exactly (to
    ``tolerance``) and switches every state to a greedy action, keeping the current action
    when it is still among the best so the loop cannot cycle between equal actions.

    Args:
        model: a TabularMDP, rewardlab world, map name or Gymnasium env with a model.
        gamma: discount factor in [0, 1].
        tolerance: accuracy of each policy evaluation.
        max_iterations: improvement rounds allowed.

    Returns:
        Values, Q-values and the final (optimal) policy.

    Raises:
        ConvergenceError: the policy still changes after ``max_iterations`` rounds.
    """
    gamma = check_gamma(gamma)
    mdp = as_mdp(model)
    policy = policy_toward_an_end(mdp)
    for iteration in range(1, max_iterations + 1):
        evaluation = policy_evaluation(mdp, policy, gamma=gamma, tolerance=tolerance)
        best = optimal_action_mask(evaluation.q, 1e-8)
        keep = best[np.arange(mdp.n_states), policy]
        improved = np.where(keep, policy, np.argmax(best, axis=1))
        if np.array_equal(improved, policy):
            final = np.where(mdp.terminal_mask, -1, policy)
            return PlanResult(
                evaluation.v, evaluation.q, final, gamma, iteration, "policy_iteration", mdp
            )
        policy = improved
    raise ConvergenceError(f"policy iteration still changing after {max_iterations} rounds")
