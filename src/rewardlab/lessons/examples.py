"""The chapter's Python examples (8.10–8.13, Activity 3), run for real.

Each example is the chapter's own code. :func:`run_example` executes it with its output
captured and, where the chapter's printed "Expected Output" differs from what Python
really prints, says why in one line. The 1-D trainer of 8.13 draws its random moves from
a seeded generator handed to it in place of the ``random`` module, so a run is
repeatable and no global random state is touched.
"""

from __future__ import annotations

import builtins
import contextlib
import io
import random
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rewardlab.errors import ConfigError


@dataclass(frozen=True)
class Example:
    """One of the chapter's code examples."""

    id: str
    section: str
    title: str
    code: str
    chapter_output: str
    """What the chapter says the code prints."""
    note: str = ""
    """Why the real output differs from the chapter's, when it does."""
    seeded: bool = False
    """Whether the code draws random numbers (then it takes a seed)."""
    follow_up: Callable[[dict[str, Any]], str] | None = field(default=None, compare=False)
    """Something worth saying after the run, computed from the code's variables."""


@dataclass(frozen=True)
class ExampleRun:
    """What running an example really printed."""

    example: Example
    output: str
    seed: int | None
    follow_up: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {
            "id": self.example.id,
            "section": self.example.section,
            "title": self.example.title,
            "code": self.example.code,
            "output": self.output,
            "chapter_output": self.example.chapter_output,
            "note": self.example.note,
            "seed": self.seed,
            "follow_up": self.follow_up,
        }


def _compare_with_optimum(namespace: dict[str, Any]) -> str:
    """How close 8.13's trained table is to the exact Q* of the same line world."""
    from rewardlab.envs.lineworld import LineWorld
    from rewardlab.planning import value_iteration

    trained = np.asarray(namespace["q_table"], dtype=float)
    gamma = float(namespace["discount_factor"])
    optimum = value_iteration(LineWorld(), gamma=gamma).q
    gap = float(np.max(np.abs(trained - optimum)))
    moving = trained[:-1]
    greedy_right = int(np.sum(np.argmax(moving, axis=1) == 1))
    return (
        f"Exact Q* from value iteration (γ = {gamma:g}):\n{np.round(optimum, 3)}\n"
        f"Largest gap |Q − Q*| = {gap:.3f}. The greedy policy moves right in "
        f"{greedy_right} of {len(moving)} non-goal states (Q* says right in all of them). "
        + _verdict_on_gap(gap)
    )


def _verdict_on_gap(gap: float) -> str:
    if gap < 0.01:
        # A random walk from 0 to 4 takes 20 moves on average (n(n + 1) for n = 4, since a
        # left move at 0 stays put), so 100 episodes make about 2,000 updates.
        return (
            "Random moves are enough here: Q-learning is off-policy, so 100 episodes of "
            "wandering already pin down Q* to within 0.01."
        )
    return (
        "Random moves for only 100 episodes with α = 0.1 leave the table short of Q*; "
        "`rewardlab train --map line` learns it fully."
    )


