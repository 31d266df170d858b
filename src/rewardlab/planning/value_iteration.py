"""Value iteration and policy evaluation, vectorised over the MDP's outcome arrays."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.checks import unit_interval
from rewardlab.envs.convert import as_mdp
from rewardlab.envs.mdp import TabularMDP
from rewardlab.errors import ConfigError, ConvergenceError
from rewardlab.planning.greedy import greedy_policy
from rewardlab.planning.result import PlanResult

MAX_SWEEPS = 100_000
"""How many sweeps the planners allow by default before raising ConvergenceError."""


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
    max_iterations: int = MAX_SWEEPS,
) -> PlanResult:
    """Value iteration (Sutton & Barto §4.4): ``V(s) ← max_a Σ p [r + γ V(s')]`` until still.

    Sweeps are synchronous (every state is backed up from the previous sweep's values), so
    ``iterations`` is the number of sweeps until no value moved by more than ``tolerance``.

    Args:
        model: a TabularMDP, rewardlab world, map name or Gymnasium env with a model.
        gamma: discount factor in [0, 1].
        tolerance: stop once no value changes by more than this in a sweep.
        max_iterations: sweeps allowed before giving up.

    Returns:
        Exact ``v``, ``q`` and a greedy ``policy``.

    Raises:
        ConfigError: ``gamma`` is outside [0, 1], or an outcome leads to no state.
        ConvergenceError: values still change after ``max_iterations`` sweeps (with γ = 1
            and rewards that pay for wandering, they grow without bound).
    """
    gamma = check_gamma(gamma)
    mdp = as_mdp(model)
    backup = _Backup(mdp, gamma)
    v = np.zeros(mdp.n_states)
    v_new = np.zeros(mdp.n_states)
    change = np.empty(mdp.n_states)
    for iteration in range(1, max_iterations + 1):
        backup.sweep(v, out=v_new)
        np.subtract(v_new, v, out=change)
        np.abs(change, out=change)
        delta = float(change.max())
        v, v_new = v_new, v
        if not np.isfinite(delta):
            break
        if delta <= tolerance:
            v = backup.in_state_order(v)
            q = q_from_v(mdp, v, gamma)
            q[mdp.terminal_mask] = 0.0
            return PlanResult(v, q, greedy_policy(q, mdp), gamma, iteration, "value_iteration", mdp)
    raise ConvergenceError(
        f"value iteration did not converge in {max_iterations} sweeps with gamma={gamma}; "
        "with gamma = 1 every episode must be able to end and wandering must not pay "
        "(lower gamma or make moves cost)"
    )


class _Backup:
    """``max_a Σ_k p_k [r_k + γ·V(s'_k)]`` for every state, over arrays laid out once.

    Everything that does not change between sweeps is worked out here, once:

    * states are renumbered so the ones still to decide come first and the terminal and
      wall states, whose value is always 0, last: a sweep backs up only the first, and
      the last stay 0 in the value buffers without being written (a maze is half wall);
    * the outcome arrays of the states to decide are copied action-major (``[k, a, s]``)
      so every gather and the max over actions run over long contiguous rows;
    * ``γ·V`` is computed once per sweep per state (not once per outcome) into a buffer
      with one extra slot that always holds 0, and every outcome that ends the episode
      gathers from that slot, so no mask is applied per sweep;
    * outcomes of probability 1 everywhere (deterministic worlds, ``k`` = 0) skip the
      product with ``p``, which would leave each value unchanged.

    Per element the arithmetic is the textbook sweep's and :func:`q_from_v`'s,
    ``p·(r + γ·V(s'))`` summed over ``k`` in order, so every value, sweep by sweep, is
    the same to the last bit as masking and multiplying each sweep would give.
    """

    def __init__(self, mdp: TabularMDP, gamma: float) -> None:
        n_states = mdp.n_states
        if mdp.next_state.size and (mdp.next_state.min() < 0 or mdp.next_state.max() >= n_states):
            raise ConfigError(f"an outcome leads outside the {n_states} states of the MDP")
        done = mdp.terminal_mask
        decide = np.flatnonzero(~done)
        self.order = np.concatenate([decide, np.flatnonzero(done)])
        """``order[i]`` is the state at position ``i`` of the value buffers."""
        position = np.empty(n_states, dtype=np.intp)
        position[self.order] = np.arange(n_states)
        self.n_decide = len(decide)

        def laid_out(array: NDArray[Any]) -> NDArray[Any]:
            return np.ascontiguousarray(array[decide].transpose(2, 1, 0))

        self.gather = laid_out(np.where(mdp.terminated, n_states, position[mdp.next_state]))
        self.reward = laid_out(mdp.reward)
        self.prob = laid_out(mdp.prob)
        # p · x is exactly x when p is 1, so deterministic worlds skip that product.
        self.certain = [bool(np.all(p == 1.0)) for p in self.prob]
        self.gamma = gamma
        self.discounted = np.zeros(n_states + 1)
        """``γ·V`` and, in its last slot, the 0 that ending outcomes gather."""
        self.term = np.empty(self.gather.shape[1:])
        self.q = np.empty(self.gather.shape[1:])

    def sweep(self, v: NDArray[np.float64], out: NDArray[np.float64]) -> None:
        """One sweep from ``v`` into ``out``, both in buffer order (see :attr:`order`).

        Only the states to decide are written: the rest of ``out`` must already be 0.
        """
        np.multiply(v, self.gamma, out=self.discounted[:-1])
        for k in range(self.gather.shape[0]):
            term = self.q if k == 0 else self.term
            # Indices were checked once in __init__; mode="clip" lets take write straight
            # into ``term`` (mode="raise" gathers into a temporary first).
            np.take(self.discounted, self.gather[k], out=term, mode="clip")
            term += self.reward[k]
            if not self.certain[k]:
                term *= self.prob[k]
            if k > 0:
                self.q += term
        np.max(self.q, axis=0, out=out[: self.n_decide])

    def in_state_order(self, v: NDArray[np.float64]) -> NDArray[np.float64]:
        """Values in buffer order put back in state order."""
        values = np.empty_like(v)
        values[self.order] = v
        return values


def policy_evaluation(
    model: Any,
    policy: NDArray[Any],
    *,
    gamma: float = 0.9,
    tolerance: float = 1e-10,
    max_iterations: int = MAX_SWEEPS,
) -> PlanResult:
    """Iterative policy evaluation (Sutton & Barto §4.1): ``V ← Σ_a π(a|s) Q(s,a)``.

    Args:
        model: a TabularMDP, rewardlab world, map name or Gymnasium env with a model.
        policy: one action per state (−1 where it does not matter, as in a planner's
            policy: read as action 0), or probabilities shaped ``(n_states, n_actions)``.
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
    actions = np.maximum(policy, 0).astype(np.int64)  # −1 (nothing to decide) is action 0
    if actions.max() >= n_actions:  # a TabularMDP has at least one state
        raise ConfigError(f"policy names action {actions.max()}, but there are {n_actions}")
    matrix = np.zeros((n_states, n_actions))
    matrix[np.arange(n_states), actions] = 1.0
    return matrix
