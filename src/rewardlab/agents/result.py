"""What a training run returns: the Q-table, the learning curves and what they add up to."""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.agents.config import TDConfig
from rewardlab.agents.curves import late_count, moving_average, window_for
from rewardlab.checks import whole
from rewardlab.envs.display import model_picture
from rewardlab.envs.mdp import ENDINGS, Ending, TabularMDP, ending_shares, endings_said
from rewardlab.envs.svg import curve_svg, figure
from rewardlab.errors import ConvergenceError
from rewardlab.limits import step_cap
from rewardlab.planning.greedy import greedy_policy, optimal_action_mask
from rewardlab.planning.paths import Rollout, greedy_rollout

if TYPE_CHECKING:
    from rewardlab.agents.diagnosis import Diagnosis
    from rewardlab.planning.result import PlanResult


@dataclass(frozen=True)
class Evaluation:
    """How the greedy policy does over fresh episodes."""

    episodes: int
    success_rate: float
    """The share of episodes that reached the goal (and only the goal)."""
    mean_return: float
    mean_length: float
    endings: dict[str, float] = field(default_factory=dict)
    """The share of episodes with each ending (``goal``, ``small_goal``, ``danger``,
    ``time_limit``); they sum to 1."""

    def to_dict(self) -> dict[str, Any]:
        return {
            "episodes": self.episodes,
            "success_rate": self.success_rate,
            "mean_return": self.mean_return,
            "mean_length": self.mean_length,
            "endings": self.endings,
        }


@dataclass(frozen=True)
class GreedyCurve:
    """The greedy policy measured as the run learned: no exploration, exactly computed.

    After ``episodes[i]`` training episodes (0: before any), acting greedily on the Q-table
    from the start earns ``returns[i]`` on average within the step cap and ends in each way
    with the chances in ``chances`` (see :mod:`rewardlab.planning.horizon`). Beside the
    training return, which includes the random moves of exploring, it shows what the robot
    has learned.
    """

    episodes: NDArray[np.int64]
    returns: NDArray[np.float64]
    chances: dict[str, NDArray[np.float64]]
    """One array per :class:`~rewardlab.envs.mdp.Ending` label, as long as ``episodes``."""

    @property
    def success(self) -> NDArray[np.float64]:
        """The chance of reaching the goal at each point."""
        return self.chances[Ending.GOAL.label]

    def to_dict(self) -> dict[str, Any]:
        return {
            "episodes": self.episodes.tolist(),
            "returns": self.returns.tolist(),
            "chances": {label: values.tolist() for label, values in self.chances.items()},
        }


