"""Learners: they learn the optimal policy, repeat bit for bit, and refuse bad settings."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import rewardlab as rl
from rewardlab.envs.maps import load_map

TD_ALGOS = ["q_learning", "sarsa", "expected_sarsa", "double_q"]
ALL_ALGOS = [*TD_ALGOS, "monte_carlo"]


def is_optimal(result: rl.TrainResult) -> bool:
    """The run's verdict; these tests train on envs with a model, so there always is one."""
    assert result.optimal is not None
    return result.optimal


@pytest.mark.parametrize("algo", ALL_ALGOS)
def test_each_learner_finds_the_optimal_policy_on_the_chapter_map(algo: str) -> None:
    optimal = [
        is_optimal(rl.train("chapter", algo=algo, episodes=500, seed=seed)) for seed in range(10)
    ]
    assert sum(optimal) >= 8, optimal


@pytest.mark.parametrize("algo", TD_ALGOS)
def test_each_td_learner_solves_the_line_world(algo: str) -> None:
    result = rl.train("line", algo=algo, episodes=300, seed=0, epsilon=0.3)
    assert result.policy == [1, 1, 1, 1, None]
    assert result.optimal is True


def test_q_learning_converges_to_the_line_worlds_q_star() -> None:
    result = rl.train("line", episodes=3000, seed=0, schedule="random", alpha=0.1)
    exact = rl.value_iteration("line", gamma=0.9).q
    assert np.max(np.abs(result.q - exact)) < 0.05


@pytest.mark.parametrize("algo", ALL_ALGOS)
def test_same_seed_same_bytes_other_seed_other_bytes(algo: str) -> None:
    first = rl.train("slippery", algo=algo, episodes=200, seed=7)
    again = rl.train("slippery", algo=algo, episodes=200, seed=7)
    other = rl.train("slippery", algo=algo, episodes=200, seed=8)
    assert first.q.tobytes() == again.q.tobytes()
    assert first.returns.tobytes() == again.returns.tobytes()
    assert first.q.tobytes() != other.q.tobytes()


def test_training_leaves_global_random_state_alone() -> None:
    import random

    def legacy_numpy_key() -> Any:
        # The legacy tuple's second item; numpy's stubs type a bare get_state() as the dict.
        return np.random.get_state(legacy=False)["state"]["key"].copy()  # noqa: NPY002 - the global state is the point

    legacy_numpy = legacy_numpy_key()
    stdlib = random.getstate()
    rl.train("chapter", episodes=50, seed=1)
    assert np.array_equal(legacy_numpy_key(), legacy_numpy)
    assert random.getstate() == stdlib


@pytest.mark.parametrize("schedule", ["constant", "linear", "exponential", "random", "softmax"])
def test_every_schedule_trains_and_reports_its_epsilon(schedule: str) -> None:
    result = rl.train("chapter", episodes=400, seed=0, epsilon=0.5, schedule=schedule)
    eps = result.epsilons
    if schedule == "constant":
        assert set(eps.tolist()) == {0.5}
    elif schedule in ("linear", "exponential"):
        assert eps[0] == 0.5 and eps[-1] == pytest.approx(0.01)
        assert np.all(np.diff(eps) <= 0)
    elif schedule == "softmax":
        assert set(eps.tolist()) == {0.0}  # softmax has no ε; the temperature explores
        assert 0 < result.explored.sum() < result.lengths.sum()
    elif schedule == "random":
        assert set(eps.tolist()) == {1.0}
        assert np.array_equal(result.explored, result.lengths)  # every step explores
    assert result.explored.sum() <= result.lengths.sum()


def test_trace_shows_each_updates_arithmetic() -> None:
    result = rl.train("chapter", episodes=5, seed=0, trace=50)
    assert len(result.trace) == 50
    for update in result.trace:
        target = update["reward"] + (0 if update["terminated"] else 0.9 * update["future"])
        assert update["target"] == target
        assert update["new_q"] == update["old_q"] + 0.1 * (update["target"] - update["old_q"])
    first = result.trace[0]
    assert (first["episode"], first["step"], first["state"], first["old_q"]) == (0, 0, 0, 0.0)


