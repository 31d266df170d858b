"""The tables of rewardlab 0.1.0, the last release before migrations.

Idempotent, since 0.1.0 made its tables without recording a revision: what is missing is
created (a new database gets everything; one from before design rules gets ``rules``).

Revision ID: 0001
Revises:
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0001"
down_revision = None
branch_labels = None
depends_on = None

NAME_LENGTH = 80  # rewardlab.limits.NAME_LENGTH as it was: a migration never changes


def upgrade() -> None:
    found = sa.inspect(op.get_bind())
    tables = set(found.get_table_names())
    if "quiz_attempts" not in tables:
        op.create_table(
            "quiz_attempts",
            sa.Column("id", sa.Integer, primary_key=True),
            sa.Column("name", sa.String(NAME_LENGTH), nullable=False),
            sa.Column("score", sa.Float, nullable=False),
            sa.Column("answers", sa.JSON, nullable=False),
            sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
        )
    if "designs" not in tables:
        op.create_table(
            "designs",
            sa.Column("id", sa.Integer, primary_key=True),
            sa.Column("name", sa.String(NAME_LENGTH), nullable=False, unique=True),
            sa.Column("text", sa.Text, nullable=False),
            sa.Column("rewards", sa.JSON, nullable=False),
            sa.Column("rules", sa.JSON, nullable=False, server_default="{}"),
            sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
        )
    elif "rules" not in {column["name"] for column in found.get_columns("designs")}:
        with op.batch_alter_table("designs") as batch:
            batch.add_column(sa.Column("rules", sa.JSON, nullable=False, server_default="{}"))
