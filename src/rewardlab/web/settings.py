"""What an app instance is configured with; tests build their own, the CLI reads the env."""

from __future__ import annotations

from dataclasses import dataclass, field

from rewardlab.limits import MAX_BODY_BYTES
from rewardlab.store import default_database_url


@dataclass(frozen=True, kw_only=True)
class Settings:
    """Settings of one web-lab app."""

    database_url: str = field(default_factory=default_database_url)
    """Any SQLAlchemy URL; by default ``$REWARDLAB_DATABASE_URL`` or the lab's SQLite file."""
    max_body_bytes: int = MAX_BODY_BYTES
