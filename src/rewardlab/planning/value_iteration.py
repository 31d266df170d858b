"""Value iteration and policy evaluation, vectorised over the MDP's outcome arrays."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.checks import unit_interval
from rewardlab.envs.convert import as_mdp
from rewardlab.envs.mdp import TabularMDP
from rewardlab.errors import ConfigError, ConvergenceError
from rewardlab.planning.result import PlanResult, greedy_policy


def check_gamma(gamma: float) -> float:
    """``gamma`` as a float in [0, 1], or a ConfigError naming it."""
    return unit_interval(gamma, "gamma")


def q_from_v(mdp: TabularMDP, v: NDArray[np.float64], gamma: float) -> NDArray[np.float64]:
    """``Q(s,a) = Σ_k p_k [r_k + γ·V(s'_k)]``, with no future value after a terminal step."""
    future = np.where(mdp.terminated, 0.0, v[mdp.next_state])
    return np.asarray((mdp.prob * (mdp.reward + gamma * future)).sum(axis=2))


def value_iteration(
    model: Any,
    *,
    gamma: float = 0.9,
    tolerance: float = 1e-10,
    max_iterations: int = 100_000,
) -> PlanResult:
    """Value iteration (Sutton & Barto §4.4): ``V(s) ← max_a Σ p [r + γ V(s')]`` until still.

    Args:
        model: a TabularMDP, rewardlab world, map name or Gymnasium env with a model.
        gamma: discount factor in [0, 1].
        tolerance: stop once no value changes by more than this in a sweep.
        max_iterations: sweeps allowed before giving up.

    Returns:
        Exact ``v``, ``q`` and a greedy ``policy``.

    Raises:
        ConfigError: ``gamma`` is outside [0, 1].
        ConvergenceError: values still change after ``max_iterations`` sweeps (with γ = 1
            and rewards that pay for wandering, they grow without bound).
    """
    gamma = check_gamma(gamma)
    mdp = as_mdp(model)
    backup = _Backup(mdp, gamma)
    v = np.zeros(mdp.n_states)
    terminal = mdp.terminal_mask
    for iteration in range(1, max_iterations + 1):
        v_new = backup.best(v)
        v_new[terminal] = 0.0
        delta = float(np.max(np.abs(v_new - v)))
        v = v_new
        if not np.isfinite(delta):
            break
        if delta <= tolerance:
            q = q_from_v(mdp, v, gamma)
            q[terminal] = 0.0
            return PlanResult(v, q, greedy_policy(q, mdp), gamma, iteration, "value_iteration", mdp)
    raise ConvergenceError(
        f"value iteration did not converge in {max_iterations} sweeps with gamma={gamma}; "
        "with gamma = 1 every episode must be able to end and wandering must not pay "
        "(lower gamma or make moves cost)"
    )


class _Backup:
    """``max_a Σ_k p_k [r_k + γ·V(s'_k)]`` for every state, over arrays laid out once.

    The outcome arrays are copied action-major (``[k, a, s]``) so every gather and every
    max runs over long contiguous rows, and the sweep writes into buffers it keeps;
    the arithmetic per element is exactly :func:`q_from_v`'s.
    """

    def __init__(self, mdp: TabularMDP, gamma: float) -> None:
        order = (2, 1, 0)
        self.gamma = gamma
        self.next_state = np.ascontiguousarray(mdp.next_state.transpose(order))
        self.prob = np.ascontiguousarray(mdp.prob.transpose(order))
        self.reward = np.ascontiguousarray(mdp.reward.transpose(order))
        self.terminated = np.ascontiguousarray(mdp.terminated.transpose(order))
        # p · x is exactly x when p is 1, so deterministic worlds skip that product.
        self.certain = [bool(np.all(p == 1.0)) for p in self.prob]
        self.term = np.empty(self.next_state.shape[1:])
        self.q = np.empty(self.next_state.shape[1:])

    def best(self, v: NDArray[np.float64]) -> NDArray[np.float64]:
        """The new value of every state after one sweep."""
        term = self.term
        for k in range(self.next_state.shape[0]):
            np.take(v, self.next_state[k], out=term)
            np.copyto(term, 0.0, where=self.terminated[k])
            term *= self.gamma
            term += self.reward[k]
            if not self.certain[k]:
                term *= self.prob[k]
            if k == 0:
                self.q[...] = term
            else:
                self.q += term
        best: NDArray[np.float64] = np.max(self.q, axis=0)
        return best


def policy_evaluation(
    model: Any,
    policy: NDArray[Any],
    *,
    gamma: float = 0.9,
    tolerance: float = 1e-10,
    max_iterations: int = 100_000,
) -> PlanResult:
    """Iterative policy evaluation (Sutton & Barto §4.1): ``V ← Σ_a π(a|s) Q(s,a)``.

    Args:
        model: a TabularMDP, rewardlab world, map name or Gymnasium env with a model.
        policy: one action per state (−1 where it does not matter), or probabilities
            shaped ``(n_states, n_actions)``.
        gamma: discount factor in [0, 1].
        tolerance: stop once no value changes by more than this in a sweep.
        max_iterations: sweeps allowed before giving up.

    Returns:
        ``v`` and ``q`` of that policy; ``policy`` is the greedy policy with respect to them.

    Raises:
        ConfigError: a bad ``gamma`` or a policy of the wrong shape.
        ConvergenceError: the policy's values do not settle (it never ends with γ = 1).
    """
    gamma = check_gamma(gamma)
    mdp = as_mdp(model)
    pi = _policy_matrix(mdp, np.asarray(policy))
    v = np.zeros(mdp.n_states)
    terminal = mdp.terminal_mask
    for iteration in range(1, max_iterations + 1):
        v_new = (pi * q_from_v(mdp, v, gamma)).sum(axis=1)
        v_new[terminal] = 0.0
        delta = float(np.max(np.abs(v_new - v)))
        v = v_new
        if delta <= tolerance:
            q = q_from_v(mdp, v, gamma)
            q[terminal] = 0.0
            return PlanResult(
                v, q, greedy_policy(q, mdp), gamma, iteration, "policy_evaluation", mdp
            )
    raise ConvergenceError(
        f"policy evaluation did not converge in {max_iterations} sweeps with gamma={gamma}; "
        "the policy may never reach the end (lower gamma)"
    )


def _policy_matrix(mdp: TabularMDP, policy: NDArray[Any]) -> NDArray[np.float64]:
    n_states, n_actions = mdp.n_states, mdp.n_actions
    if policy.shape == (n_states, n_actions):
        return policy.astype(np.float64)
    if policy.shape != (n_states,):
        raise ConfigError(
            f"policy must have shape ({n_states},) or ({n_states}, {n_actions}), "
            f"got {policy.shape}",
            field="policy",
        )
    actions = np.where(policy < 0, 0, policy).astype(np.int64)
    if actions.max(initial=0) >= n_actions:
        raise ConfigError(f"policy names action {actions.max()}, but there are {n_actions}")
    matrix = np.zeros((n_states, n_actions))
    matrix[np.arange(n_states), actions] = 1.0
    return matrix
