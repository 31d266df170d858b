"""The chapter's final quiz (8.17): ten questions, +1 right, −0.5 wrong, 0 blank.

One bank serves the terminal quiz and the web lab. Every option has an id that names it
whatever order it is shown in, so answers are option ids and grading never depends on a
position. True/false statements offer "True" then "False"; each other question's options
are shuffled per attempt (:func:`served`), so the right one is not always in the same
place. The bank is checked when this module loads (:func:`check_bank`).
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from rewardlab.errors import ConfigError

MARK_RIGHT = 1.0
MARK_WRONG = -0.5
MARK_BLANK = 0.0
_ID = re.compile(r"[a-z0-9]+(?:-[a-z0-9]+)*")
"""Ids are lower-case words joined by hyphens: safe in a URL, an HTML value and a CLI."""


@dataclass(frozen=True)
class Option:
    """One option of a question: ``id`` names it in answers, ``text`` is what is shown."""

    id: str
    text: str

    def public(self) -> dict[str, str]:
        return {"id": self.id, "text": self.text}


TRUE_FALSE = (Option("true", "True"), Option("false", "False"))


@dataclass(frozen=True)
class Question:
    """One quiz question; ``answer`` is the id of its right option."""

    id: str
    text: str
    options: tuple[Option, ...]
    answer: str
    explanation: str
    """Why the right option is right, shown as feedback after grading."""

    @property
    def true_false(self) -> bool:
        return self.options == TRUE_FALSE

    def option(self, option_id: str) -> Option | None:
        """The option with this id, or None."""
        return next((option for option in self.options if option.id == option_id), None)

    def right(self) -> Option:
        """The right option (:func:`check_bank` has made sure there is one)."""
        found = self.option(self.answer)
        assert found is not None
        return found

    def public(self) -> dict[str, Any]:
        """The question without its answer, for sending to a learner."""
        return {
            "id": self.id,
            "text": self.text,
            "options": [option.public() for option in self.options],
        }


QUESTIONS: tuple[Question, ...] = (
    Question(
        "q1",
        "Reinforcement Learning learns through rewards and penalties.",
        TRUE_FALSE,
        "true",
        "RL learns from the consequences of its actions (rewards and penalties), not from labels.",
    ),
    Question(
        "q2",
        "In RL, the learner is called:",
        (
            Option("environment", "The environment"),
            Option("agent", "The agent"),
            Option("reward", "The reward"),
            Option("label", "The label"),
        ),
        "agent",
        "The agent observes the state, chooses actions and learns; the environment responds.",
    ),
    Question(
        "q3",
        "The environment gives feedback to the agent.",
        TRUE_FALSE,
        "true",
        "After each action the environment returns the new state and a reward or penalty.",
    ),
    Question(
        "q4",
        "A policy is:",
        (
            Option("strategy", "The strategy the agent uses to choose actions"),
            Option("goal-reward", "The reward for reaching the goal"),
            Option("labelled-examples", "A table of labelled training examples"),
            Option("grid", "The grid the robot moves on"),
        ),
        "strategy",
        "A policy maps each state to the action to take, e.g. 'at cell A, move right'.",
    ),
    Question(
        "q5",
        "Q-Learning uses a Q-table to store state-action values.",
        TRUE_FALSE,
        "true",
        "Each Q-table cell Q(s, a) estimates how good action a is in state s.",
    ),
    Question(
        "q6",
        "Exploration means trying new actions.",
        TRUE_FALSE,
        "true",
        "Exploring tries actions whose outcome is not yet known, to discover better rewards.",
    ),
    Question(
        "q7",
        "Exploitation means using the best-known action.",
        TRUE_FALSE,
        "true",
        "Exploiting picks the action with the highest value learned so far.",
    ),
    Question(
        "q8",
        "A robot reaching the goal should normally receive:",
        (
            Option("large-penalty", "A large penalty"),
            Option("no-feedback", "No feedback at all"),
            Option("large-reward", "A large positive reward"),
            Option("small-penalty", "A small penalty"),
        ),
        "large-reward",
        "Reaching the goal is the desired outcome, so it earns the largest reward (+10 here).",
    ),
    Question(
        "q9",
        "Poor reward design can cause wrong learning behavior.",
        TRUE_FALSE,
        "true",
        "The agent maximises whatever the rewards pay for, even when that is not what we meant.",
    ),
    Question(
        "q10",
        "RL can be used in robotics and games.",
        TRUE_FALSE,
        "true",
        "Robot navigation and game-playing agents are two of RL's best-known applications.",
    ),
)


def check_bank(questions: tuple[Question, ...]) -> None:
    """Refuse a bank a learner could not be graded fairly on.

    Raises:
        ConfigError: a question or option id that is used twice or is not a lower-case
            hyphenated word, a question with fewer than two options or two options with
            the same text, or an answer that names none of its question's options.
    """
    seen: set[str] = set()
    for question in questions:
        if question.id in seen:
            raise ConfigError(f"quiz question id {question.id!r} is used twice")
        seen.add(question.id)
        _check_question(question)


def _check_question(question: Question) -> None:
    ids = [question.id, *(option.id for option in question.options)]
    bad = next((name for name in ids if not _ID.fullmatch(name)), None)
    if bad is not None:
        raise ConfigError(
            f"question {question.id!r}: id {bad!r} is not lower-case words joined by hyphens"
        )
    if len(question.options) < 2:
        raise ConfigError(f"question {question.id!r} needs two or more options")
    for what in ("id", "text"):
        values = [getattr(option, what) for option in question.options]
        if len(set(values)) != len(values):
            raise ConfigError(f"question {question.id!r} has two options with the same {what}")
    if question.option(question.answer) is None:
        raise ConfigError(
            f"question {question.id!r} has no right option: its answer {question.answer!r} "
            f"is none of {', '.join(option.id for option in question.options)}"
        )


def _shuffle_key(attempt: int, question: Question, option: Option) -> bytes:
    # A hash rather than random.shuffle: the order an attempt number shows is fixed by
    # this one line, on every Python version and machine, and no question's order
    # depends on another's.
    return hashlib.sha256(f"{attempt}/{question.id}/{option.id}".encode()).digest()


def served(attempt: int) -> tuple[Question, ...]:
    """The questions as attempt number ``attempt`` shows them, in the chapter's order.

    A true/false statement keeps "True", "False"; the other questions' options are
    shuffled, the same way every time for the same ``attempt``.
    """
    return tuple(
        question
        if question.true_false
        else replace(
            question,
            options=tuple(
                sorted(question.options, key=lambda option: _shuffle_key(attempt, question, option))
            ),
        )
        for question in QUESTIONS
    )


def guess_value(n_options: int, right: float = MARK_RIGHT, wrong: float = MARK_WRONG) -> float:
    """What a blind guess among ``n_options`` options scores on average.

    One chance in ``n_options`` of ``right``, the rest of ``wrong``: among two options
    with the chapter's marks, ½ × 1 + ½ × (−0.5) = +0.25; among four, −0.125.
    """
    return (right + (n_options - 1) * wrong) / n_options


@dataclass(frozen=True)
class Grade:
    """The result of one attempt."""

    score: float
    correct: int
    wrong: int
    blank: int
    feedback: list[dict[str, Any]]
    """Per question: ``id``, ``chosen`` (an option id or None), ``answer`` (the right
    option's id), ``answer_text``, ``verdict`` and ``explanation``."""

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


def question(question_id: str) -> Question:
    """The question with this id."""
    for q in QUESTIONS:
        if q.id == question_id:
            return q
    raise ConfigError(f"there is no quiz question {question_id!r}", field="answers")


def _check_answers(answers: Mapping[str, str | None]) -> None:
    for question_id, choice in answers.items():
        q = question(question_id)
        if choice is not None and not (isinstance(choice, str) and q.option(choice)):
            raise ConfigError(
                f"answer to {question_id} must be one of the option ids "
                f"{', '.join(option.id for option in q.options)} or null, got {choice!r}",
                field="answers",
            )


def _verdict(q: Question, choice: str | None) -> str:
    if choice is None:
        return "blank"
    return "correct" if choice == q.answer else "wrong"


def grade(answers: Mapping[str, str | None]) -> Grade:
    """Score an attempt: ``answers`` maps question id → chosen option id (or None).

    A question left out is blank. Grading reads option ids only, so it is the same
    whatever order the options were shown in.

    Raises:
        ConfigError: an unknown question id, or an answer that is none of its options' ids.
    """
    _check_answers(answers)
    feedback = []
    for q in QUESTIONS:
        choice = answers.get(q.id)
        feedback.append(
            {
                "id": q.id,
                "chosen": choice,
                "answer": q.answer,
                "answer_text": q.right().text,
                "verdict": _verdict(q, choice),
                "explanation": q.explanation,
            }
        )
    verdicts = [item["verdict"] for item in feedback]
    correct, wrong, blank = (verdicts.count(v) for v in ("correct", "wrong", "blank"))
    score = correct * MARK_RIGHT + wrong * MARK_WRONG + blank * MARK_BLANK
    return Grade(score, correct, wrong, blank, feedback)


def stored_answer(question_id: str, value: str | int | None) -> str | None:
    """A stored answer as an option id.

    Attempts stored before options had ids hold the chosen option's position, which was
    then its place in this bank (options were not shuffled yet).
    """
    if isinstance(value, int):
        return question(question_id).options[value].id
    return value


check_bank(QUESTIONS)
