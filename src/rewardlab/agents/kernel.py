"""The tabular TD learners' inner loop, written once for two engines.

Everything here is plain Python over flat sequences (index ``(s * n_actions + a) *
n_outcomes + k``) and small integers, so the same source runs under CPython on lists (the
``python`` backend) and compiled by numba on arrays (the ``numba`` backend, see
:mod:`rewardlab.fast`), giving bit-identical results for the same seed.

Random numbers come from a NumPy ``Generator`` in blocks: ``buf`` holds uniforms in
[0, 1), ``cursor[0]`` says how many are used, and :func:`refill` draws the next block.
Integers are made from uniforms (``int(u * n)``), so both engines consume one stream.
"""

from __future__ import annotations

import math
from typing import Any

Q_LEARNING = 0
SARSA = 1
EXPECTED_SARSA = 2
DOUBLE_Q = 3

TRACE_INTS = 8
"""Per recorded update: episode, step, state, action, next_state, terminated, explored, k."""
TRACE_FLOATS = 5
"""Per recorded update: reward, old_q, future, target, new_q."""

RNG_BLOCK = 4096


def refill(buf: Any, rng: Any) -> None:
    """Draw the next block of uniforms (numba swaps in an array version)."""
    buf[:] = rng.random(len(buf)).tolist()


def uniform(buf: Any, cursor: Any, rng: Any) -> float:
    """The next uniform number in [0, 1) from the block, refilling it when used up."""
    i = cursor[0]
    if i == len(buf):
        refill(buf, rng)
        i = 0
    cursor[0] = i + 1
    return buf[i]  # type: ignore[no-any-return]


def greedy(q: Any, base: int, n_actions: int, buf: Any, cursor: Any, rng: Any) -> int:
    """The best action at ``q[base : base + n_actions]``, ties broken uniformly at random."""
    best = q[base]
    best_action = 0
    count = 1
    for a in range(1, n_actions):
        value = q[base + a]
        if value > best:
            best = value
            best_action = a
            count = 1
        elif value == best:
            count += 1
    if count == 1:
        return best_action
    pick = int(uniform(buf, cursor, rng) * count)
    for a in range(n_actions):
        if q[base + a] == best:
            if pick == 0:
                return a
            pick -= 1
    return best_action


def choose(
    q: Any,
    base: int,
    n_actions: int,
    epsilon: float,
    softmax: bool,
    temperature: float,
    buf: Any,
    cursor: Any,
    rng: Any,
) -> tuple[int, int]:
    """Behaviour policy: ε-greedy (or softmax). Returns (action, 1 if it explored else 0)."""
    if softmax:
        top = q[base]
        for a in range(1, n_actions):
            top = max(top, q[base + a])
        total = 0.0
        for a in range(n_actions):
            total += math.exp((q[base + a] - top) / temperature)
        u = uniform(buf, cursor, rng) * total
        acc = 0.0
        chosen = n_actions - 1
        for a in range(n_actions):
            acc += math.exp((q[base + a] - top) / temperature)
            if u < acc:
                chosen = a
                break
        return chosen, 1 if q[base + chosen] < top else 0
    if uniform(buf, cursor, rng) < epsilon:
        return int(uniform(buf, cursor, rng) * n_actions), 1
    return greedy(q, base, n_actions, buf, cursor, rng), 0


def best_value(q: Any, base: int, n_actions: int) -> float:
    """``max_a Q(s, a)``."""
    top = q[base]
    for a in range(1, n_actions):
        top = max(top, q[base + a])
    return top  # type: ignore[no-any-return]


def expected_value(
    q: Any, base: int, n_actions: int, epsilon: float, softmax: bool, temperature: float
) -> float:
    """``Σ_a π(a|s) Q(s, a)`` under the behaviour policy (ε-greedy or softmax)."""
    top = best_value(q, base, n_actions)
    if softmax:
        total = 0.0
        weighted = 0.0
        for a in range(n_actions):
            weight = math.exp((q[base + a] - top) / temperature)
            total += weight
            weighted += weight * q[base + a]
        return weighted / total
    mean = 0.0
    for a in range(n_actions):
        mean += q[base + a]
    # Every tied best action has value `top`, so the greedy share is worth (1 − ε)·top.
    return epsilon * (mean / n_actions) + (1.0 - epsilon) * top