def test_frozen_lake_8x8_is_solved() -> None:
    env = gym.make("FrozenLake8x8-v1", is_slippery=False)
    result = rl.train(env, episodes=2000, seed=0, gamma=0.99, epsilon=0.1)
    assert result.path is not None
    assert result.path.reached_goal and result.path.steps == 14
    assert result.optimal is True


def test_cliff_walking_q_learning_walks_the_edge() -> None:
    env = gym.make("CliffWalking-v1")
    result = rl.train(env, episodes=500, seed=0, alpha=0.5, gamma=1.0, epsilon=0.1)
    assert result.path is not None
    assert result.path.steps == 13 and result.path.total_reward == -13.0
    assert result.path.states[:2] == [36, 24]  # up off the start, then along row 2


@pytest.mark.parametrize("algo", TD_ALGOS)
@pytest.mark.parametrize("max_steps", [None, 5])
@pytest.mark.parametrize("schedule", ["constant", "softmax"])
def test_model_free_loop_equals_the_kernel_on_a_deterministic_env(
    algo: str, max_steps: int | None, schedule: str
) -> None:
    class Opaque(gym.Wrapper):
        """Hides the model so train() must use env.step."""

        @property
        def unwrapped(self) -> gym.Env[Any, Any]:
            return self

    settings: dict[str, Any] = {
        "algo": algo,
        "episodes": 200,
        "seed": 4,
        "max_steps": max_steps,
        "schedule": schedule,
    }
    stepped = rl.train(Opaque(gym.make("rewardlab/GridWorld-v0")), **settings)
    kernel = rl.train("chapter", **settings)
    assert stepped.backend == "gym-step" and kernel.backend == "python"
    assert stepped.q.tobytes() == kernel.q.tobytes()
    assert stepped.returns.tolist() == kernel.returns.tolist()
    assert stepped.explored.tolist() == kernel.explored.tolist()


def test_a_greedy_policy_that_loops_is_reported() -> None:
    result = rl.train("maze", episodes=1, seed=0, epsilon=0.0)
    assert result.path is not None and not result.path.reached_goal
    assert result.optimal is False
    # The maze's state 1 is the cell right of the start (row 1, column 2). The walk says what
    # happened; the advice is the diagnosis's (one episode: still learning).
    assert result.path.verdict() == (
        "goes round in a loop after 3 steps (back at row 1, column 2) and never reaches the goal"
    )
    assert result.path.states[-1] == 1 and load_map("maze").shape[1] > 2
    assert result.diagnosis is not None and result.diagnosis.kind == "more-episodes"


def test_evaluate_counts_successes_over_fresh_episodes() -> None:
    result = rl.train("chapter", episodes=500, seed=0)
    evaluation = result.evaluate(50, seed=1)
    assert evaluation.success_rate == 1.0
    assert evaluation.mean_return == pytest.approx(3.0)  # 7 moves at −1, then +10
    assert evaluation.mean_length == 8.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"alpha": 0.0}, r"alpha must be in \(0, 1\], got 0.0"),
        ({"alpha": 1.5}, r"alpha must be in \(0, 1\], got 1.5"),
        ({"gamma": -0.1}, r"gamma must be in \[0, 1\], got -0.1"),
        ({"epsilon": 2.0}, r"epsilon must be in \[0, 1\], got 2.0"),
        ({"episodes": 0}, "episodes must be a whole number ≥ 1, got 0"),
        ({"algo": "td-lambda"}, "unknown algorithm 'td-lambda'; choose one of q-learning"),
        ({"schedule": "sometimes"}, "unknown schedule 'sometimes'"),
        ({"backend": "gpu"}, "unknown backend 'gpu'"),
        ({"seed": -1}, "seed must be a whole number ≥ 0"),
        ({"temperature": 0.0}, "temperature must be > 0"),
    ],
)
def test_bad_hyper_parameters_are_refused_by_name(kwargs: dict[str, Any], message: str) -> None:
    with pytest.raises(rl.ConfigError, match=message) as error:
        rl.train("chapter", **{"episodes": 10, **kwargs})
    assert error.value.field in {*kwargs, "algo"}