@dataclass(frozen=True, eq=False)
class TrainResult:
    """One training run: the learned ``q`` (shape ``(n_states, n_actions)``) and its curves."""

    algo: str
    config: TDConfig
    seed: int
    backend: str
    """Which engine ran: ``python``, ``numba`` or ``gym-step`` (a model-free env.step loop)."""
    seconds: float
    q: NDArray[np.float64]
    returns: NDArray[np.float64]
    """Undiscounted return of each training episode."""
    lengths: NDArray[np.int64]
    epsilons: NDArray[np.float64]
    """The ε each episode used (0 for softmax)."""
    endings: NDArray[np.int8]
    """How each training episode ended, an :class:`~rewardlab.envs.mdp.Ending` code."""
    explored: NDArray[np.int64]
    """How many moves of each episode were random ones (exploring), including those that
    happened to be a best move anyway."""
    mdp: TabularMDP | None = None
    """The environment's model, when it is known."""
    env_name: str = ""
    trace: list[dict[str, Any]] = field(default_factory=list)
    """The first recorded single updates, with their arithmetic."""
    trace_q: NDArray[np.float64] | None = None
    """The Q-table just before the first recorded update (``train(trace_from=…)``), so the
    trace can be replayed from there; not part of :meth:`to_dict` or a run file."""
    world: Any = None
    """The rewardlab world trained on, when there was one (so a saved run can rebuild it)."""
    greedy: GreedyCurve | None = None
    """The greedy policy as the run learned (``None`` without a model, or on a model too
    large to measure it; see :data:`~rewardlab.limits.GREEDY_CURVE_BUDGET`)."""
    late_q: NDArray[np.float64] | None = None
    """The Q-table at the start of the last tenth of training (:func:`late_count`), which
    says whether the values have settled (:mod:`rewardlab.agents.diagnosis`)."""

    @property
    def successes(self) -> NDArray[np.bool_]:
        """Whether each training episode reached the goal (a small goal is no success)."""
        return np.asarray(self.endings == Ending.GOAL)

    def __repr__(self) -> str:
        where = f" on {self.env_name!r}" if self.env_name else ""
        verdict = "" if self.optimal is None else ", optimal" if self.optimal else ", not optimal"
        shares = self.late_endings()
        small = shares[Ending.SMALL_GOAL.label]
        beside = f" (small goal {small:.0%})" if small else ""
        return (
            f"<TrainResult {self.algo}{where}: {len(self.returns)} episodes, seed {self.seed}, "
            f"late success {self.late_success():.0%}{beside}{verdict}>"
        )

    def late_endings(self) -> dict[str, float]:
        """How the last tenth of the training episodes ended: the share of each ending."""
        return ending_shares(self.endings[-late_count(len(self.endings)) :])

    def late_success(self) -> float:
        """Share of the last tenth of the training episodes that reached the goal."""
        return self.late_endings()[Ending.GOAL.label]

    @cached_property
    def diagnosis(self) -> Diagnosis | None:
        """Why its greedy policy is (not) the best one, with the figures (``None`` without a
        model); see :mod:`rewardlab.agents.diagnosis`."""
        from rewardlab.agents.diagnosis import diagnose

        return diagnose(self)

    def verdicts(self) -> list[str]:
        """What the run came to, in sentences: its greedy walk, the diagnosis, the endings of
        its last training episodes."""
        lines = []
        if self.path is not None:
            lines.append(f"The greedy walk {self.path.verdict()}.")
        if self.diagnosis is not None:
            lines.append(self.diagnosis.text)
        late = late_count(len(self.endings))
        lines.append(
            f"Of the last {late} training episodes (exploring as it trained), "
            f"{endings_said(self.late_endings(), self.mdp)}."
        )
        return lines

    def _repr_html_(self) -> str:
        """The learned values, best moves and greedy walk, the learning curve and verdicts."""
        pictures = []
        if self.mdp is not None:
            grid = model_picture(
                self.mdp,
                values=self.values().tolist(),
                ties=self.best_actions(),
                path=self.path.states if self.path is not None else None,
                label="learned values, best moves and the greedy walk",
            )
            if grid is not None:
                pictures.append(grid)
        window = window_for(len(self.returns))
        greedy = (
            (self.greedy.episodes.tolist(), self.greedy.returns.tolist()) if self.greedy else None
        )
        pictures.append(
            curve_svg(
                self.returns.tolist(),
                moving_average(self.returns, window).tolist(),
                greedy=greedy,
                label=(
                    f"training return per episode and its {window}-episode moving average"
                    + (", and the greedy policy's return" if greedy else "")
                ),
            )
        )
        where = f" on {self.env_name}" if self.env_name else ""
        return figure(
            *pictures,
            caption=f"{self.algo}{where}: {len(self.returns)} episodes, seed {self.seed}",
            notes=self.verdicts(),
        )

    @property
    def steps(self) -> int:
        """Environment steps taken in training."""
        return int(self.lengths.sum())

    @property
    def policy(self) -> list[int | None]:
        """The greedy action per state (``None`` where the state is terminal or a wall)."""
        if self.mdp is None:
            return [int(a) for a in np.argmax(self.q, axis=1)]
        return [None if a < 0 else int(a) for a in greedy_policy(self.q, self.mdp)]

    @cached_property
    def path(self) -> Rollout | None:
        """The greedy walk from the start (ties broken with a generator seeded from ``seed``)."""
        if self.mdp is None:
            return None
        rng = np.random.default_rng(np.random.SeedSequence(self.seed).spawn(2)[1])
        return greedy_rollout(self.mdp, self.q, rng=rng)

    @cached_property
    def plan(self) -> PlanResult | None:
        """Value iteration on the run's model with its γ: what it is judged against."""
        if self.mdp is None:
            return None
        from rewardlab.planning import value_iteration

        return value_iteration(self.mdp, gamma=self.config.gamma)

    @cached_property
    def optimal(self) -> bool | None:
        """Whether the greedy policy is as good as value iteration's (``None`` without a model)."""
        if self.mdp is None or self.plan is None:
            return None
        return greedy_is_optimal(self.mdp, self.q, self.config.gamma, self.plan.v)

    def policy_agreement(self) -> float | None:
        """Share of decision states whose greedy action is among the optimal ones."""
        if self.mdp is None or self.plan is None:
            return None
        best = self.plan.optimal_actions()
        states = np.flatnonzero(~self.mdp.terminal_mask)
        chosen = greedy_policy(self.q, self.mdp)[states]
        return float(best[states, chosen].mean())

    def evaluate(self, episodes: int = 100, *, seed: int = 0) -> Evaluation:
        """Run the greedy policy (no exploration, random tie-breaks) for fresh episodes."""
        if self.mdp is None:
            raise ConvergenceError("evaluation needs the environment's model; this run has none")
        return evaluate_greedy(
            self.mdp, self.q, episodes=episodes, seed=seed, max_steps=self.config.max_steps
        )

    def values(self) -> NDArray[np.float64]:
        """``V(s) = max_a Q(s, a)``, 0 where nothing is decided (goal and wall cells)."""
        v = self.q.max(axis=1)
        if self.mdp is not None:
            v[self.mdp.terminal_mask] = 0.0
        return np.asarray(v)

    def best_actions(self) -> list[list[int]]:
        """Every action tied for best per state (empty where nothing is decided).

        The greedy path and :meth:`evaluate` pick among these at random.
        """
        best = optimal_action_mask(self.q)
        decided = (
            ~self.mdp.terminal_mask if self.mdp is not None else np.ones(len(self.q), dtype=bool)
        )
        return [
            np.flatnonzero(best[state]).tolist() if decided[state] else []
            for state in range(len(self.q))
        ]

    def header(self) -> dict[str, Any]:
        """What the run was and what it cost: the fields every JSON form of runs starts with.

        :meth:`to_dict`, the many-seed summary and the sweep's rows all begin with these.
        """
        return {
            "env": self.env_name,
            "algo": self.algo,
            "seed": self.seed,
            "backend": self.backend,
            "seconds": self.seconds,
            "steps": self.steps,
            "episodes": len(self.returns),
            "config": self.config.as_dict(),
        }

    def to_dict(self, *, evaluation_episodes: int = 100) -> dict[str, Any]:
        """The one JSON form of a run (CLI ``--json``, ``POST /api/train``, run files).

        The fields are listed in docs/architecture.md ("JSON shapes"). ``path`` is the
        list of states the greedy walk visits and ``rollout`` the whole walk; both, with
        ``evaluation`` and ``success_rate``, are null when the run has no model.
        """
        payload: dict[str, Any] = {
            **self.header(),
            "q": self.q.tolist(),
            "v": self.values().tolist(),
            "policy": self.policy,
            "best_actions": self.best_actions(),
            "returns": self.returns.tolist(),
            "lengths": self.lengths.tolist(),
            "epsilons": self.epsilons.tolist(),
            "successes": self.successes.tolist(),
            "endings": [ENDINGS[code].label for code in self.endings.tolist()],
            "explored": self.explored.tolist(),
            "path": None,
            "rollout": None,
            "evaluation": None,
            "success_rate": None,
            "optimal": self.optimal,
            "late": {"episodes": late_count(len(self.endings)), "endings": self.late_endings()},
            "greedy": self.greedy.to_dict() if self.greedy is not None else None,
            "diagnosis": self.diagnosis.to_dict() if self.diagnosis is not None else None,
            "trace": list(self.trace),
        }
        if self.mdp is not None and self.path is not None:
            evaluation = self.evaluate(evaluation_episodes, seed=self.seed)
            payload["path"] = self.path.states
            payload["rollout"] = self.path.to_dict()
            payload["evaluation"] = evaluation.to_dict()
            payload["success_rate"] = evaluation.success_rate
        return payload


