"""One recorded update said in its learner's own terms: the update stepper's words.

A trace record (``TrainResult.trace``) holds an update's numbers; :func:`explain` adds
what a person reads: how the move was chosen (a best move, a tie, or a random one, and
whether that random one happened to be a best move anyway), where it led, what the
learner's future term is (from the learner table's ``future_words``: Q-learning's best
next Q, SARSA's next move, Expected SARSA's weighted average, Double Q's other table,
Monte Carlo's return) and the update's arithmetic. Numbers are written the page's way
(:mod:`rewardlab.envs.numbers`) and cells as ``row r, column c``.
"""

from __future__ import annotations

from typing import Any

from rewardlab.agents.learners import Learner
from rewardlab.envs.mdp import Event, TabularMDP
from rewardlab.envs.numbers import number, reward

CHOICES = ("greedy", "random", "random_best")
"""How a move was chosen, by the kernel's code (``GREEDY``, ``RANDOM``, ``RANDOM_BEST``)."""


def listed(words: list[str]) -> str:
    """``a``, ``a and b``, ``a, b and c``."""
    return words[0] if len(words) == 1 else f"{', '.join(words[:-1])} and {words[-1]}"


def setting(value: float) -> str:
    """A hyper-parameter as a person writes it: ``0.1``, not ``0.1000000001``."""
    return f"{value:.6g}"


def _term(value: float) -> str:
    """A number inside the arithmetic, in brackets when negative: ``(−0.96)``."""
    text = number(value)
    return f"({text})" if text.startswith("−") else text


def _exploring(record: dict[str, Any], softmax: bool, temperature: float) -> str:
    if softmax:
        return f"softmax, τ = {setting(temperature)}"
    return f"exploring: ε = {setting(record['epsilon'])}"


def move_words(
    record: dict[str, Any], names: tuple[str, ...], *, softmax: bool, temperature: float
) -> str:
    """How the robot chose its move: ``took its best-known move, down (Q = −0.43)``."""
    name, best = names[record["action"]], record["best"]
    value = number(record["best_value"])
    choice = record["choice"]
    if choice == "random_best":
        which = "its best move" if len(best) == 1 else "one of its best moves"
        return (
            f"made a random move ({_exploring(record, softmax, temperature)}): {name}, "
            f"which happened to be {which} anyway"
        )
    if choice == "random":
        return (
            f"made a random move ({_exploring(record, softmax, temperature)}): {name}, "
            f"not its best-known {listed([names[a] for a in best])} at {value}"
        )
    if len(best) > 1:
        return (
            f"had a tie: {listed([names[a] for a in best])} were all its best at {value}, "
            f"so it picked one of them at random: {name}"
        )
    return f"took its best-known move, {name} (Q = {value})"


def _landing(record: dict[str, Any], mdp: TabularMDP, names: tuple[str, ...]) -> str:
    """What the move did and where the robot is now: ``It moved right (−1) to row 1, …``."""
    where = mdp.place(record["next_state"])
    paid = reward(record["reward"])
    slipped = "slipped and " if record.get("slipped") else ""
    if not record["event"]:
        return f"It got {paid} and landed in {where}"
    event = Event[record["event"].upper()]
    if event is Event.WALL:
        return f"It {slipped}hit the wall ({paid}) and stayed in {where}"
    if event is Event.DANGER and record["next_state"] == mdp.start_state:
        return f"It {slipped}entered danger ({paid}) and was sent back to the start, {where}"
    if event is Event.MOVE:
        went = record.get("went") or ""
        return f"It {slipped}moved{' ' + went if went else ''} ({paid}) to {where}"
    return f"It {slipped}{event.message} ({paid}) in {where}"


def future_words(
    record: dict[str, Any],
    learner: Learner,
    names: tuple[str, ...],
    *,
    softmax: bool = False,
    temperature: float = 1.0,
) -> str:
    """The learner's future term for this update, from the learner table's template."""
    if learner.kernel is None:
        return learner.future_words.format(target=number(record["target"]))
    if record["terminated"]:
        return "which ends the episode, so there is no future term"
    epsilon = record["epsilon"]
    policy = (
        f"softmax, τ = {setting(temperature)}"
        if softmax
        else f"ε = {setting(epsilon)}: {setting(1 - epsilon)} × best "
        f"{_term(record['next_best'])} + {setting(epsilon)} × mean {_term(record['next_mean'])}"
        if record.get("next_best") is not None
        else f"ε = {setting(epsilon)}"
    )
    valued = record.get("next_action")
    tables = ("A", "B")
    table = record.get("table") or "A"
    return learner.future_words.format(
        future=number(record["future"]),
        next_action=names[valued] if valued is not None else "",
        next_how=_next_how(record),
        policy=policy,
        table=table,
        other=tables[1 - tables.index(table)],
    )


def _next_how(record: dict[str, Any]) -> str:
    return {
        "greedy": "its best-known move",
        "random": "a random move",
        "random_best": "a random move that happened to be a best one",
    }.get(record.get("next_choice") or "greedy", "its best-known move")


def formula(record: dict[str, Any], learner: Learner) -> str:
    """The update's arithmetic: ``Q(s,a) ← 0.00 + 0.1 × (−1 + 0.9 × 0.00 − 0.00) = −0.10``."""
    old, alpha = record["old_q"], setting(record["alpha"])
    if learner.kernel is None:
        inside = f"{number(record['target'])} − {_term(old)}"
    elif record["terminated"]:
        inside = f"{reward(record['reward']).lstrip('+')} − {_term(old)}"
    else:
        inside = (
            f"{reward(record['reward']).lstrip('+')} + {setting(record['gamma'])} × "
            f"{_term(record['future'])} − {_term(old)}"
        )
    return f"Q(s,a) ← {number(old)} + {alpha} × ({inside}) = {number(record['new_q'])}"


def explain(
    record: dict[str, Any], learner: Learner, mdp: TabularMDP, *, softmax: bool, temperature: float
) -> dict[str, str]:
    """The record's sentences: ``move`` (how it chose), ``result`` (where it led and the
    learner's future term) and ``formula`` (the arithmetic)."""
    names = mdp.action_names
    chose = move_words(record, names, softmax=softmax, temperature=temperature)
    future = future_words(record, learner, names, softmax=softmax, temperature=temperature)
    joint = ". " if learner.kernel is None else ", "
    result = f"{_landing(record, mdp, names)}{joint}{future}."
    return {
        "move": f"In {mdp.place(record['state'])} the robot {chose}.",
        "result": result,
        "formula": formula(record, learner),
    }