@pytest.mark.slow
def test_q_learning_learns_unseen_maps_for_nine_seeds_in_ten() -> None:
    maps = [
        "S . . # . .\n. # . . . #\n. # X # . .\n. . . # X .\n# X . . . G",
        "S . . . . .\n# # # . # .\n. . X . . .\n. # # # # .\n. . . X . G",
        ". . . . G\n. # # # .\n. # S . .\n. # # # X\n. . . . .",
    ]
    for text in maps:
        world = rl.GridWorld.from_text(text)
        optimal = [is_optimal(rl.train(world, episodes=1500, seed=seed)) for seed in range(10)]
        assert sum(optimal) >= 9, (text, optimal)


@pytest.mark.slow
def test_sarsa_earns_more_online_than_q_learning_on_the_cliff() -> None:
    env = gym.make("CliffWalking-v1")
    settings: dict[str, Any] = {"episodes": 500, "alpha": 0.5, "gamma": 1.0, "epsilon": 0.1}
    q = np.mean(
        [rl.train(env, algo="q_learning", seed=s, **settings).returns for s in range(20)], 0
    )
    sarsa = np.mean([rl.train(env, algo="sarsa", seed=s, **settings).returns for s in range(20)], 0)
    assert sarsa[100:].mean() > -35 > -45 > q[100:].mean()


def test_policy_agreement_counts_states_with_an_optimal_greedy_action() -> None:
    untrained = rl.train("line", episodes=1, seed=0)
    trained = rl.train("line", episodes=300, seed=0, epsilon=0.3)
    assert trained.policy_agreement() == 1.0
    agreement = untrained.policy_agreement()
    assert agreement is not None and agreement < 1.0


@pytest.mark.parametrize(
    ("algo", "backend"),
    [(algo, backend) for algo in TD_ALGOS for backend in ("python", "numba")]
    + [("monte_carlo", "python")],
)
def test_progress_reports_do_not_change_the_run(algo: str, backend: str) -> None:
    seen: list[tuple[int, int]] = []
    settings: dict[str, Any] = {
        "algo": algo,
        "episodes": 250,
        "seed": 5,
        "trace": 40,
        "backend": backend,
    }
    watched = rl.train(
        "slippery", progress=lambda done, total: seen.append((done, total)), **settings
    )
    plain = rl.train("slippery", **settings)
    assert watched.q.tobytes() == plain.q.tobytes()
    assert watched.returns.tobytes() == plain.returns.tobytes()
    assert watched.trace == plain.trace
    assert seen[-1] == (250, 250) and len(seen) >= 50
    assert [done for done, _ in seen] == sorted({done for done, _ in seen})


@pytest.mark.parametrize("algo", ["q_learning", "sarsa", "expected_sarsa"])
@pytest.mark.parametrize("world", ["chapter", "slippery"])
def test_replaying_the_trace_with_the_textbook_rules_gives_the_same_table(
    algo: str, world: str
) -> None:
    result = rl.train(world, algo=algo, episodes=30, seed=3, epsilon=0.2, trace=100_000)
    assert len(result.trace) == result.steps  # every update was recorded
    mdp = result.mdp
    assert mdp is not None
    q = np.zeros((mdp.n_states, mdp.n_actions))
    alpha, gamma = result.config.alpha, result.config.gamma
    for i, update in enumerate(result.trace):
        s, a, s2 = update["state"], update["action"], update["next_state"]
        assert update["old_q"] == q[s, a]
        if update["terminated"]:
            future = 0.0
        elif algo == "q_learning":
            future = q[s2].max()
        elif algo == "sarsa":
            following = result.trace[i + 1] if i + 1 < len(result.trace) else None
            if following is None or following["episode"] != update["episode"]:
                # Cut off by the step cap: SARSA chose a' there, but never took it.
                future = update["future"]
            else:
                future = q[s2, following["action"]]
        else:
            eps = result.epsilons[update["episode"]]
            future = eps * q[s2].mean() + (1 - eps) * q[s2].max()
        assert update["future"] == pytest.approx(future, abs=1e-12)
        q[s, a] += alpha * (update["reward"] + gamma * future - q[s, a])
    np.testing.assert_allclose(q, result.q, rtol=0, atol=1e-12)


