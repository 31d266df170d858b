"""The learner table: every algorithm the lab trains, named once.

The CLI's ``--algo`` choices, the web schema's ``algo`` field, the page's algorithm picker
(served by ``GET /api/meta``), the experiments and :func:`rewardlab.train` all read this
table, so a learner is added or renamed here and nowhere else.

Every TD learner shares one update, written once in :mod:`rewardlab.engine.kernel`::

    Q(s,a) ← Q(s,a) + α [target − Q(s,a)],   target = r + γ·future

and differs only in its ``future`` (the :attr:`Learner.target` below). Monte Carlo waits
for the whole episode's return instead of bootstrapping.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from rewardlab.engine import kernel
from rewardlab.errors import ConfigError

SCHEDULE_OPTIONS = ("epsilon", "schedule", "epsilon_min", "decay_fraction", "temperature")
"""The exploration settings; every learner explores, so every learner takes them."""


@dataclass(frozen=True)
class Learner:
    """One algorithm: how it is spelled, what it learns from, and which settings it reads."""

    name: str
    """The canonical name, e.g. ``q_learning`` (``--algo q-learning`` on the CLI)."""
    label: str
    """How people write it: ``Q-learning``."""
    summary: str
    """One line on what makes it different."""
    target: str
    """Its update target, in the book's notation."""
    reference: str
    """Where the textbook introduces it."""
    future_words: str
    """How one update's future term is said for this learner (the update stepper and
    :mod:`rewardlab.agents.explain` fill it in from a trace record)."""
    kernel: int | None
    """Its code in the TD kernel, or ``None`` (Monte Carlo has its own episode loop)."""
    aliases: tuple[str, ...] = ()
    """Other spellings accepted (after lower-casing and ``-``/space → ``_``)."""
    options: tuple[str, ...] = ("episodes", "alpha", "gamma", *SCHEDULE_OPTIONS, "max_steps")
    """The :class:`~rewardlab.agents.config.TDConfig` fields it reads."""
    needs_model: bool = False
    """Whether it needs the environment's model (it cannot run on a bare ``env.step``)."""

    @property
    def cli_name(self) -> str:
        return self.name.replace("_", "-")

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "cli_name": self.cli_name,
            "label": self.label,
            "summary": self.summary,
            "target": self.target,
            "reference": self.reference,
            "future_words": self.future_words,
            "aliases": list(self.aliases),
            "options": list(self.options),
            "needs_model": self.needs_model,
        }


_TABLE = (
    Learner(
        name="q_learning",
        label="Q-learning",
        summary=(
            "Off-policy: learns the greedy policy's values while exploring, so it takes the "
            "shortest path even beside a cliff it keeps falling off (the chapter's 8.8)."
        ),
        target="r + γ·max_a' Q(s', a')",
        reference="Watkins 1989; Sutton & Barto §6.5",
        future_words="where its best Q-value is {future}",
        kernel=kernel.Q_LEARNING,
        aliases=("q", "qlearning"),
    ),
    Learner(
        name="sarsa",
        label="SARSA",
        summary=(
            "On-policy: learns the values of the ε-greedy policy it follows, exploration "
            "included, so it prefers paths where a random step does little harm."
        ),
        target="r + γ·Q(s', a'), a' the action taken next",
        reference="Rummery & Niranjan 1994; Sutton & Barto §6.4",
        future_words=(
            "where the move it takes next is {next_action} ({next_how}); that move's Q-value, "
            "{future}, is the future"
        ),
        kernel=kernel.SARSA,
    ),
    Learner(
        name="expected_sarsa",
        label="Expected SARSA",
        summary="Like SARSA, but averages over the next action instead of sampling it.",
        target="r + γ·Σ_a' π(a'|s') Q(s', a')",
        reference="van Seijen et al. 2009; Sutton & Barto §6.6",
        future_words=(
            "where its Q-values, weighted by how likely it is to take each move ({policy}), "
            "average {future}"
        ),
        kernel=kernel.EXPECTED_SARSA,
        aliases=("expected",),
    ),
    Learner(
        name="double_q",
        label="Double Q-learning",
        summary=(
            "Two tables: one picks the best next action, the other values it, which removes "
            "Q-learning's maximisation bias; a coin says which table each step updates."
        ),
        target="r + γ·Q₂(s', argmax_a' Q₁(s', a')), tables swapped by a coin flip",
        reference="van Hasselt 2010; Sutton & Barto §6.7",
        future_words=(
            "where table {table}'s best move is {next_action}, and table {other} values that "
            "move at {future}"
        ),
        kernel=kernel.DOUBLE_Q,
        aliases=("double_q_learning", "doubleq"),
    ),
    Learner(
        name="monte_carlo",
        label="Monte Carlo",
        summary=(
            "First-visit Monte Carlo control: plays a whole episode, then moves each first "
            "visit toward the return that followed it. No bootstrapping."
        ),
        target="G, the discounted return that followed the first visit",
        reference="Sutton & Barto §5.4",
        future_words=(
            "Monte Carlo waited for the end of the episode: the rewards from this first "
            "visit on, each discounted by γ per move, add up to G = {target}"
        ),
        kernel=None,
        aliases=("mc", "first_visit_mc"),
        needs_model=True,
    ),
)

LEARNERS: dict[str, Learner] = {learner.name: learner for learner in _TABLE}
"""Every learner by canonical name, in the order the lab lists them."""
ALGORITHMS: tuple[str, ...] = tuple(LEARNERS)
_SPELLINGS = {
    spelling: learner.name
    for learner in _TABLE
    for spelling in (learner.name, learner.name.replace("_", ""), *learner.aliases)
}


def learner(name: str) -> Learner:
    """The learner called ``name``: ``Q-learning``, ``q-learning`` and ``q_learning`` alike.

    Raises:
        ConfigError: no learner has that name (the message lists the choices).
    """
    key = str(name).strip().lower().replace("-", "_").replace(" ", "_")
    if key not in _SPELLINGS:
        choices = ", ".join(entry.cli_name for entry in _TABLE)
        raise ConfigError(f"unknown algorithm {name!r}; choose one of {choices}", field="algo")
    return LEARNERS[_SPELLINGS[key]]


def algorithm_name(name: str) -> str:
    """The canonical name of ``name`` (see :func:`learner`)."""
    return learner(name).name
