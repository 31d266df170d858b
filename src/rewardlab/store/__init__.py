"""Persistence for the web lab: quiz attempts and saved grid designs.

SQLite in the user's data directory by default; any SQLAlchemy URL (PostgreSQL with the
``postgres`` extra) through ``REWARDLAB_DATABASE_URL``.
"""

from rewardlab.errors import StoreSchemaError
from rewardlab.store.db import Design, QuizAttempt, Store, default_database_url

__all__ = ["Design", "QuizAttempt", "Store", "StoreSchemaError", "default_database_url"]