def td_kernel(
    algo: int,
    next_state: Any,
    cum_prob: Any,
    reward: Any,
    terminated: Any,
    goal: Any,
    n_actions: int,
    n_outcomes: int,
    start_state: int,
    start_cum: Any,
    q: Any,
    q2: Any,
    q_sum: Any,
    epsilons: Any,
    softmax: bool,
    temperature: float,
    alpha: float,
    gamma: float,
    max_steps: int,
    buf: Any,
    cursor: Any,
    rng: Any,
    returns: Any,
    lengths: Any,
    successes: Any,
    explored: Any,
    trace_ints: Any,
    trace_floats: Any,
) -> int:
    """Train for ``len(epsilons)`` episodes, updating ``q`` (and ``q2``) in place.

    The update of every algorithm is ``Q(s,a) ← Q(s,a) + α [r + γ·future − Q(s,a)]``;
    only ``future`` differs: ``max_a' Q(s',a')`` (Q-learning), ``Q(s',a')`` for the action
    actually taken next (SARSA), ``Σ π(a'|s') Q(s',a')`` (Expected SARSA), or the other
    table's value of this table's best action (Double Q, which updates one of its two
    tables at random). After a terminal step there is no future. Per-episode results go to
    ``returns``, ``lengths``, ``successes`` and ``explored``; the first updates are
    recorded in ``trace_ints``/``trace_floats``. Returns how many updates were recorded.
    """
    trace_capacity = len(trace_ints) // TRACE_INTS
    recorded = 0
    n_states = len(start_cum)
    for episode in range(len(epsilons)):
        epsilon = epsilons[episode]
        if start_state >= 0:
            state = start_state
        else:
            u = uniform(buf, cursor, rng)
            state = 0
            while state < n_states - 1 and u >= start_cum[state]:
                state += 1
        behaviour = q_sum if algo == DOUBLE_Q else q
        action = -1
        was_explored = 0
        total = 0.0
        steps = 0
        success = False
        explored_steps = 0
        while steps < max_steps:
            if action < 0:
                action, was_explored = choose(
                    behaviour,
                    state * n_actions,
                    n_actions,
                    epsilon,
                    softmax,
                    temperature,
                    buf,
                    cursor,
                    rng,
                )
            explored_steps += was_explored
            index = state * n_actions + action
            outcome = index * n_outcomes
            k = 0
            if n_outcomes > 1:
                u = uniform(buf, cursor, rng)
                while k < n_outcomes - 1 and u >= cum_prob[outcome + k]:
                    k += 1
            following = next_state[outcome + k]
            r = reward[outcome + k]
            ended = terminated[outcome + k]
            total += r
            steps += 1
            next_base = following * n_actions
            next_action = -1
            next_explored = 0
            table = q
            other = q2
            if algo == DOUBLE_Q and uniform(buf, cursor, rng) >= 0.5:
                table = q2
                other = q
            if ended:
                future = 0.0
            elif algo == Q_LEARNING:
                future = best_value(q, next_base, n_actions)
            elif algo == SARSA:
                next_action, next_explored = choose(
                    q, next_base, n_actions, epsilon, softmax, temperature, buf, cursor, rng
                )
                future = q[next_base + next_action]
            elif algo == EXPECTED_SARSA:
                future = expected_value(q, next_base, n_actions, epsilon, softmax, temperature)
            else:
                future = other[next_base + greedy(table, next_base, n_actions, buf, cursor, rng)]
            target = r if ended else r + gamma * future
            old = table[index]
            new = old + alpha * (target - old)
            table[index] = new
            if algo == DOUBLE_Q:
                q_sum[index] = q[index] + q2[index]
            if recorded < trace_capacity:
                at = recorded * TRACE_INTS
                trace_ints[at] = episode
                trace_ints[at + 1] = steps - 1
                trace_ints[at + 2] = state
                trace_ints[at + 3] = action
                trace_ints[at + 4] = following
                trace_ints[at + 5] = 1 if ended else 0
                trace_ints[at + 6] = was_explored
                trace_ints[at + 7] = k
                at = recorded * TRACE_FLOATS
                trace_floats[at] = r
                trace_floats[at + 1] = old
                trace_floats[at + 2] = future
                trace_floats[at + 3] = target
                trace_floats[at + 4] = new
                recorded += 1
            if ended:
                success = goal[outcome + k]
                break
            state = following
            action = next_action
            was_explored = next_explored
        returns[episode] = total
        lengths[episode] = steps
        successes[episode] = success
        explored[episode] = explored_steps
    return recorded
