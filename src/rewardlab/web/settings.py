"""What an app instance is configured with; tests build their own, the CLI reads the env."""

from __future__ import annotations

from dataclasses import dataclass, field

from rewardlab import limits
from rewardlab.limits import MAX_BODY_BYTES
from rewardlab.store import default_database_url
from rewardlab.web.security import host_names


@dataclass(frozen=True, kw_only=True)
class Settings:
    """Settings of one web-lab app."""

    database_url: str = field(default_factory=default_database_url)
    """Any SQLAlchemy URL; by default ``$REWARDLAB_DATABASE_URL`` or the lab's SQLite file."""
    max_body_bytes: int = MAX_BODY_BYTES
    train_workers: int = limits.TRAIN_WORKERS
    """Training threads; 0 means one per CPU core."""
    train_queue: int = limits.TRAIN_QUEUE
    train_deadline: float = limits.TRAIN_DEADLINE_SECONDS
    train_rate_per_minute: float = limits.TRAIN_RATE_PER_MINUTE
    train_burst: int = limits.TRAIN_BURST
    allowed_hosts: tuple[str, ...] = field(default_factory=lambda: host_names(test_client=True))
    """Host names the lab answers (``*``: any); the CLI adds its bind address and ``--name``."""
    classroom: bool = False
    """Classroom mode: students join with a name and see only their own work; a teacher's
    view behind ``teacher_token``. Off, the lab serves one learner as it always has."""
    teacher_token: str | None = None
    """The secret in the teacher's address; without one the teacher's view is closed."""
    session_secret: str | None = None
    """Signs the students' cookies; by default ``$REWARDLAB_SESSION_SECRET`` or a secret made
    once and kept in the lab's data directory (so every worker agrees)."""
    class_map: str = "classroom"
    """The built-in map of the mini project ("Robot Path Learner")."""
