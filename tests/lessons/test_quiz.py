"""The quiz bank (8.17): its texts and answers against the chapter, its checks, its grading.

Mutation testing (issue 14) found renamed feedback keys, a bank checker no test reached,
and a bank never compared with the chapter; each has a test here. The shuffle tests show
that where the right option sits gives nothing away.
"""

from __future__ import annotations

import math
import re
from dataclasses import replace

import pytest

from rewardlab.errors import ConfigError
from rewardlab.lessons.quiz import (
    MARK_BLANK,
    MARK_RIGHT,
    MARK_WRONG,
    QUESTIONS,
    TRUE_FALSE,
    Option,
    Question,
    check_bank,
    grade,
    guess_value,
    served,
    stored_answer,
)

# The chapter's 8.17, word for word (blank lines dropped).
CHAPTER_8_17 = """\
8.17 Interactive Final Assessment Quiz
Each correct answer gives +1 mark. Each wrong answer gives -0.5 mark.
1. Reinforcement Learning learns through rewards and penalties.
2. In RL, the learner is called:
3. The environment gives feedback to the agent.
4. A policy is:
5. Q-Learning uses a Q-table to store state-action values.
6. Exploration means trying new actions.
7. Exploitation means using the best-known action.
8. A robot reaching the goal should normally receive:
9. Poor reward design can cause wrong learning behavior.
10. RL can be used in robotics and games.
Your Score: 0
"""

# Per question, a passage of the chapter (its tables run cells together, as here) and the
# words in it that settle the answer: a true statement says them, and so does the right
# option of a multiple-choice question, while no wrong option says them all.
EVIDENCE: dict[str, tuple[str, tuple[str, ...]]] = {
    "q1": ("Reinforcement LearningLearns from rewards and penalties.", ("rewards and penalties",)),
    "q2": ("The learner, called an agent, takes actions", ("agent",)),
    "q3": ("The reward function defines how the environment gives feedback.", ("environment",)),
    "q4": ("PolicyStrategy used to choose actions.", ("strategy", "choose actions")),
    "q5": ("A Q-table stores values for each state-action pair.", ("q-table", "state-action")),
    "q6": ("Exploration\n\nThe agent tries new actions", ("exploration", "new actions")),
    "q7": ("Exploitation\n\nThe agent uses the best-known action.", ("best-known action",)),
    "q8": ("Reaches goalLarge positive rewardBest outcome", ("large positive reward",)),
    "q9": ("Reward is poorly designedAgent learns wrong behavior", ("wrong", "behavior")),
    "q10": ("RoboticsRobot movement, grasping objects, navigation\nGamesAI players", ("robotics",)),
}

SEEDS = range(200)
# A fair shuffle puts the right option at each of k places with chance 1/k, independently
# per question and seed. Counts and mean scores over 200 seeds are then sums of
# independent draws, close to normal; 4.5 standard deviations one way has a chance of
# 3.4e-6, so even over every question, place and side tested (fewer than 30) a fair
# shuffle fails with a chance below 1e-4, while an unshuffled bank (the right option in
# one place every time) is many deviations out.
Z = 4.5
MULTIPLE_CHOICE = [q for q in QUESTIONS if not q.true_false]


def _chapter_questions() -> list[str]:
    return [m[1] for m in re.finditer(r"^\d+\. (.+)$", CHAPTER_8_17, re.MULTILINE)]


def test_the_bank_asks_the_chapters_ten_questions_in_order() -> None:
    assert [q.text for q in QUESTIONS] == _chapter_questions()
    assert [q.id for q in QUESTIONS] == [f"q{n}" for n in range(1, 11)]


def test_the_marks_are_the_chapters() -> None:
    right, wrong = re.findall(r"gives ([+-][\d.]+) mark", CHAPTER_8_17)
    assert (float(right), float(wrong), 0.0) == (MARK_RIGHT, MARK_WRONG, MARK_BLANK)


@pytest.mark.parametrize("q", QUESTIONS, ids=lambda q: q.id)
def test_each_answer_is_what_the_chapter_says(q: Question) -> None:
    passage, words = EVIDENCE[q.id]
    assert all(word in passage.lower() for word in words)
    if q.true_false:
        # Every statement of the chapter's quiz is one the chapter makes.
        assert q.answer == "true"
        assert all(word in q.text.lower() for word in words)
    else:
        saying = [o.id for o in q.options if all(word in o.text.lower() for word in words)]
        assert saying == [q.answer]


def test_the_bank_passes_its_own_check() -> None:
    check_bank(QUESTIONS)


Q2 = QUESTIONS[1]
_REFUSED = {
    "a question id used twice": (
        (QUESTIONS[0], replace(QUESTIONS[2], id="q1")),
        "quiz question id 'q1' is used twice",
    ),
    "no right option": (
        (replace(Q2, answer="robot"),),
        "question 'q2' has no right option: its answer 'robot' is none of environment, agent",
    ),
    "a one-option question": (
        (replace(Q2, options=(Option("agent", "The agent"),)),),
        "question 'q2' needs two or more options",
    ),
    "an option id used twice": (
        (replace(Q2, options=(*Q2.options[:3], Option("agent", "The robot"))),),
        "question 'q2' has two options with the same id",
    ),
    "an option text used twice": (
        (replace(Q2, options=(*Q2.options[:3], Option("robot", "The agent"))),),
        "question 'q2' has two options with the same text",
    ),
    "an option id that is not a word-id": (
        (replace(Q2, options=(*Q2.options[:3], Option("The label", "The label"))),),
        "question 'q2': id 'The label' is not lower-case words joined by hyphens",
    ),
    "a question id that is not a word-id": (
        (replace(Q2, id="Q 2"),),
        "question 'Q 2': id 'Q 2' is not lower-case words joined by hyphens",
    ),
}


