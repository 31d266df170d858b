"""Whole runs of the TD kernel on worlds small enough to predict every episode.

Two kinds of reference, neither of them the other engine:

* the random stream: the kernel documents that it uses the run's generator
  (:func:`~rewardlab.agents.runner.training_rng`) one uniform at a time, in order, so on a
  world where each episode takes a known number of uniforms the start state and the
  outcome of every episode follow from ``training_rng(seed).random(n)`` and the model's
  cumulative probabilities, exactly;
* the statistics: over many episodes the empirical start and next-state frequencies must
  match the model's probabilities within their binomial spread (see
  :func:`binomial_tolerance`).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import rewardlab as rl
from rewardlab.agents.config import TDConfig
from rewardlab.agents.learners import learner
from rewardlab.agents.result import TrainResult
from rewardlab.agents.runner import run_td, training_rng
from rewardlab.engine.arrays import world_arrays
from rewardlab.envs.convert import as_mdp
from rewardlab.envs.mdp import Ending, Event, TabularMDP


def binomial_tolerance(p: float, n: int) -> float:
    """How far a frequency over ``n`` draws of probability ``p`` may stray: 5 standard
    deviations, sqrt(p(1 − p)/n) each. A correct kernel strays that far with probability
    below 6e-7 per frequency, whatever the seed; the seeds here are fixed, so the tests
    are deterministic, and the tolerance says how much a change of seed may move them.
    """
    return 5.0 * float(np.sqrt(p * (1.0 - p) / n))


def one_step_world(probs: list[float], goal_outcomes: list[bool]) -> TabularMDP:
    """State 0 has one action with ``len(probs)`` outcomes; outcome k ends the episode in
    state k + 1, pays k + 1 and reaches a goal if ``goal_outcomes[k]``. States 1… are
    terminal (they only loop)."""
    n_out = len(probs)
    n_states = n_out + 1
    next_state = np.zeros((n_states, 1, n_out), dtype=np.int64)
    prob = np.zeros((n_states, 1, n_out))
    reward = np.zeros((n_states, 1, n_out))
    terminated = np.ones((n_states, 1, n_out), dtype=bool)
    ending = np.zeros((n_states, 1, n_out), dtype=np.int8)
    next_state[0, 0] = np.arange(1, n_states)
    prob[0, 0] = probs
    reward[0, 0] = np.arange(1, n_states)
    # An ending that is not the goal is danger here (the episode ends either way).
    ending[0, 0] = np.where(goal_outcomes, Ending.GOAL, Ending.DANGER)
    for s in range(1, n_states):
        next_state[s, 0] = s
        prob[s, 0, 0] = 1.0
    start = np.zeros(n_states)
    start[0] = 1.0
    terminal = np.arange(n_states) > 0
    return TabularMDP(
        next_state=next_state,
        prob=prob,
        reward=reward,
        terminated=terminated,
        start=start,
        terminal=terminal,
        ending=ending,
        max_steps=5,
    )


def random_start_world(start: list[float]) -> TabularMDP:
    """Each state's one action ends the episode at once, paying the state's number."""
    n = len(start)
    return TabularMDP(
        next_state=np.arange(n, dtype=np.int64).reshape(n, 1, 1),
        prob=np.ones((n, 1, 1)),
        reward=np.arange(n, dtype=np.float64).reshape(n, 1, 1),
        terminated=np.ones((n, 1, 1), dtype=bool),
        start=np.array(start),
        max_steps=5,
    )


def run(mdp: TabularMDP, episodes: int, *, seed: int = 0, **settings: Any) -> TrainResult:
    """Q-learning on the Python engine, every update traced; ε = 0 unless given."""
    config = TDConfig(episodes=episodes, **{"epsilon": 0.0, **settings})
    return run_td(learner("q_learning"), mdp, config, seed=seed, backend="python", trace=episodes)


SLIP = [0.5, 0.3, 0.2]
GOALS = [False, True, False]


@pytest.mark.parametrize(
    ("probs", "goals"), [(SLIP, GOALS), ([0.7, 0.3], [False, True])], ids=["three", "two"]
)
def test_each_outcome_is_the_one_its_uniform_picks(probs: list[float], goals: list[bool]) -> None:
    # Per episode: the ε test, then the outcome (one action, fixed start, no other draw).
    # 3000 episodes use 6000 uniforms, so the run refills its block of 4096 once on the way.
    episodes = 3000
    result = run(one_step_world(probs, goals), episodes, seed=11)
    uniforms = training_rng(11).random(2 * episodes)
    expected = np.searchsorted(np.cumsum(probs), uniforms[1::2], side="right")
    np.testing.assert_array_equal(result.returns, expected + 1.0)
    np.testing.assert_array_equal([r["next_state"] for r in result.trace], expected + 1)
    np.testing.assert_array_equal([r["reward"] for r in result.trace], expected + 1.0)
    np.testing.assert_array_equal(result.successes, expected == 1)
    np.testing.assert_array_equal(result.lengths, np.ones(episodes))
    np.testing.assert_array_equal(result.explored, np.zeros(episodes))


def test_slip_frequencies_match_the_outcome_probabilities() -> None:
    episodes = 4000
    result = run(one_step_world(SLIP, GOALS), episodes, seed=3)
    freq = np.bincount(result.returns.astype(int) - 1, minlength=3) / episodes
    for k, p in enumerate(SLIP):
        assert abs(freq[k] - p) <= binomial_tolerance(p, episodes), (k, freq[k], p)


def test_a_slippery_grid_move_goes_sideways_with_half_the_slip_each_way() -> None:
    # The robot starts in the middle of four goals: every move ends after one step, at
    # the cell it slid into. ε = 1 tries all four directions.
    world = rl.GridWorld.from_text(". G .\nG S G\n. G .", slip=0.2)
    episodes = 8000
    result = run(world.mdp(), episodes, seed=5, epsilon=1.0)
    up, right, down, left = 1, 5, 7, 3  # the cells next to the start (state 4)
    sideways = {0: (right, left), 1: (up, down), 2: (right, left), 3: (up, down)}
    ahead = {0: up, 1: right, 2: down, 3: left}
    for action in range(4):
        landed = np.array([r["next_state"] for r in result.trace if r["action"] == action])
        n = len(landed)
        assert abs(n / episodes - 0.25) <= binomial_tolerance(0.25, episodes)
        assert abs(np.mean(landed == ahead[action]) - 0.8) <= binomial_tolerance(0.8, n)
        for side in sideways[action]:
            assert abs(np.mean(landed == side) - 0.1) <= binomial_tolerance(0.1, n)
    assert result.successes.all() and (result.lengths == 1).all()


START = [0.4, 0.0, 0.35, 0.25]


def test_each_random_start_is_the_one_its_uniform_picks() -> None:
    # Per episode: the start, then the ε test; the state's one move ends the episode.
    episodes = 3000
    result = run(random_start_world(START), episodes, seed=2)
    uniforms = training_rng(2).random(2 * episodes)
    expected = np.searchsorted(np.cumsum(START), uniforms[0::2], side="right")
    np.testing.assert_array_equal(result.returns, expected.astype(float))
    np.testing.assert_array_equal([r["state"] for r in result.trace], expected)


def test_random_start_frequencies_match_the_start_distribution() -> None:
    episodes = 4000
    result = run(random_start_world(START), episodes, seed=9)
    freq = np.bincount(result.returns.astype(int), minlength=4) / episodes
    assert freq[1] == 0.0  # probability 0: never
    for state, p in enumerate(START):
        assert abs(freq[state] - p) <= binomial_tolerance(p, episodes), (state, freq[state], p)


def test_a_certain_start_draws_no_uniform() -> None:
    world = world_arrays(random_start_world([0.0, 0.0, 1.0, 0.0]))
    assert world.start_state == 2
    result = run(random_start_world([0.0, 0.0, 1.0, 0.0]), 50)
    assert (result.returns == 2.0).all()


def test_taxi_starts_where_its_model_says() -> None:
    # Taxi-v4 starts uniformly on the 300 states whose passenger waits at one of the four
    # pick-ups and is not at the destination, never on the other 200.
    env = gym.make("Taxi-v4")
    mdp = as_mdp(env)
    world = world_arrays(mdp)
    assert world.start_state == -1
    np.testing.assert_array_equal(world.start_cum, np.cumsum(mdp.start))
    possible = mdp.start > 0
    assert possible.sum() == 300
    episodes = 6000
    result = run(mdp, episodes, seed=4, max_steps=1)
    starts = np.array([r["state"] for r in result.trace])
    counts = np.bincount(starts, minlength=mdp.n_states)
    assert counts[~possible].sum() == 0
    p = 1 / 300
    assert np.all(np.abs(counts[possible] / episodes - p) <= binomial_tolerance(p, episodes))
    taxi: Any = env.unwrapped
    passenger = np.array([list(taxi.decode(int(s)))[2] for s in starts])
    for place in range(4):
        share = float(np.mean(passenger == place))
        assert abs(share - 0.25) <= binomial_tolerance(0.25, episodes), (place, share)


@pytest.mark.parametrize("max_steps", [1, 3])
def test_episodes_cut_off_by_the_time_limit_are_never_successes(max_steps: int) -> None:
    # The line's goal is four moves away: no episode of three steps or fewer reaches it.
    result = run(rl.LineWorld().mdp(), 200, epsilon=1.0, max_steps=max_steps)
    assert not result.successes.any()
    np.testing.assert_array_equal(result.lengths, np.full(200, max_steps))


def test_success_is_exactly_reaching_the_goal_within_the_limit() -> None:
    # Four steps: only right, right, right, right gets there, for −1 −1 −1 +10 = 7.
    result = run(rl.LineWorld().mdp(), 600, seed=1, epsilon=1.0, max_steps=4)
    reached = result.returns == 7.0
    assert 0 < reached.sum() < 600
    np.testing.assert_array_equal(result.successes, reached)
    np.testing.assert_array_equal(result.lengths, np.full(600, 4))


def test_the_trace_numbers_the_steps_and_says_what_each_one_did() -> None:
    # ε = 0.5 on the slippery chapter map: walls, danger, slips and the goal all happen.
    mdp = rl.load_map("chapter", slip=0.2).mdp()
    config = TDConfig(episodes=30, epsilon=0.5, max_steps=40)
    result = run_td(learner("q_learning"), mdp, config, seed=6, backend="python", trace=2000)
    trace = result.trace
    assert len(trace) == result.steps < 2000  # every update fits
    episodes = np.array([r["episode"] for r in trace])
    np.testing.assert_array_equal(episodes, np.repeat(np.arange(30), result.lengths))
    steps = np.array([r["step"] for r in trace])
    np.testing.assert_array_equal(steps, np.concatenate([np.arange(n) for n in result.lengths]))
    ended = np.array([r["terminated"] for r in trace])
    last = np.cumsum(result.lengths) - 1
    np.testing.assert_array_equal(ended[last], result.lengths < 40)
    assert ended.sum() == (result.lengths < 40).sum()  # only an episode's last step ends it
    explored = np.array([r["explored"] for r in trace])
    np.testing.assert_array_equal(np.add.reduceat(explored, last - result.lengths + 1),
                                  result.explored)  # fmt: skip
    assert 0 < explored.sum() < len(trace)
    assert mdp.event is not None
    events = set()
    for r in trace:
        s, a = r["state"], r["action"]
        # The outcomes this step can have been: same next state and reward.
        same = (mdp.next_state[s, a] == r["next_state"]) & (mdp.reward[s, a] == r["reward"])
        labels = {Event(int(e)).label for e in mdp.event[s, a][same & (mdp.prob[s, a] > 0)]}
        assert r["event"] in labels
        events.add(r["event"])
    assert events == {"move", "wall", "danger", "goal"}
    # Some slips had another event than the intended move would have had: the trace
    # names the outcome that happened (k > 0), not the intended one.
    intended = [Event(int(mdp.event[r["state"], r["action"], 0])).label for r in trace]
    assert any(r["event"] != label for r, label in zip(trace, intended, strict=True))
