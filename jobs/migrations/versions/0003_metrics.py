"""What the metrics read from the store: each chunk's duration (``jobs_chunks.duration_s``,
filled in for the chunks already stored) and shared counters (``jobs_counters``: the refused
submissions, counted by every web process alike).

Revision ID: 0003
Revises: 0002
"""

import sqlalchemy as sa
from alembic import context, op

revision = "0003"
down_revision = "0002"
branch_labels = None
depends_on = None


def upgrade() -> None:
    schema = context.config.attributes.get("schema")
    with op.batch_alter_table("jobs_chunks", schema=schema) as batch:
        batch.add_column(sa.Column("duration_s", sa.Float))
    chunks = sa.table("jobs_chunks", sa.column("state", sa.String),
                      sa.column("started_at", sa.DateTime),
                      sa.column("finished_at", sa.DateTime),
                      sa.column("duration_s", sa.Float), schema=schema)
    if op.get_bind().dialect.name == "sqlite":  # datetimes are text there
        seconds = (sa.func.julianday(chunks.c.finished_at)
                   - sa.func.julianday(chunks.c.started_at)) * 86400.0
    else:
        seconds = sa.extract("epoch", chunks.c.finished_at - chunks.c.started_at)
    # the chunks stored before: their last attempt, from its claim to its commit
    op.execute(chunks.update().where(chunks.c.state.in_(("done", "partial")),
                                     chunks.c.started_at.is_not(None),
                                     chunks.c.finished_at.is_not(None))
               .values(duration_s=seconds))
    op.create_table(
        "jobs_counters",
        sa.Column("name", sa.String(64), nullable=False),
        sa.Column("labels", sa.String(255), nullable=False),
        sa.Column("value", sa.BigInteger, nullable=False),
        sa.PrimaryKeyConstraint("name", "labels"),
        schema=schema,
    )


def downgrade() -> None:
    schema = context.config.attributes.get("schema")
    op.drop_table("jobs_counters", schema=schema)
    with op.batch_alter_table("jobs_chunks", schema=schema) as batch:
        batch.drop_column("duration_s")
