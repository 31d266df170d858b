"""Submissions say how the robot's greedy walk ended: the goal, a small goal, danger, or
the time limit (the lab's one vocabulary of outcomes); ``reached_goal`` stays, for the goal.

Rows from before keep a null ending, read as the goal where ``reached_goal`` is set.

Revision ID: 0003
Revises: 0002
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0003"
down_revision = "0002"
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table("submissions") as batch:
        batch.add_column(sa.Column("ending", sa.String(16), nullable=True))


def downgrade() -> None:
    with op.batch_alter_table("submissions") as batch:
        batch.drop_column("ending")
