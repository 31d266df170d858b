"""One hyper-parameter config shared by every tabular learner, checked on creation."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from rewardlab.checks import finite, unit_interval, whole
from rewardlab.errors import ConfigError

SCHEDULES = ("constant", "linear", "exponential", "random", "softmax")
"""Exploration schedules (:mod:`rewardlab.agents.exploration`)."""


@dataclass(frozen=True, kw_only=True)
class TDConfig:
    """Hyper-parameters shared by the tabular learners."""

    episodes: int = 500
    """Training episodes (chapter 8.15: too few and the agent may not learn enough)."""
    alpha: float = 0.1
    """Learning rate α in (0, 1]: how far each update moves Q(s, a) toward its target."""
    gamma: float = 0.9
    """Discount factor γ in [0, 1]: how much future rewards count."""
    epsilon: float = 0.1
    """Exploration rate ε in [0, 1]: the chance of trying a random action (8.6)."""
    schedule: str = "constant"
    """How ε changes over training: constant, linear, exponential, random or softmax."""
    epsilon_min: float = 0.01
    """The floor that the linear and exponential schedules decay to."""
    decay_fraction: float = 0.8
    """Share of the episodes over which a decaying ε reaches its floor."""
    temperature: float = 1.0
    """Softmax temperature τ > 0: high τ explores, low τ exploits."""
    max_steps: int | None = None
    """Step cap per episode; ``None`` takes the environment's time limit (or 100)."""
    q_init: float = 0.0
    """Initial value of every Q-table entry."""

    def __post_init__(self) -> None:
        whole(self.episodes, "episodes", 1)
        finite(self.alpha, "alpha")
        if not 0.0 < self.alpha <= 1.0:
            raise ConfigError(f"alpha must be in (0, 1], got {self.alpha!r}", field="alpha")
        for name in ("gamma", "epsilon", "epsilon_min"):
            unit_interval(getattr(self, name), name)
        if self.epsilon_min > self.epsilon and self.schedule in ("linear", "exponential"):
            raise ConfigError(
                f"epsilon_min ({self.epsilon_min}) is above epsilon ({self.epsilon}), but a "
                f"{self.schedule} schedule falls from epsilon down to epsilon_min: lower "
                "epsilon_min or raise epsilon",
                field="epsilon_min",
            )
        if self.schedule not in SCHEDULES:
            raise ConfigError(
                f"unknown schedule {self.schedule!r}; choose one of {', '.join(SCHEDULES)}",
                field="schedule",
            )
        if not 0.0 < finite(self.decay_fraction, "decay_fraction") <= 1.0:
            raise ConfigError(
                f"decay_fraction must be in (0, 1], got {self.decay_fraction!r}",
                field="decay_fraction",
            )
        if finite(self.temperature, "temperature") <= 0.0:
            raise ConfigError(
                f"temperature must be > 0, got {self.temperature!r}", field="temperature"
            )
        if self.max_steps is not None:
            whole(self.max_steps, "max_steps", 1)
        finite(self.q_init, "q_init")

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)
