"""Pydantic models of every request and response body.

Every number is checked here against DESIGN.md's limits (finite, in range), so handlers
only see input the library accepts; the library's own checks still run behind them.
"""

from __future__ import annotations

from datetime import datetime
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, WithJsonSchema

from rewardlab.lessons.quiz import QUESTIONS
from rewardlab.store.db import NAME_LENGTH
from rewardlab.web.limits import MAX_EPISODES, MAX_MAP_TEXT, MAX_TRACE


def _whole(value: object) -> object:
    # JSON Schema counts 1.0 as an integer, so integer fields take it as 1; strict
    # validation still refuses booleans, strings and 1.5.
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


Whole = Annotated[int, BeforeValidator(_whole)]
"""An integer field of a request body (``5`` or ``5.0``, never ``true`` or ``"5"``)."""
RewardValue = Annotated[float, Field(allow_inf_nan=False, ge=-1_000.0, le=1_000.0)]
"""One entry of a reward table: finite, and small enough to plot."""
Probability = Annotated[float, Field(allow_inf_nan=False, ge=0.0, le=1.0)]
Algorithm = Literal["q_learning", "sarsa", "expected_sarsa", "double_q", "monte_carlo"]
Schedule = Literal["constant", "linear", "exponential", "random", "softmax"]
DangerChoice = Literal["continue", "end", "restart"]
Slip = Annotated[float, Field(allow_inf_nan=False, ge=0.0, lt=1.0)]
"""The chance a move goes sideways: below 1, or a move would never go its way."""
MaxSteps = Annotated[Whole, Field(ge=1, le=1_000)]
"""An episode's time limit in moves."""


class _Strict(BaseModel):
    # Strict, so that a field takes only the JSON type its schema names: true is not 1 and
    # "0.5" is not 0.5 (a number field still takes 1 as 1.0).
    model_config = ConfigDict(extra="forbid", strict=True)


class RewardsIn(_Strict):
    """A reward table (chapter 8.5); entries left out keep the lab's defaults."""

    goal: RewardValue = 10.0
    step: RewardValue = -1.0
    wall: RewardValue = -5.0
    danger: RewardValue = -10.0
    small_goal: RewardValue = 2.0


class WorldIn(_Strict):
    """Which world to use: a built-in map by name, or designed map text, plus its rules."""

    map: str = Field("chapter", max_length=40, description="A built-in map name.")
    text: str | None = Field(
        None, max_length=MAX_MAP_TEXT, description="Designed map text; overrides `map`."
    )
    rewards: RewardsIn | None = None
    danger: DangerChoice | None = None
    slip: Slip | None = None
    max_steps: MaxSteps | None = None


class CompileIn(_Strict):
    """Designed map text and its rules, to be turned into the page's tables."""

    text: str = Field(..., max_length=MAX_MAP_TEXT)
    rewards: RewardsIn = Field(default_factory=RewardsIn)
    danger: DangerChoice = "continue"
    slip: Slip = 0.0
    max_steps: MaxSteps = 100
    name: str = Field("design", max_length=NAME_LENGTH)


class MapOut(BaseModel):
    """A world's layout, rules and MDP tables; the page steps the robot with these."""

    name: str
    summary: str
    rows: list[str]
    """One string per row, one character per cell (``S G g X # .``)."""
    n_rows: int
    n_cols: int
    start: int
    rewards: dict[str, float]
    danger: str | None
    slip: float
    max_steps: int
    action_names: list[str]
    next_state: list[list[list[int]]]
    """Outcome tables shaped ``[state][action][k]``."""
    prob: list[list[list[float]]]
    reward: list[list[list[float]]]
    terminated: list[list[list[bool]]]
    event: list[list[list[str]]]
    """``move``, ``wall``, ``danger``, ``goal`` or ``stay`` per outcome."""
    slipped: list[list[list[bool]]]
    terminal: list[bool]
    blocked: list[bool]


class MapListOut(BaseModel):
    names: list[str]
    maps: list[dict[str, Any]]
    """Per map: ``name``, ``summary``, ``n_rows``, ``n_cols``."""


class SolveIn(WorldIn):
    gamma: Probability = 0.9


class RolloutOut(BaseModel):
    path: list[int]
    actions: list[int]
    rewards: list[float]
    events: list[str]
    steps: int
    total_reward: float
    reached_goal: bool
    loop: bool
    verdict: str


