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
    chunks = sa.table("jobs_chunks", sa.column("run_id", sa.String),
                      sa.column("chunk_index", sa.Integer), sa.column("state", sa.String),
                      sa.column("started_at", sa.DateTime),
                      sa.column("finished_at", sa.DateTime),
                      sa.column("duration_s", sa.Float), schema=schema)
    # the chunks stored before: their last attempt, from its claim to its commit (computed
    # here, not in SQL: SQLite's date functions round to the millisecond)
    bind = op.get_bind()
    rows = bind.execute(sa.select(chunks.c.run_id, chunks.c.chunk_index, chunks.c.started_at,
                                  chunks.c.finished_at).where(
        chunks.c.state.in_(("done", "partial")), chunks.c.started_at.is_not(None),
        chunks.c.finished_at.is_not(None))).all()
    if rows:
        bind.execute(chunks.update().where(chunks.c.run_id == sa.bindparam("r"),
                                           chunks.c.chunk_index == sa.bindparam("i"))
                     .values(duration_s=sa.bindparam("d")),
                     [{"r": r, "i": i, "d": (end - start).total_seconds()}
                      for r, i, start, end in rows])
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
