"""Learners, one file each: Q-learning, SARSA, Expected SARSA, Double Q, Monte Carlo."""

from rewardlab.agents.config import ALGORITHMS, SCHEDULES, TDConfig, algorithm_name
from rewardlab.agents.double_q import double_q
from rewardlab.agents.expected_sarsa import expected_sarsa
from rewardlab.agents.monte_carlo import monte_carlo
from rewardlab.agents.q_learning import q_learning
from rewardlab.agents.result import Evaluation, TrainResult
from rewardlab.agents.sarsa import sarsa
from rewardlab.agents.train import train

LEARNERS = {
    "q_learning": q_learning,
    "sarsa": sarsa,
    "expected_sarsa": expected_sarsa,
    "double_q": double_q,
}
"""The TD learners that run on the kernels, by name."""

__all__ = [
    "ALGORITHMS",
    "LEARNERS",
    "SCHEDULES",
    "Evaluation",
    "TDConfig",
    "TrainResult",
    "algorithm_name",
    "double_q",
    "expected_sarsa",
    "monte_carlo",
    "q_learning",
    "sarsa",
    "train",
]