EXAMPLES: dict[str, Example] = {
    e.id: e
    for e in (
        Example(
            "8.10",
            "8.10",
            "Simple grid reward logic",
            """# Simple reinforcement learning style reward system

robot_position = 0
goal_position = 4
danger_position = 2
total_reward = 0

actions = ["right", "right", "right", "right"]

for action in actions:
    if action == "right":
        robot_position += 1

    if robot_position == goal_position:
        reward = 10
        print("Robot reached the goal.")
    elif robot_position == danger_position:
        reward = -10
        print("Robot entered danger.")
    else:
        reward = -1
        print("Robot moved to position:", robot_position)

    total_reward += reward
    print("Reward:", reward)
    print("Total Reward:", total_reward)
    print("-----")
""",
            "Robot moved to position: 1 | Reward: -1\n"
            "Robot entered danger | Reward: -10\n"
            "Robot moved to position: 3 | Reward: -1\n"
            "Robot reached the goal | Reward: 10\n",
            "The chapter's summary squeezes each step onto one line; the code really prints "
            "four lines per step, with the running total (−1, −11, −12, −2) and a separator, "
            'and ends two of its lines with "." ("Robot entered danger.", "Robot reached the '
            "goal.\"), which the chapter's Expected Output leaves out.",
        ),
        Example(
            "8.11",
            "8.11",
            "Q-table structure",
            """import numpy as np

states = 5
actions = 2   # 0 = left, 1 = right

q_table = np.zeros((states, actions))

print(q_table)
""",
            "A table of zeros with 5 rows and 2 columns.\n",
            "The chapter describes the output in words; NumPy prints the 5 × 2 array itself.",
        ),
        Example(
            "8.12",
            "8.12",
            "Basic Q-learning update",
            """old_q_value = 0
learning_rate = 0.1
reward = 10
discount_factor = 0.9
best_future_q = 5

new_q_value = old_q_value + learning_rate * (
    reward + discount_factor * best_future_q - old_q_value
)

print("Updated Q-Value:", new_q_value)
""",
            "Updated Q-Value: 1.45\n",
            "0.1 has no exact binary form (14.5 does), so 0.1 × 14.5 lands one bit above "
            "1.45 and Python prints 1.4500000000000002 (round(new_q_value, 2) gives 1.45).",
        ),
        Example(
            "8.13",
            "8.13",
            "Mini Q-learning: one-dimensional robot",
            """import numpy as np
import random

states = 5
actions = 2  # 0 = left, 1 = right

q_table = np.zeros((states, actions))

learning_rate = 0.1
discount_factor = 0.9
episodes = 100

goal_state = 4

for episode in range(episodes):
    state = 0

    while state != goal_state:
        action = random.choice([0, 1])

        if action == 0:
            next_state = max(0, state - 1)
        else:
            next_state = min(goal_state, state + 1)

        if next_state == goal_state:
            reward = 10
        else:
            reward = -1

        best_future_q = np.max(q_table[next_state])

        q_table[state, action] = q_table[state, action] + learning_rate * (
            reward + discount_factor * best_future_q - q_table[state, action]
        )

        state = next_state

print("Trained Q-Table:")
print(q_table)
""",
            "(The chapter shows no output: a trained 5 × 2 table whose right column is larger.)\n",
            "The moves are random, so the table depends on the seed; here the seed is fixed "
            "so the same run prints the same table.",
            seeded=True,
            follow_up=_compare_with_optimum,
        ),
        Example(
            "activity-3",
            "8.16",
            "Activity 3: a Q-table with 6 states and 4 actions",
            """import numpy as np

states = 6
actions = 4   # 0 = up, 1 = right, 2 = down, 3 = left

q_table = np.zeros((states, actions))

print(q_table.shape)
print(q_table)
""",
            "(6, 4) and a table of zeros with 6 rows and 4 columns.\n",
        ),
    )
}


def example_ids() -> list[str]:
    return list(EXAMPLES)


def run_example(example_id: str, *, seed: int = 0) -> ExampleRun:
    """Run one example for real and capture what it prints.

    Args:
        example_id: one of :func:`example_ids`.
        seed: seed for the examples that draw random numbers.

    Raises:
        ConfigError: no example has that id.
    """
    if example_id not in EXAMPLES:
        raise ConfigError(
            f"no example {example_id!r}; the examples are {', '.join(EXAMPLES)}", field="id"
        )
    example = EXAMPLES[example_id]
    namespace: dict[str, Any] = {"__name__": "__example__", "__builtins__": _builtins(seed)}
    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        exec(compile(example.code, f"<example {example.id}>", "exec"), namespace)
    follow_up = example.follow_up(namespace) if example.follow_up else ""
    return ExampleRun(example, buffer.getvalue(), seed if example.seeded else None, follow_up)


def _builtins(seed: int) -> dict[str, Any]:
    """Builtins whose ``import random`` yields a private generator seeded with ``seed``."""
    generator = random.Random(seed)
    real_import = builtins.__import__

    def seeded_import(name: str, *args: Any, **kwargs: Any) -> Any:
        if name == "random":
            return generator
        return real_import(name, *args, **kwargs)

    namespace = dict(vars(builtins))
    namespace["__import__"] = seeded_import
    return namespace
