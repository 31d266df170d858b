"""`rewardlab quiz` answered key by key in a pseudo-terminal, and with --answers."""

from __future__ import annotations

import json
from collections.abc import Callable

import pytest

from rewardlab.cli.quiz import parse_answer, parse_answer_list
from rewardlab.errors import ConfigError
from rewardlab.lessons.quiz import QUESTIONS, grade

from .conftest import Run, Terminal

# Per question, what is typed at the prompt: right (R), wrong (W) or blank (B).
TYPED = [
    ("1", "R"),  # q1 True
    ("1", "W"),  # q2 "The environment"
    ("", "B"),  # q3 Enter alone skips
    ("1", "R"),  # q4 the strategy
    ("2", "W"),  # q5 False
    ("s", "B"),  # q6 s skips
    ("1", "R"),  # q7 True
    ("3", "R"),  # q8 a large positive reward
    ("1", "R"),  # q9 True (typed after a wrong key, see below)
    ("2", "W"),  # q10 False
]


def test_a_mixed_attempt_scores_exactly(terminal: Callable[..., Terminal]) -> None:
    term = terminal("quiz")
    for number, (question, (typed, _)) in enumerate(zip(QUESTIONS, TYPED, strict=True), 1):
        mark = term.wait_for(f"Question {number} of 10")
        term.wait_for(question.text, after=mark - 20)
        term.wait_for("Enter or s to skip):", after=mark)
        if number == 9:
            term.send("9\r")
            term.wait_for("'9' is not an option: type a number 1 to 2", after=mark)
            mark = len(term.text)
            term.wait_for("Enter or s to skip):", after=mark - 40)
        term.send(typed + "\r")
    end = term.wait_for("blank × 0)")
    assert term.finish() == 0
    # 5 right, 3 wrong, 2 blank: 5 × 1 − 3 × 0.5 = 3.5
    assert (
        "Your Score: 3.5 out of 10  (5 right × +1, 3 wrong × −0.5, 2 blank × 0)" in term.text[:end]
    )
    feedback = term.text[term.text.index("Feedback") : end]
    assert feedback.count("correct") == 5
    assert feedback.count("wrong") == 3 + 1  # three rows plus the score line
    assert "The agent observes the state" in feedback  # q2's explanation after a wrong answer


def test_the_terminal_and_the_bank_agree() -> None:
    answers = {
        q.id: (None if verdict == "B" else int(typed) - 1)
        for q, (typed, verdict) in zip(QUESTIONS, TYPED, strict=True)
    }
    result = grade(answers)
    assert (result.score, result.correct, result.wrong, result.blank) == (3.5, 5, 3, 2)
    letters = {"correct": "R", "wrong": "W", "blank": "B"}
    assert [letters[item["verdict"]] for item in result.feedback] == [v for _, v in TYPED]


def test_answers_option_grades_without_asking(run: Run) -> None:
    code, out, _ = run("quiz", "--answers", "1,2,1,1,1,1,1,3,1,1", "--json")
    assert code == 0
    result = json.loads(out)
    assert result["score"] == 10.0 and result["correct"] == 10
    code, out, _ = run("quiz", "--answers", "2,1,,,,,,,,", "--json")
    result = json.loads(out)
    assert (result["score"], result["wrong"], result["blank"]) == (-1.0, 2, 8)


def test_answers_option_names_the_bad_entry(run: Run) -> None:
    code, out, err = run("quiz", "--answers", "1,5,,,,,,,,")
    assert code == 2 and out == ""
    assert err.startswith(
        "error: --answers, question q2: '5' is not an option: type a number 1 to 4"
    )


@pytest.mark.parametrize(
    ("text", "count"), [("1", "1 entry"), ("2,1", "2 entries"), ("1," * 10, "11 entries")]
)
def test_answers_option_needs_one_entry_per_question(run: Run, text: str, count: str) -> None:
    code, out, err = run("quiz", "--answers", text)
    assert (code, out) == (2, "")
    assert err == (
        f"error: --answers has {count} but the quiz has 10 questions; give one per question, "
        'leaving blanks empty, e.g. "1,2,,1,,,,,,"\n'
    )


@pytest.mark.parametrize(("text", "index"), [("1", 0), (" 2\n", 1), ("", None), ("S", None)])
def test_parse_answer(text: str, index: int | None) -> None:
    assert parse_answer(text, 2) == index


@pytest.mark.parametrize("text", ["0", "3", "true", "-1"])
def test_parse_answer_rejects(text: str) -> None:
    with pytest.raises(ConfigError, match="type a number 1 to 2"):
        parse_answer(text, 2)


def test_answer_list_reads_empty_entries_and_s_as_blanks() -> None:
    answers = parse_answer_list("1,,s,2,,,,,,2")
    assert answers == {f"q{n}": None for n in range(1, 11)} | {"q1": 0, "q4": 1, "q10": 1}
    with pytest.raises(ConfigError, match="--answers has 3 entries"):
        parse_answer_list("1,,s")