def greedy_is_optimal(
    mdp: TabularMDP,
    q: NDArray[np.float64],
    gamma: float,
    optimal_v: NDArray[np.float64] | None = None,
) -> bool:
    """Does acting greedily on ``q`` earn the optimal expected discounted return from the start?

    The greedy policy (first best action) is evaluated exactly and compared with value
    iteration's value of the start (``optimal_v`` when already known). A policy whose values
    never settle (it loops forever with γ = 1) is not optimal.
    """
    from rewardlab.planning import policy_evaluation, value_iteration
    from rewardlab.planning.reach import can_end

    if optimal_v is None:
        optimal_v = value_iteration(mdp, gamma=gamma).v
    optimum = float(mdp.start @ optimal_v)
    policy = greedy_policy(q, mdp)
    if gamma == 1.0 and not can_end(mdp, policy):
        # Undiscounted, a walk that never ends is worth ±∞ (or 0 if nothing is paid): no
        # need for thousands of evaluation sweeps to find that out.
        return False
    try:
        achieved = policy_evaluation(mdp, policy, gamma=gamma)
    except ConvergenceError:
        return False
    return abs(float(mdp.start @ achieved.v) - optimum) <= 1e-6 * max(1.0, abs(optimum))


def evaluate_greedy(
    mdp: TabularMDP,
    q: NDArray[np.float64],
    *,
    episodes: int = 100,
    seed: int = 0,
    max_steps: int | None = None,
) -> Evaluation:
    """Success rate and mean return of the greedy policy over ``episodes`` fresh episodes."""
    whole(episodes, "episodes", 1)
    rng = np.random.default_rng(seed)
    cap = step_cap(max_steps, mdp.max_steps)
    # The same ties as the greedy path: actions within TIE_TOLERANCE of the best.
    best = optimal_action_mask(q)
    # Plain lists and bisect rather than numpy per step: the same draws from the same stream
    # (``rng.choice`` of a list of n ties is ``rng.integers(n)``, which draws nothing for one
    # tie), about ten times faster, which a web request evaluating 100 × 1,000 steps needs.
    ties = [np.flatnonzero(row).tolist() for row in best]
    cum = np.cumsum(mdp.prob, axis=2).tolist()
    reward, next_state = mdp.reward.tolist(), mdp.next_state.tolist()
    terminated, ending = mdp.terminated.tolist(), mdp.endings.tolist()
    last_outcome = mdp.n_outcomes - 1
    draw, pick = rng.random, rng.integers
    counts = [0] * len(ENDINGS)
    total_return = 0.0
    total_length = 0
    for _ in range(episodes):
        state = int(rng.choice(mdp.n_states, p=mdp.start))
        length = 0
        for _ in range(cap):
            length += 1
            tied = ties[state]
            action = tied[0] if len(tied) == 1 else tied[int(pick(len(tied)))]
            k = min(bisect_right(cum[state][action], draw()), last_outcome)
            total_return += reward[state][action][k]
            if terminated[state][action][k]:
                how = ending[state][action][k]
                break
            state = next_state[state][action][k]
        else:
            how = Ending.TIME_LIMIT
        counts[how] += 1
        total_length += length
    shares = {e.label: counts[e] / episodes for e in ENDINGS}
    return Evaluation(
        episodes, shares[Ending.GOAL.label], total_return / episodes, total_length / episodes,
        shares,
    )
