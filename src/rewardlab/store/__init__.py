"""Persistence for the web lab: students, quiz attempts, saved designs and submissions.

SQLite in the user's data directory by default (WAL mode, with a busy timeout); any
SQLAlchemy URL (PostgreSQL with the ``postgres`` extra) through ``REWARDLAB_DATABASE_URL``.
The schema is kept by Alembic migrations shipped in the package (:mod:`.migrate`).
"""

from rewardlab.errors import NameTakenError, StoreSchemaError
from rewardlab.store.db import (
    LAB,
    Design,
    QuizAttempt,
    Store,
    Student,
    Submission,
    default_database_url,
)

__all__ = [
    "LAB",
    "Design",
    "NameTakenError",
    "QuizAttempt",
    "Store",
    "StoreSchemaError",
    "Student",
    "Submission",
    "default_database_url",
]