@pytest.mark.parametrize("case", list(_REFUSED))
def test_check_bank_refuses(case: str) -> None:
    bank, message = _REFUSED[case]
    with pytest.raises(ConfigError, match=f"^{re.escape(message)}"):
        check_bank(bank)


def test_feedback_has_the_shape_the_page_and_the_terminal_read() -> None:
    result = grade({"q1": "true", "q2": "environment", "q8": None})
    assert result.feedback[:3] == [
        {
            "id": "q1",
            "chosen": "true",
            "answer": "true",
            "answer_text": "True",
            "verdict": "correct",
            "explanation": QUESTIONS[0].explanation,
        },
        {
            "id": "q2",
            "chosen": "environment",
            "answer": "agent",
            "answer_text": "The agent",
            "verdict": "wrong",
            "explanation": QUESTIONS[1].explanation,
        },
        {
            "id": "q3",
            "chosen": None,
            "answer": "true",
            "answer_text": "True",
            "verdict": "blank",
            "explanation": QUESTIONS[2].explanation,
        },
    ]
    assert (result.score, result.correct, result.wrong, result.blank) == (0.5, 1, 1, 8)
    assert result.to_dict()["max_score"] == 10.0


@pytest.mark.parametrize(
    ("answers", "message"),
    [
        ({"q11": "true"}, "there is no quiz question 'q11'"),
        ({"q2": "robot"}, "answer to q2 must be one of the option ids environment, agent"),
        ({"q2": 1}, "answer to q2 must be one of the option ids"),
    ],
)
def test_grade_refuses_what_is_no_option(answers: dict[str, object], message: str) -> None:
    with pytest.raises(ConfigError, match=re.escape(message)) as refused:
        grade(answers)  # type: ignore[arg-type]
    assert refused.value.field == "answers"


def test_a_blind_guess_is_worth_what_the_marks_make_it() -> None:
    assert guess_value(2) == 0.25  # ½ × 1 + ½ × (−0.5)
    assert guess_value(4) == -0.125  # ¼ × 1 + ¾ × (−0.5)
    assert guess_value(3) == 0.0  # ruling out one of four options breaks even
    assert guess_value(2, right=2.0, wrong=-1.0) == 0.5


def test_true_false_keep_their_order_and_every_attempt_shows_every_option_once() -> None:
    for seed in SEEDS:
        for shown, bank in zip(served(seed), QUESTIONS, strict=True):
            assert (shown.id, shown.text, shown.answer) == (bank.id, bank.text, bank.answer)
            assert sorted(shown.options, key=lambda o: o.id) == sorted(
                bank.options, key=lambda o: o.id
            )
            if bank.true_false:
                assert shown.options == TRUE_FALSE


def test_an_attempt_number_always_shows_the_same_order() -> None:
    assert served(12345) == served(12345)
    orders = {tuple(o.id for o in served(seed)[1].options) for seed in SEEDS}
    assert len(orders) == 24  # every order of q2's four options turns up


def test_grading_by_id_does_not_depend_on_the_order_shown() -> None:
    for seed in range(20):
        right = {q.id: q.answer for q in served(seed)}
        assert grade(right).score == 10.0


def _places_of_the_right_option(q: Question) -> list[int]:
    counts = [0] * len(q.options)
    for seed in SEEDS:
        shown = next(s for s in served(seed) if s.id == q.id)
        counts[[o.id for o in shown.options].index(q.answer)] += 1
    return counts


@pytest.mark.parametrize("q", MULTIPLE_CHOICE, ids=lambda q: q.id)
def test_the_right_option_is_spread_over_the_places(q: Question) -> None:
    n, p = len(SEEDS), 1 / len(q.options)
    bound = Z * math.sqrt(n * p * (1 - p))  # ±27.6 around 50 for four options
    counts = _places_of_the_right_option(q)
    assert all(abs(count - n * p) <= bound for count in counts), counts


@pytest.mark.parametrize("place", range(4))
def test_always_answering_one_place_scores_no_more_than_blind_guessing(place: int) -> None:
    # The multiple-choice questions only: a true/false statement's place is its answer,
    # True or False, which no order can hide.
    scores = []
    for seed in SEEDS:
        answers = {q.id: q.options[place].id for q in served(seed) if not q.true_false}
        scores.append(grade(answers).score)
    blanks = (len(QUESTIONS) - len(MULTIPLE_CHOICE)) * MARK_BLANK
    blind = sum(guess_value(len(q.options)) for q in MULTIPLE_CHOICE) + blanks  # −0.375
    spread = math.sqrt(
        sum(
            (MARK_RIGHT - MARK_WRONG) ** 2 * (1 / len(q.options)) * (1 - 1 / len(q.options))
            for q in MULTIPLE_CHOICE
        )
        / len(SEEDS)
    )  # the standard deviation of a mean of 200 attempts' scores: 0.080
    assert sum(scores) / len(scores) <= blind + Z * spread


def test_an_attempt_stored_before_option_ids_reads_as_ids() -> None:
    # Such an attempt holds the position chosen, and options were then in the bank's order.
    assert stored_answer("q8", 2) == "large-reward"
    assert stored_answer("q1", 1) == "false"
    assert stored_answer("q2", "agent") == "agent"
    assert stored_answer("q3", None) is None


def test_a_question_is_sent_without_its_answer() -> None:
    # The page and the terminal read exactly these keys; the answer must never be among them.
    question = QUESTIONS[1]
    sent = question.public()
    assert sent == {
        "id": question.id,
        "text": question.text,
        "options": [{"id": option.id, "text": option.text} for option in question.options],
    }
    assert [set(option) for option in sent["options"]] == [{"id", "text"}] * len(question.options)
    assert "answer" not in sent and "explanation" not in sent
