"""Every field of what the planners return, their sweep counts and limits, on cases small
enough to work out by hand (the numbers in the comments are that working)."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

import rewardlab as rl
from rewardlab.envs.maps import load_map
from rewardlab.envs.mdp import Ending, TabularMDP
from rewardlab.planning.paths import greedy_rollout
from rewardlab.planning.value_iteration import MAX_SWEEPS, policy_evaluation, value_iteration

LEFT, RIGHT = 0, 1
ALWAYS_RIGHT = np.array([RIGHT] * 5)
# The line 0…4 with the goal at 4, γ = 0.9: V(3) = 10, then V = −1 + 0.9·V one cell on.
LINE_V = [4.58, 6.2, 8.0, 10.0, 0.0]
# Q(s, left) = −1 + 0.9·V(max(s − 1, 0)); Q(s, right) = V(s) on the way; 0 at the goal.
LINE_Q = [[3.122, 4.58], [3.122, 6.2], [4.58, 8.0], [6.2, 10.0], [0.0, 0.0]]
# From V = 0, sweep t makes the value t cells before the goal exact (one cell per sweep),
# so four sweeps settle the line and the fifth, changing nothing, stops the loop.
LINE_SWEEPS = 5


def chain(reward_end: float = 1.0, reward_loop: float = 1.0) -> TabularMDP:
    """Two states, one action each: 0 → 1 ends the episode; 1 → 1 goes on for ever.

    State 1 is not terminal (it keeps acting), so an ending step into it must not add
    its value: V(0) = reward_end, V(1) = reward_loop / (1 − γ).
    """
    return TabularMDP(
        next_state=np.array([[[1]], [[1]]], dtype=np.int64),
        prob=np.ones((2, 1, 1)),
        reward=np.array([[[reward_end]], [[reward_loop]]]),
        terminated=np.array([[[True]], [[False]]]),
        start=np.array([1.0, 0.0]),
    )


def test_value_iteration_returns_every_field_of_the_line() -> None:
    world = rl.LineWorld()
    plan = value_iteration(world, gamma=0.9)
    np.testing.assert_allclose(plan.v, LINE_V, rtol=0, atol=1e-12)
    np.testing.assert_allclose(plan.q, LINE_Q, rtol=0, atol=1e-12)
    assert plan.policy.tolist() == [RIGHT, RIGHT, RIGHT, RIGHT, -1]
    assert plan.gamma == 0.9
    assert plan.iterations == LINE_SWEEPS
    assert plan.algorithm == "value_iteration"
    assert plan.mdp is world.mdp()


def test_policy_evaluation_returns_every_field_of_the_line() -> None:
    world = rl.LineWorld()
    plan = policy_evaluation(world, ALWAYS_RIGHT, gamma=0.9)
    np.testing.assert_allclose(plan.v, LINE_V, rtol=0, atol=1e-12)
    np.testing.assert_allclose(plan.q, LINE_Q, rtol=0, atol=1e-12)
    assert plan.policy.tolist() == [RIGHT, RIGHT, RIGHT, RIGHT, -1]  # greedy on its own q
    assert plan.gamma == 0.9
    assert plan.iterations == LINE_SWEEPS
    assert plan.algorithm == "policy_evaluation"
    assert plan.mdp is world.mdp()


def test_policy_evaluation_of_a_worse_policy_and_its_greedy_improvement() -> None:
    # Always left on the line: −1 a step for ever, V = −1 / (1 − 0.9) = −10 everywhere
    # but the goal; Q(s, right) = −1 + 0.9·(−10) = −10 except Q(3, right) = 10.
    plan = policy_evaluation(rl.LineWorld(), np.zeros(5, dtype=int), gamma=0.9)
    np.testing.assert_allclose(plan.v, [-10, -10, -10, -10, 0], rtol=0, atol=1e-8)
    np.testing.assert_allclose(plan.q[3], [-10, 10], rtol=0, atol=1e-8)
    assert plan.policy.tolist() == [LEFT, LEFT, LEFT, RIGHT, -1]  # first of the equal best


@pytest.mark.parametrize("planner", ["value_iteration", "policy_evaluation"])
def test_exactly_max_iterations_sweeps_are_allowed(planner: str) -> None:
    def plan(max_iterations: int) -> rl.PlanResult:
        if planner == "value_iteration":
            return value_iteration(rl.LineWorld(), max_iterations=max_iterations)
        return policy_evaluation(rl.LineWorld(), ALWAYS_RIGHT, max_iterations=max_iterations)

    assert plan(LINE_SWEEPS).iterations == LINE_SWEEPS
    with pytest.raises(rl.ConvergenceError, match=f"did not converge in {LINE_SWEEPS - 1} sweeps"):
        plan(LINE_SWEEPS - 1)


@pytest.mark.parametrize("planner", ["value_iteration", "policy_evaluation"])
def test_tolerance_zero_stops_at_the_sweep_that_changes_nothing(planner: str) -> None:
    # The fifth sweep's change is exactly 0.0, which is "no more than" a tolerance of 0.
    if planner == "value_iteration":
        plan = value_iteration(rl.LineWorld(), tolerance=0.0, max_iterations=50)
    else:
        plan = policy_evaluation(rl.LineWorld(), ALWAYS_RIGHT, tolerance=0.0, max_iterations=50)
    assert plan.iterations == LINE_SWEEPS


def test_an_ending_step_into_a_live_state_adds_no_future() -> None:
    vi = value_iteration(chain(), gamma=0.5)
    np.testing.assert_allclose(vi.v, [1.0, 2.0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(vi.q, [[1.0], [2.0]], rtol=0, atol=1e-9)
    pe = policy_evaluation(chain(), np.zeros(2, dtype=int), gamma=0.5)
    np.testing.assert_allclose(pe.v, [1.0, 2.0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(pe.q, [[1.0], [2.0]], rtol=0, atol=1e-9)


def test_the_defaults_are_gamma_0_9_and_a_tight_tolerance() -> None:
    # V(1) = 1 / (1 − 0.9) = 10 is approached geometrically (each sweep's change is 0.9
    # times the last), so a loose tolerance would stop far from it.
    for plan in (value_iteration(chain()), policy_evaluation(chain(), np.zeros(2, dtype=int))):
        assert plan.gamma == 0.9
        np.testing.assert_allclose(plan.v, [1.0, 10.0], rtol=0, atol=1e-8)
    for planner in (value_iteration, policy_evaluation):
        parameters = inspect.signature(planner).parameters
        assert parameters["gamma"].default == 0.9
        assert parameters["tolerance"].default == 1e-10
        assert parameters["max_iterations"].default == MAX_SWEEPS == 100_000


def test_values_that_overflow_raise_at_once_instead_of_returning() -> None:
    # γ = 1 and a reward near the float limit: V = 1e308 after one sweep, inf after two.
    # The loop must stop there and raise, long before its billion sweeps are used.
    huge = chain(reward_end=0.0, reward_loop=1e308)
    with (
        np.errstate(over="ignore", invalid="ignore"),
        pytest.raises(rl.ConvergenceError, match="did not converge in 1000000000 sweeps"),
    ):
        value_iteration(huge, gamma=1.0, max_iterations=10**9)


def test_the_convergence_messages_say_what_to_do() -> None:
    with pytest.raises(rl.ConvergenceError) as vi:
        value_iteration(chain(), gamma=1.0, max_iterations=7)
    assert str(vi.value) == (
        "value iteration did not converge in 7 sweeps with gamma=1.0; with gamma = 1 every "
        "episode must be able to end and wandering must not pay (lower gamma or make moves cost)"
    )
    with pytest.raises(rl.ConvergenceError) as pe:
        policy_evaluation(rl.LineWorld(), np.zeros(5, dtype=int), gamma=1.0, max_iterations=7)
    assert str(pe.value) == (
        "policy evaluation did not converge in 7 sweeps with gamma=1.0; "
        "the policy may never reach the end (lower gamma)"
    )


def test_a_policy_of_the_wrong_shape_is_refused_naming_the_field() -> None:
    with pytest.raises(rl.ConfigError) as caught:
        policy_evaluation(rl.LineWorld(), np.ones(3, dtype=int))
    assert str(caught.value) == "policy must have shape (5,) or (5, 2), got (3,)"
    assert caught.value.field == "policy"


def test_a_policy_naming_action_n_actions_is_refused() -> None:
    # Action 2 of two actions: one past the end, a ConfigError rather than an IndexError.
    with pytest.raises(rl.ConfigError) as caught:
        policy_evaluation(rl.LineWorld(), np.array([RIGHT, RIGHT, 2, RIGHT, -1]))
    assert str(caught.value) == "policy names action 2, but there are 2"
    one_action = policy_evaluation(chain(), np.zeros(2, dtype=int), gamma=0.5)
    np.testing.assert_allclose(one_action.v, [1.0, 2.0], rtol=0, atol=1e-9)


def test_minus_one_is_read_as_action_0() -> None:
    # −1 is what a planner's policy holds where nothing is decided; in a state that does
    # decide it means the first action: always left from 0 is −10 (see above).
    with_minus_one = policy_evaluation(rl.LineWorld(), np.array([-1, RIGHT, RIGHT, RIGHT, -1]))
    explicit = policy_evaluation(rl.LineWorld(), np.array([LEFT, RIGHT, RIGHT, RIGHT, LEFT]))
    np.testing.assert_array_equal(with_minus_one.v, explicit.v)
    assert with_minus_one.v[0] == pytest.approx(-10.0, abs=1e-8)


def test_a_probability_policy_is_evaluated_as_the_mixture() -> None:
    # Half left, half right in every state of the line, γ = 0.9: solve V = r_π + γ P_π V.
    half = np.full((5, 2), 0.5)
    plan = policy_evaluation(rl.LineWorld(), half, gamma=0.9)
    p = np.zeros((5, 5))
    r = np.zeros(5)
    for s in range(4):
        p[s, max(s - 1, 0)] += 0.5
        if s + 1 < 4:
            p[s, s + 1] += 0.5
        r[s] = 0.5 * -1 + 0.5 * (10.0 if s == 3 else -1.0)
    expected = np.linalg.solve(np.eye(5) - 0.9 * p, r)
    np.testing.assert_allclose(plan.v, expected, rtol=0, atol=1e-8)


def test_a_walk_that_ends_on_the_small_goal_says_so() -> None:
    # two-goals: the small goal (+2) two moves to the left, the goal (+10) four to the right.
    greedy = rl.train("two-goals", episodes=300, seed=0, epsilon=0.0).path
    # The small goal ends the episode, but it is no success: it is said apart from the goal.
    assert greedy is not None and greedy.terminated and not greedy.reached_goal
    assert greedy.ending is Ending.SMALL_GOAL and greedy.to_dict()["ending"] == "small_goal"
    assert greedy.verdict() == "reached the small goal, not the goal, in 2 steps (total reward +1)"
    optimal = greedy_rollout(load_map("two-goals").mdp(), rl.value_iteration("two-goals").q)
    assert optimal.verdict() == "reached the goal in 4 steps (total reward +7)"
