"""Classroom: students, their mini-project submissions, who made each attempt and design.

A design now belongs to a student (``owner``; 0 is the single-learner lab's own) and its
name is unique per owner; ``shared`` puts it in every student's list.

Revision ID: 0002
Revises: 0001
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0002"
down_revision = "0001"
branch_labels = None
depends_on = None

NAME_LENGTH = 80


def upgrade() -> None:
    op.create_table(
        "students",
        sa.Column("id", sa.Integer, primary_key=True),
        sa.Column("name", sa.String(NAME_LENGTH), nullable=False),
        sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
        sa.UniqueConstraint("name", name="uq_students_name"),
    )
    op.create_table(
        "submissions",
        sa.Column("id", sa.Integer, primary_key=True),
        sa.Column("student_id", sa.Integer, nullable=False, index=True),
        sa.Column("map", sa.String(NAME_LENGTH), nullable=False),
        sa.Column("algo", sa.String(40), nullable=False),
        sa.Column("episodes", sa.Integer, nullable=False),
        sa.Column("total_return", sa.Float, nullable=False),
        sa.Column("steps", sa.Integer, nullable=False),
        sa.Column("reached_goal", sa.Boolean, nullable=False),
        sa.Column("optimal", sa.Boolean, nullable=False),
        sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
    )
    with op.batch_alter_table("quiz_attempts") as batch:
        batch.add_column(sa.Column("student_id", sa.Integer, nullable=True))
        batch.create_index("ix_quiz_attempts_student_id", ["student_id"])
    owner = sa.Column("owner", sa.Integer, nullable=False, server_default="0")
    shared = sa.Column("shared", sa.Boolean, nullable=False, server_default=sa.false())
    if op.get_bind().dialect.name == "postgresql":
        op.add_column("designs", owner)
        op.add_column("designs", shared)
        for unique in sa.inspect(op.get_bind()).get_unique_constraints("designs"):
            if unique["column_names"] == ["name"] and unique["name"]:
                op.drop_constraint(unique["name"], "designs", type_="unique")
        op.create_unique_constraint("uq_designs_owner_name", "designs", ["owner", "name"])
        return
    # SQLite cannot drop 0.1.0's unnamed unique(name): copy the table into the new shape.
    op.create_table(
        "designs_new",
        sa.Column("id", sa.Integer, primary_key=True),
        sa.Column("owner", sa.Integer, nullable=False, server_default="0"),
        sa.Column("name", sa.String(NAME_LENGTH), nullable=False),
        sa.Column("text", sa.Text, nullable=False),
        sa.Column("rewards", sa.JSON, nullable=False),
        sa.Column("rules", sa.JSON, nullable=False, server_default="{}"),
        sa.Column("shared", sa.Boolean, nullable=False, server_default=sa.false()),
        sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
        sa.UniqueConstraint("owner", "name", name="uq_designs_owner_name"),
    )
    op.execute(
        "INSERT INTO designs_new (id, owner, name, text, rewards, rules, shared, created_at) "
        "SELECT id, 0, name, text, rewards, rules, 0, created_at FROM designs"
    )
    op.drop_table("designs")
    op.rename_table("designs_new", "designs")
