"""Learners: the learner table, ``train()``, exploration schedules, results and run files.

Names load on first use (PEP 562), so that reading the learner table (the CLI's help, the
web schemas) does not import NumPy.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from rewardlab.agents.config import SCHEDULES, TDConfig
    from rewardlab.agents.learners import ALGORITHMS, LEARNERS, Learner, algorithm_name, learner
    from rewardlab.agents.result import Evaluation, TrainResult
    from rewardlab.agents.training import train

_HOMES = {
    "ALGORITHMS": "rewardlab.agents.learners",
    "LEARNERS": "rewardlab.agents.learners",
    "Learner": "rewardlab.agents.learners",
    "algorithm_name": "rewardlab.agents.learners",
    "learner": "rewardlab.agents.learners",
    "SCHEDULES": "rewardlab.agents.config",
    "TDConfig": "rewardlab.agents.config",
    "Evaluation": "rewardlab.agents.result",
    "TrainResult": "rewardlab.agents.result",
    "train": "rewardlab.agents.training",
}


def __getattr__(name: str) -> Any:
    if name in _HOMES:
        value = getattr(importlib.import_module(_HOMES[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'rewardlab.agents' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


__all__ = [
    "ALGORITHMS",
    "LEARNERS",
    "SCHEDULES",
    "Evaluation",
    "Learner",
    "TDConfig",
    "TrainResult",
    "algorithm_name",
    "learner",
    "train",
]
