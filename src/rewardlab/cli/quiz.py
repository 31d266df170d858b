"""`quiz`: the chapter's final assessment (8.17) in the terminal.

The questions and the scoring (+1 right, −0.5 wrong, 0 blank) are the package's one quiz
bank, :mod:`rewardlab.lessons.quiz`, the same the web lab uses. Answers are typed as
option numbers followed by Enter; an empty line or ``s`` leaves a question blank.
"""

from __future__ import annotations

import sys
from typing import Annotated, Any

import typer

from rewardlab.cli._common import JsonFlag, print_json
from rewardlab.errors import ConfigError

SKIP = ("", "s", "skip")


def parse_answer(text: str, n_options: int) -> int | None:
    """One typed answer as an option index (0-based), ``None`` for a blank.

    Raises:
        ConfigError: the text is neither a skip nor an option number 1…n_options.
    """
    answer = text.strip().lower()
    if answer in SKIP:
        return None
    if answer.isdigit() and 1 <= int(answer) <= n_options:
        return int(answer) - 1
    raise ConfigError(
        f"{text.strip()!r} is not an option: type a number 1 to {n_options}, "
        "or press Enter (or s) to leave it blank",
        field="answers",
    )


def parse_answer_list(text: str) -> dict[str, int | None]:
    """``--answers "1,2,,s,1,1,2,3,1,"``: exactly one entry per question, in order.

    A blank is an empty entry (or ``s``), so a short list is never read as "the rest blank".

    Raises:
        ConfigError: a number of entries other than the number of questions, or an entry
            that is not an option of its question.
    """
    from rewardlab.lessons.quiz import QUESTIONS

    entries = text.split(",")
    if len(entries) != len(QUESTIONS):
        blanks = ",".join(["1", "2", "", "1"] + [""] * (len(QUESTIONS) - 4))
        raise ConfigError(
            f"--answers has {len(entries)} entr{'y' if len(entries) == 1 else 'ies'} but the "
            f"quiz has {len(QUESTIONS)} questions; give one per question, leaving blanks "
            f'empty, e.g. "{blanks}"',
            field="answers",
        )
    answers: dict[str, int | None] = {}
    for question, entry in zip(QUESTIONS, entries, strict=True):
        try:
            answers[question.id] = parse_answer(entry, len(question.options))
        except ConfigError:
            # parse_answer's own message is for typed answers ("press Enter"); say what an
            # entry of --answers may be instead.
            raise ConfigError(
                f"--answers, question {question.id}: {entry.strip()!r} is not an option: "
                f"type a number 1 to {len(question.options)}, or leave the entry empty "
                "(or s) for a blank",
                field="answers",
            ) from None
    return answers


def _ask_all(screen: Any) -> dict[str, int | None]:
    """Ask every question on ``screen``, reading typed lines from stdin."""
    from rewardlab.lessons.quiz import QUESTIONS

    answers: dict[str, int | None] = {}
    for number, question in enumerate(QUESTIONS, start=1):
        screen.print(f"\n[bold]Question {number} of {len(QUESTIONS)}[/]  {question.text}")
        for option_number, option in enumerate(question.options, start=1):
            screen.print(f"  {option_number}) {option}")
        while True:
            screen.print(f"Your answer (1-{len(question.options)}, Enter or s to skip): ", end="")
            line = sys.stdin.readline()
            if not line:
                screen.print("\n[italic]No more input: the remaining questions are left blank.[/]")
                return answers
            try:
                answers[question.id] = parse_answer(line, len(question.options))
                break
            except ConfigError as error:
                screen.print(f"[red]{error}[/]")
    return answers


def _show_grade(screen: Any, grade: Any) -> None:
    from rich.table import Table

    from rewardlab.lessons.quiz import QUESTIONS

    table = Table(title="Feedback", show_lines=True)
    for column in ("#", "your answer", "verdict", "right answer and why"):
        table.add_column(column)
    styles = {"correct": "green", "wrong": "red", "blank": "yellow"}
    for number, (question, item) in enumerate(zip(QUESTIONS, grade.feedback, strict=True), 1):
        chosen = "—" if item["chosen"] is None else question.options[item["chosen"]]
        verdict = item["verdict"]
        table.add_row(
            str(number),
            chosen,
            f"[{styles[verdict]}]{verdict}[/]",
            f"{item['answer_text']}: {item['explanation']}",
        )
    screen.print(table)
    screen.print(
        f"Your Score: [bold]{grade.score:g}[/] out of {grade.max_score:g}  "
        f"({grade.correct} right × +1, {grade.wrong} wrong × −0.5, {grade.blank} blank × 0)"
    )


def quiz(
    answers: Annotated[
        str | None,
        typer.Option(
            "--answers",
            help="Grade without asking: one option number per question, in order, "
            'blanks left empty (or s), e.g. "1,2,,1,,,,,,".',
        ),
    ] = None,
    as_json: JsonFlag = False,
) -> None:
    """Take the chapter's quiz: +1 for a right answer, −0.5 for a wrong one, 0 for a blank."""
    from rich.console import Console

    from rewardlab.lessons.quiz import grade

    # With --json the questions go to stderr, so stdout holds only the graded attempt.
    screen = Console(file=sys.stderr if as_json else sys.stdout, highlight=False)
    if answers is None:
        screen.print(
            "[bold]Chapter 8 quiz[/]: each correct answer gives +1 mark, "
            "each wrong answer −0.5, a blank 0."
        )
        chosen = _ask_all(screen)
    else:
        chosen = parse_answer_list(answers)
    result = grade(chosen)
    if as_json:
        print_json(result.to_dict())
        return
    _show_grade(screen, result)
