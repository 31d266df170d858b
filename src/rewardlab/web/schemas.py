"""Pydantic models of every request and response body.

Every number is checked here against the lab's limits (:mod:`rewardlab.web.fields`, built
from :mod:`rewardlab.limits`), so handlers only see input the library accepts; the
library's own checks still run behind them. Names (algorithms, schedules, danger rules)
come from the library's tables.
"""

from __future__ import annotations

from datetime import datetime
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, WithJsonSchema

from rewardlab.agents.config import SCHEDULES
from rewardlab.agents.learners import ALGORITHMS
from rewardlab.envs.rewards import DangerMode
from rewardlab.lessons.quiz import QUESTIONS
from rewardlab.limits import (
    DEFAULT_MAX_STEPS,
    DEFAULT_TRACE,
    MAP_NAME_LENGTH,
    MAX_ANSWERS,
    MAX_MAP_TEXT,
    NAME_LENGTH,
)
from rewardlab.web.fields import FIELDS

DANGER_MODES: tuple[str, ...] = tuple(mode.value for mode in DangerMode)
NAME = r"\S"
"""A name has something besides spaces (the handlers store it stripped)."""
OPTIONAL_NAME = r"^$|\S"
"""An optional name is empty, or has something besides spaces."""

if TYPE_CHECKING:
    # A Literal built from a table is not a type a checker can read; to it these are names.
    Algorithm = str
    Schedule = str
    DangerChoice = str
else:
    # Literal[("a", "b")] is Literal["a", "b"]: the OpenAPI schema shows each as an enum.
    Algorithm = Literal[ALGORITHMS]
    Schedule = Literal[SCHEDULES]
    DangerChoice = Literal[DANGER_MODES]


def _whole(value: object) -> object:
    # JSON Schema counts 1.0 as an integer, so integer fields take it as 1; strict
    # validation still refuses booleans, strings and 1.5.
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


_AS_WHOLE = BeforeValidator(_whole)
# A bounded integer lists its bounds before this validator: after it, pydantic still checks
# them but can no longer write them into the JSON schema as minimum and maximum.
Whole = Annotated[int, _AS_WHOLE]
"""An integer field of a request body (``5`` or ``5.0``, never ``true`` or ``"5"``)."""
RewardValue = Annotated[float, FIELDS["reward"].field()]
"""One entry of a reward table: finite, and small enough to plot."""
Slip = Annotated[float, FIELDS["slip"].field()]
"""The chance a move goes sideways."""
MaxSteps = Annotated[int, FIELDS["max_steps"].field(), _AS_WHOLE]
"""An episode's time limit in moves."""
Gamma = Annotated[float, FIELDS["gamma"].field()]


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

    map: str = Field("chapter", max_length=MAP_NAME_LENGTH, description="A built-in map name.")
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
    max_steps: MaxSteps = DEFAULT_MAX_STEPS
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
    arrows: list[str]
    """One arrow per action, in action order, for drawing policies."""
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
    gamma: Gamma = 0.9


class RolloutOut(BaseModel):
    """The greedy walk from the start (:meth:`rewardlab.planning.paths.Rollout.to_dict`)."""

    path: list[int]
    actions: list[int]
    rewards: list[float]
    events: list[str]
    """The event label of each move (``move``, ``wall``, …)."""
    steps: int
    total_reward: float
    reached_goal: bool
    loop: bool
    stochastic: bool
    """Moves can slip: the walk shows where each move is aimed, not a sure outcome."""
    verdict: str


class SolveOut(BaseModel):
    """:meth:`rewardlab.planning.result.PlanResult.to_dict`, as ``solve --json`` prints it."""

    algorithm: str
    gamma: float
    iterations: int
    v: list[float]
    q: list[list[float]]
    policy: list[int | None]
    path: list[int]
    """The states the optimal walk visits, from the start."""
    rollout: RolloutOut


class TrainIn(WorldIn):
    """A training run (chapter 8.8 and the mini project)."""

    algo: Algorithm = "q_learning"
    episodes: Annotated[int, FIELDS["episodes"].field(), _AS_WHOLE] = 500
    seed: Annotated[int, FIELDS["seed"].field(), _AS_WHOLE] = 0
    alpha: Annotated[float, FIELDS["alpha"].field()] = 0.1
    gamma: Gamma = 0.9
    epsilon: Annotated[float, FIELDS["epsilon"].field()] = 0.1
    schedule: Schedule = "constant"
    epsilon_min: Annotated[float, FIELDS["epsilon_min"].field()] = 0.01
    temperature: Annotated[float, FIELDS["temperature"].field()] = 1.0
    trace: Annotated[int, FIELDS["trace"].field(), _AS_WHOLE] = DEFAULT_TRACE


class SubmitIn(_Strict):
    """The mini project's run on the class map: the learner and its settings."""

    algo: Algorithm = "q_learning"
    episodes: Annotated[int, FIELDS["episodes"].field(), _AS_WHOLE] = 500
    seed: Annotated[int, FIELDS["seed"].field(), _AS_WHOLE] = 0
    alpha: Annotated[float, FIELDS["alpha"].field()] = 0.1
    gamma: Gamma = 0.9
    epsilon: Annotated[float, FIELDS["epsilon"].field()] = 0.1
    schedule: Schedule = "constant"
    epsilon_min: Annotated[float, FIELDS["epsilon_min"].field()] = 0.01
    temperature: Annotated[float, FIELDS["temperature"].field()] = 1.0


class StudentOut(BaseModel):
    id: int
    name: str


