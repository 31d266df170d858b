"""Every limit and default the lab enforces, declared once (docs/architecture.md, "Limits").

The library's checks, the CLI, the web schemas and the page (through ``GET /api/meta``)
all read these names; nothing restates a number that lives here.
"""

from __future__ import annotations

LIBRARY_MAX_SIDE = 2000
"""Largest grid side the library and the CLI accept (a million-cell maze still trains)."""
WEB_MIN_SIDE = 2
WEB_MAX_SIDE = 32
"""Grid sides a web request may design or train on."""
MAX_EPISODES = 5_000
"""Episodes one training request may run."""
MAX_ENV_STEPS = 500_000
"""Episodes × step cap one training request may run."""
MAX_TRACE = 200
"""Single updates a training request may record for stepping through."""
DEFAULT_TRACE = 50
"""Single updates a web training run records unless asked for another number."""
MAX_MAP_TEXT = 4_096
"""Characters of map text: a 32 × 32 map with spaces between cells fits comfortably."""
MAX_BODY_BYTES = 64 * 1024
"""Largest JSON request body."""
NAME_LENGTH = 80
"""Characters of a learner's or a design's name."""
MAX_ANSWERS = 50
"""Entries of one quiz attempt's answers (the quiz has ten questions)."""
MAX_RECORD_ID = 2**31 - 1
"""Largest id of a stored record: every database's integer column holds it (PostgreSQL's is
32-bit)."""
MAX_SEED = 2**32 - 1
REWARD_BOUND = 1_000.0
"""A reward table entry a web request may set lies in [−REWARD_BOUND, REWARD_BOUND]."""
MAX_TEMPERATURE = 100.0
"""Largest softmax temperature τ a web request may set."""
MAX_STEPS_WEB = 1_000
"""Largest time limit, in moves, a web request may set."""
FULL_RUN_MAX_STEPS = MAX_ENV_STEPS // MAX_EPISODES
"""Largest time limit, in moves, at which a training request may run MAX_EPISODES episodes."""
LONG_EPISODES_MAX_RUN = MAX_ENV_STEPS // MAX_STEPS_WEB
"""Episodes a training request may run when its time limit is above FULL_RUN_MAX_STEPS: with
either rule, no request runs more than MAX_ENV_STEPS environment steps, and unlike a
product of two fields, JSON Schema can state it (``anyOf``)."""
SLIP_BELOW = 1.0
"""Slip must be below this: at 1 a move would never go its way."""

DEFAULT_MAX_STEPS = 100
"""The step cap of an episode when neither the learner nor the environment sets one."""


def step_cap(requested: int | None = None, environment: int | None = None) -> int:
    """Steps allowed per episode: the one asked for, else the environment's, else 100.

    Training, evaluation, the greedy path, play and the benchmarks all cap episodes here.
    """
    return requested or environment or DEFAULT_MAX_STEPS
