"""What a planner returns: values, Q-values and a greedy policy, all exact."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.display import model_picture, ties_of
from rewardlab.envs.mdp import TabularMDP
from rewardlab.envs.svg import figure
from rewardlab.planning.greedy import TIE_TOLERANCE, optimal_action_mask
from rewardlab.planning.paths import greedy_rollout


@dataclass(frozen=True, eq=False)
class PlanResult:
    """Exact values of an MDP under a discount ``gamma``."""

    v: NDArray[np.float64]
    """State values, shape ``(n_states,)``."""
    q: NDArray[np.float64]
    """Action values, shape ``(n_states, n_actions)``."""
    policy: NDArray[np.int64]
    """Greedy action per state (the first of equal best ones); −1 for terminal and wall states."""
    gamma: float
    iterations: int
    algorithm: str
    mdp: TabularMDP

    def __repr__(self) -> str:
        start = self.mdp.start_state
        return (
            f"<PlanResult {self.algorithm} on {self.mdp.name!r}, gamma={self.gamma:g}, "
            f"{self.iterations} sweeps: V(start)={self.v[start]:+.4g}>"
        )

    def _repr_html_(self) -> str:
        """The exact values, every optimal move and the optimal walk, drawn on the grid."""
        walk = greedy_rollout(self.mdp, self.q, exact=True)
        picture = model_picture(
            self.mdp,
            values=self.v.tolist(),
            ties=ties_of(self.mdp, self.optimal_actions()),
            path=walk.states,
            label=f"exact values and optimal moves on {self.mdp.name}",
        )
        return figure(
            *([picture] if picture else []),
            caption=f"{self.algorithm} on {self.mdp.name}, γ = {self.gamma:g}",
            notes=[
                f"Exact values after {self.iterations} sweeps; an arrow for every optimal move.",
                f"The optimal walk {walk.verdict()}.",
            ],
        )

    def optimal_actions(self, tolerance: float = TIE_TOLERANCE) -> NDArray[np.bool_]:
        """Which actions are optimal in each state, shape ``(n_states, n_actions)``."""
        return optimal_action_mask(self.q, tolerance)

    def policy_list(self) -> list[int | None]:
        """The policy with ``None`` where nothing is decided (JSON ``null``)."""
        return [None if a < 0 else int(a) for a in self.policy]

    def to_dict(self) -> dict[str, Any]:
        """The one JSON form of a plan (``solve --json``, ``POST /api/solve``).

        ``v``, ``q``, ``policy`` and how they were computed; ``path`` is the list of states
        the optimal walk visits and ``rollout`` the whole walk, as in a training run's
        :meth:`~rewardlab.agents.result.TrainResult.to_dict` (docs/architecture.md, "JSON
        shapes").
        """
        walk = greedy_rollout(self.mdp, self.q, exact=True)
        return {
            "algorithm": self.algorithm,
            "gamma": self.gamma,
            "iterations": self.iterations,
            "v": [float(x) for x in self.v],
            "q": [[float(x) for x in row] for row in self.q],
            "policy": self.policy_list(),
            "path": walk.states,
            "rollout": walk.to_dict(),
        }
