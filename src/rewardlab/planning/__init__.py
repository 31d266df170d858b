"""Exact planners: the ground truth every learner is judged against."""

from rewardlab.planning.greedy import greedy_policy, optimal_action_mask
from rewardlab.planning.paths import Rollout, greedy_rollout
from rewardlab.planning.policy_iteration import policy_iteration
from rewardlab.planning.result import PlanResult
from rewardlab.planning.value_iteration import policy_evaluation, q_from_v, value_iteration

__all__ = [
    "PlanResult",
    "Rollout",
    "greedy_policy",
    "greedy_rollout",
    "optimal_action_mask",
    "policy_evaluation",
    "policy_iteration",
    "q_from_v",
    "value_iteration",
]
