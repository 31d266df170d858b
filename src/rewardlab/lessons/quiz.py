"""The chapter's final quiz (8.17): ten questions, +1 right, −0.5 wrong, 0 blank.

One bank serves the terminal quiz and the web lab. True/false statements offer the
options "True" and "False"; the others have one right option among plausible wrong ones.
The bank is checked when this module loads (unique ids, exactly one right option each).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from rewardlab.errors import ConfigError

MARK_RIGHT = 1.0
MARK_WRONG = -0.5
MARK_BLANK = 0.0
TRUE_FALSE = ("True", "False")


@dataclass(frozen=True)
class Question:
    """One quiz question; ``answer`` is the index of the right option."""

    id: str
    text: str
    options: tuple[str, ...]
    answer: int
    explanation: str
    """Why the right option is right, shown as feedback after grading."""

    def public(self) -> dict[str, Any]:
        """The question without its answer, for sending to a learner."""
        return {"id": self.id, "text": self.text, "options": list(self.options)}


QUESTIONS: tuple[Question, ...] = (
    Question(
        "q1",
        "Reinforcement Learning learns through rewards and penalties.",
        TRUE_FALSE,
        0,
        "RL learns from the consequences of its actions (rewards and penalties), not from labels.",
    ),
    Question(
        "q2",
        "In RL, the learner is called:",
        ("The environment", "The agent", "The reward", "The label"),
        1,
        "The agent observes the state, chooses actions and learns; the environment responds.",
    ),
    Question(
        "q3",
        "The environment gives feedback to the agent.",
        TRUE_FALSE,
        0,
        "After each action the environment returns the new state and a reward or penalty.",
    ),
    Question(
        "q4",
        "A policy is:",
        (
            "The strategy the agent uses to choose actions",
            "The reward for reaching the goal",
            "A table of labelled training examples",
            "The grid the robot moves on",
        ),
        0,
        "A policy maps each state to the action to take, e.g. 'at cell A, move right'.",
    ),
    Question(
        "q5",
        "Q-Learning uses a Q-table to store state-action values.",
        TRUE_FALSE,
        0,
        "Each Q-table cell Q(s, a) estimates how good action a is in state s.",
    ),
    Question(
        "q6",
        "Exploration means trying new actions.",
        TRUE_FALSE,
        0,
        "Exploring tries actions whose outcome is not yet known, to discover better rewards.",
    ),
    Question(
        "q7",
        "Exploitation means using the best-known action.",
        TRUE_FALSE,
        0,
        "Exploiting picks the action with the highest value learned so far.",
    ),
    Question(
        "q8",
        "A robot reaching the goal should normally receive:",
        ("A large penalty", "No feedback at all", "A large positive reward", "A small penalty"),
        2,
        "Reaching the goal is the desired outcome, so it earns the largest reward (+10 here).",
    ),
    Question(
        "q9",
        "Poor reward design can cause wrong learning behavior.",
        TRUE_FALSE,
        0,
        "The agent maximises whatever the rewards pay for, even when that is not what we meant.",
    ),
    Question(
        "q10",
        "RL can be used in robotics and games.",
        TRUE_FALSE,
        0,
        "Robot navigation and game-playing agents are two of RL's best-known applications.",
    ),
)


@dataclass(frozen=True)
class Grade:
    """The result of one attempt."""

    score: float
    correct: int
    wrong: int
    blank: int
    feedback: list[dict[str, Any]]
    """Per question: id, chosen option (or None), the right option, verdict, explanation."""

    @property
    def max_score(self) -> float:
        return MARK_RIGHT * len(self.feedback)

    def to_dict(self) -> dict[str, Any]:
        return {
            "score": self.score,
            "max_score": self.max_score,
            "correct": self.correct,
            "wrong": self.wrong,
            "blank": self.blank,
            "feedback": self.feedback,
        }


def check_bank(questions: tuple[Question, ...]) -> None:
    """Raise ConfigError unless ids are unique and every answer names one of its options."""
    seen: set[str] = set()
    for question in questions:
        if question.id in seen:
            raise ConfigError(f"quiz question id {question.id!r} is used twice")
        seen.add(question.id)
        if len(set(question.options)) != len(question.options) or len(question.options) < 2:
            raise ConfigError(f"question {question.id!r} needs two or more distinct options")
        if not 0 <= question.answer < len(question.options):
            raise ConfigError(f"question {question.id!r} has no right option at {question.answer}")


def question(question_id: str) -> Question:
    """The question with this id."""
    for q in QUESTIONS:
        if q.id == question_id:
            return q
    raise ConfigError(f"there is no quiz question {question_id!r}", field="answers")


def grade(answers: Mapping[str, int | None]) -> Grade:
    """Score an attempt: ``answers`` maps question id → chosen option index (or None).

    Raises:
        ConfigError: an unknown question id or an option index out of range.
    """
    for question_id, choice in answers.items():
        q = question(question_id)
        if choice is not None and not (
            isinstance(choice, int)
            and not isinstance(choice, bool)
            and 0 <= choice < len(q.options)
        ):
            raise ConfigError(
                f"answer to {question_id} must be an option index 0 to {len(q.options) - 1} "
                f"or null, got {choice!r}",
                field="answers",
            )
    correct = wrong = blank = 0
    feedback = []
    for q in QUESTIONS:
        choice = answers.get(q.id)
        if choice is None:
            blank += 1
            verdict = "blank"
        elif choice == q.answer:
            correct += 1
            verdict = "correct"
        else:
            wrong += 1
            verdict = "wrong"
        feedback.append(
            {
                "id": q.id,
                "chosen": choice,
                "answer": q.answer,
                "answer_text": q.options[q.answer],
                "verdict": verdict,
                "explanation": q.explanation,
            }
        )
    score = correct * MARK_RIGHT + wrong * MARK_WRONG + blank * MARK_BLANK
    return Grade(score, correct, wrong, blank, feedback)


check_bank(QUESTIONS)