class SubmissionOut(BaseModel):
    """A student's trained robot on the class map: its greedy walk's return and steps."""

    id: int
    student: str
    map: str
    algo: str
    episodes: int
    total_return: float
    steps: int
    reached_goal: bool
    optimal: bool
    created_at: datetime


class ShareIn(_Strict):
    shared: bool
    """True: every student sees the design; false: it is taken down (only its owner sees it)."""


class ClassOut(BaseModel):
    """The teacher's view of the class (``GET /api/teacher/class``)."""

    students: list[dict[str, Any]]
    """Per student: attempts, latest and best score, latest verdict per question, best robot."""
    questions: list[dict[str, Any]]
    """Per question: right, wrong, blank among the students' latest attempts, the section."""
    submissions: list[SubmissionOut]
    designs: list[dict[str, Any]]
    attempts: int
    poll_seconds: int
    pool: dict[str, int]


class ConfigOut(BaseModel):
    """The hyper-parameters a run used (:class:`rewardlab.agents.config.TDConfig`)."""

    episodes: int
    alpha: float
    gamma: float
    epsilon: float
    schedule: str
    epsilon_min: float
    decay_fraction: float
    temperature: float
    max_steps: int | None
    q_init: float


class EvaluationOut(BaseModel):
    """How the greedy policy did over fresh episodes."""

    episodes: int
    success_rate: float
    mean_return: float
    mean_length: float


class TraceStepOut(BaseModel):
    """One recorded update and its arithmetic."""

    episode: int
    step: int
    state: int
    action: int
    reward: float
    next_state: int
    terminated: bool
    old_q: float
    future: float
    target: float
    new_q: float
    alpha: float
    gamma: float
    explored: bool
    event: str


class TrainOut(BaseModel):
    """:meth:`rewardlab.agents.result.TrainResult.to_dict`: the one JSON form of a run.

    ``path``, ``rollout``, ``evaluation`` and ``success_rate`` are null there for a run
    without a model; every web world has one, so here they are always filled in.
    """

    env: str
    algo: str
    seed: int
    backend: str
    seconds: float
    steps: int
    episodes: int
    config: ConfigOut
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
    path: list[int]
    """The states the greedy walk visits, from the start."""
    rollout: RolloutOut
    evaluation: EvaluationOut
    success_rate: float
    optimal: bool | None
    trace: list[TraceStepOut]


class QuestionOut(BaseModel):
    id: str
    text: str
    options: list[str]


class MarksOut(BaseModel):
    """What one answer scores (:mod:`rewardlab.lessons.quiz`)."""

    right: float
    wrong: float
    blank: float


class QuizOut(BaseModel):
    questions: list[QuestionOut]
    marks: MarksOut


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
    ] = Field(
        ..., max_length=MAX_ANSWERS, description="Question id → chosen option index (null: blank)."
    )
    name: str = Field(
        "",
        max_length=NAME_LENGTH,
        pattern=OPTIONAL_NAME,
        description="The learner's name (optional; not only spaces).",
    )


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
    total: int | None = None
    """How many attempts there are in all (in classroom mode: this student's)."""


class DesignIn(_Strict):
    """A design to save: map text, its reward table and its rules (left out: defaults)."""

    name: str = Field(..., min_length=1, max_length=NAME_LENGTH, pattern=NAME)
    text: str = Field(..., max_length=MAX_MAP_TEXT)
    rewards: RewardsIn = Field(default_factory=RewardsIn)
    danger: DangerChoice | None = None
    slip: Slip | None = None
    max_steps: MaxSteps | None = None


class DesignOut(BaseModel):
    """A saved design, its reward table and rules filled in."""

    id: int
    name: str
    shared: bool = False
    """Shared by the teacher with the whole class."""
    mine: bool = True
    """Saved by the student asking (always true outside classroom mode)."""
    text: str
    rewards: dict[str, float]
    danger: DangerChoice
    slip: float
    max_steps: int
    created_at: datetime


class PageOut(BaseModel):
    """Where a page of a list lies: ask again with ``offset=next_offset`` for the next."""

    total: int
    limit: int
    offset: int
    next_offset: int | None


class DesignListOut(PageOut):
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


class BoundOut(BaseModel):
    """What one numeric field accepts (:class:`rewardlab.web.fields.Bound`)."""

    min: int | float
    max: int | float
    min_exclusive: bool
    max_exclusive: bool
    whole: bool
    words: str
    """The bound as the refusals word it: "a whole number from 1 to 5000"."""


class LimitsOut(BaseModel):
    fields: dict[str, BoundOut]
    """Per field name (``reward``: each reward entry; ``side``: designed rows and columns)."""
    constants: dict[str, int | float]
    """Every constant of :mod:`rewardlab.limits`, its name lower-cased."""


class LearnerOut(BaseModel):
    """One row of the learner table (:class:`rewardlab.agents.learners.Learner`)."""

    name: str
    cli_name: str
    label: str
    summary: str
    target: str
    reference: str
    aliases: list[str]
    options: list[str]
    needs_model: bool


class MetaOut(BaseModel):
    """What the page reads once at start instead of restating it."""

    limits: LimitsOut
    algorithms: list[LearnerOut]
    schedules: list[str]
    events: dict[str, str]
    """Per event label, the library's words for it (``wall`` → "hit the wall")."""
    slip_prefix: str
    """Put before an event's words when the move slipped."""
    marks: MarksOut
    default_trace: int
    """Single updates a training run records unless asked for another number."""


class ErrorOut(BaseModel):
    """Every 4xx answer: which field was wrong and a sentence on how to fix it."""

    detail: Any
    field: str | None
    message: str