def test_monte_carlo_learns_from_the_first_visit_only() -> None:
    # One action; 0 → 1 pays 1, 1 → 0 pays 2, and the step cap of 3 stops the episode
    # after 0 → 1 → 0 → 1. With α = 1 each Q is exactly its first visit's return.
    mdp = rl.TabularMDP(
        next_state=np.array([[[1]], [[0]]]),
        prob=np.ones((2, 1, 1)),
        reward=np.array([[[1.0]], [[2.0]]]),
        terminated=np.zeros((2, 1, 1), dtype=bool),
        start=np.array([1.0, 0.0]),
        max_steps=3,
    )
    result = rl.train(mdp, algo="monte_carlo", episodes=1, alpha=1.0, gamma=0.5)
    assert result.q[0, 0] == 1 + 0.5 * 2 + 0.25 * 1  # first visit at t = 0, not t = 2
    assert result.q[1, 0] == 2 + 0.5 * 1
    assert result.lengths.tolist() == [3]


def test_monte_carlo_has_no_numba_kernel() -> None:
    with pytest.raises(rl.ConfigError, match="Monte Carlo runs in Python only"):
        rl.train("chapter", algo="monte_carlo", episodes=5, backend="numba")


def test_evaluate_needs_at_least_one_episode() -> None:
    with pytest.raises(rl.ConfigError, match="episodes must be a whole number ≥ 1, got 0"):
        rl.train("line", episodes=5).evaluate(0)


def test_policy_iteration_works_undiscounted() -> None:
    plan = rl.policy_iteration("cliff", gamma=1.0)
    assert plan.v[36] == -13.0
    assert np.array_equal(plan.v, rl.value_iteration("cliff", gamma=1.0).v)


def test_an_endless_undiscounted_walk_is_judged_quickly_as_not_optimal() -> None:
    result = rl.train("cliff", episodes=2, seed=0, gamma=1.0, epsilon=0.0)
    assert result.path is not None and result.path.loop
    assert result.optimal is False


def test_paths_on_slippery_maps_follow_the_intended_moves() -> None:
    result = rl.train("slippery", episodes=3000, seed=0, gamma=0.99)
    assert result.path is not None and result.path.stochastic
    mdp = result.mdp
    assert mdp is not None and mdp.slipped is not None
    for state, action, following in zip(
        result.path.states, result.path.actions, result.path.states[1:], strict=False
    ):
        k = int(np.flatnonzero(~mdp.slipped[state, action])[0])
        assert following == mdp.next_state[state, action, k]


def test_a_step_cut_off_by_the_time_limit_still_bootstraps() -> None:
    # Every Q starts at 1, so bootstrapping from the next state shows in the target.
    result = rl.train("line", episodes=4, seed=0, max_steps=1, trace=10, epsilon=0.0, q_init=1.0)
    assert result.lengths.tolist() == [1, 1, 1, 1]
    first = result.trace[0]
    assert (first["terminated"], first["future"]) == (False, 1.0)
    assert first["target"] == first["reward"] + 0.9 * 1.0
    assert all(update["target"] != update["reward"] for update in result.trace)


@pytest.mark.parametrize("algo", ["q_learning", "monte_carlo"])
def test_a_trace_must_start_at_an_episode_of_the_run_for_every_learner(algo: str) -> None:
    # Monte Carlo records no trace, but a start past the run is still refused, by name.
    with pytest.raises(rl.ConfigError, match="trace_from must be an episode of the run, 0 to 9"):
        rl.train("chapter", algo=algo, episodes=10, trace=5, trace_from=10)