class SolveOut(BaseModel):
    algorithm: str
    gamma: float
    iterations: int
    v: list[float]
    q: list[list[float]]
    policy: list[int | None]
    path: RolloutOut


class TrainIn(WorldIn):
    """A training run (chapter 8.8 and the mini project)."""

    algo: Algorithm = "q_learning"
    episodes: Annotated[Whole, Field(ge=1, le=MAX_EPISODES)] = 500
    seed: Annotated[Whole, Field(ge=0, le=2**32 - 1)] = 0
    alpha: Annotated[float, Field(allow_inf_nan=False, gt=0.0, le=1.0)] = 0.1
    gamma: Probability = 0.9
    epsilon: Probability = 0.1
    schedule: Schedule = "constant"
    epsilon_min: Probability = 0.01
    temperature: Annotated[float, Field(allow_inf_nan=False, gt=0.0, le=100.0)] = 1.0
    trace: Annotated[Whole, Field(ge=0, le=MAX_TRACE)] = 50


class EvaluationOut(BaseModel):
    success_rate: float
    mean_return: float
    mean_length: float


class TrainOut(BaseModel):
    algo: str
    seed: int
    backend: str
    seconds: float
    episodes: int
    q: list[list[float]]
    v: list[float]
    """``max_a Q(s, a)``, 0 where nothing is decided (goal and wall cells)."""
    policy: list[int | None]
    """The first best action per state (null on goal and wall cells)."""
    best_actions: list[list[int]]
    """Every action tied for best per state (empty on goal and wall cells)."""
    returns: list[float]
    lengths: list[int]
    epsilons: list[float]
    successes: list[bool]
    explored: list[int]
    path: RolloutOut
    evaluation: EvaluationOut
    optimal: bool | None
    trace: list[dict[str, Any]]
    """The first single updates: state, action, reward, old_q, future, target, new_q, …"""


class QuestionOut(BaseModel):
    id: str
    text: str
    options: list[str]


class QuizOut(BaseModel):
    questions: list[QuestionOut]
    marks: dict[str, float]


_ANSWERS_SCHEMA = {
    "type": "object",
    "properties": {
        q.id: {
            "anyOf": [
                {"type": "integer", "minimum": 0, "maximum": len(q.options) - 1},
                {"type": "null"},
            ]
        }
        for q in QUESTIONS
    },
    "additionalProperties": False,
}
"""What the grader accepts, question by question; the grader itself checks ids and ranges."""


class GradeIn(_Strict):
    # Strict (as every body is), so that true/false never pass as option 1/0.
    answers: Annotated[
        dict[str, Whole | None], WithJsonSchema(_ANSWERS_SCHEMA, mode="validation")
    ] = Field(..., max_length=50, description="Question id → chosen option index (null: blank).")
    name: str = Field("", max_length=NAME_LENGTH, description="The learner's name (optional).")


class GradeOut(BaseModel):
    score: float
    max_score: float
    correct: int
    wrong: int
    blank: int
    feedback: list[dict[str, Any]]
    attempt_id: int


class AttemptOut(BaseModel):
    id: int
    name: str
    score: float
    answers: dict[str, int | None]
    created_at: datetime


class AttemptListOut(BaseModel):
    attempts: list[AttemptOut]


class DesignIn(_Strict):
    """A design to save: map text, its reward table and its rules (left out: defaults)."""

    name: str = Field(..., min_length=1, max_length=NAME_LENGTH)
    text: str = Field(..., max_length=MAX_MAP_TEXT)
    rewards: RewardsIn = Field(default_factory=RewardsIn)
    danger: DangerChoice | None = None
    slip: Slip | None = None
    max_steps: MaxSteps | None = None


class DesignOut(BaseModel):
    """A saved design, its reward table and rules filled in."""

    id: int
    name: str
    text: str
    rewards: dict[str, float]
    danger: DangerChoice
    slip: float
    max_steps: int
    created_at: datetime


class DesignListOut(BaseModel):
    designs: list[DesignOut]


class ExampleOut(BaseModel):
    id: str
    section: str
    title: str
    code: str
    output: str
    chapter_output: str
    note: str
    seed: int | None
    follow_up: str


class ExampleListOut(BaseModel):
    examples: list[ExampleOut]


class ErrorOut(BaseModel):
    """Every 4xx answer: which field was wrong and a sentence on how to fix it."""

    detail: Any
    field: str | None
    message: str
