"""The first release's store: runs, chunks and result tables (before ``submitter``).

Revision ID: 0001
Revises:
"""

import sqlalchemy as sa
from alembic import context, op

revision = "0001"
down_revision = None
branch_labels = None
depends_on = None


def upgrade() -> None:
    schema = context.config.attributes.get("schema")
    op.create_table(
        "jobs_runs",
        sa.Column("id", sa.String(32), primary_key=True),
        sa.Column("kind", sa.String(64), nullable=False),
        sa.Column("params", sa.JSON, nullable=False),
        sa.Column("code_version", sa.String(128), nullable=False),
        sa.Column("seed", sa.BigInteger),
        sa.Column("status", sa.String(16), nullable=False),
        sa.Column("units_done", sa.Float, nullable=False),
        sa.Column("units_total", sa.BigInteger, nullable=False),
        sa.Column("unit_name", sa.String(32), nullable=False),
        sa.Column("n_chunks", sa.Integer, nullable=False),
        sa.Column("message", sa.Text, nullable=False),
        sa.Column("created_at", sa.DateTime, nullable=False),
        sa.Column("started_at", sa.DateTime),
        sa.Column("finished_at", sa.DateTime),
        sa.Column("updated_at", sa.DateTime, nullable=False),
        sa.Column("error", sa.Text),
        sa.Column("summary", sa.JSON),
        sa.Column("partial", sa.Boolean, nullable=False),
        sa.Column("cancel_requested", sa.Boolean, nullable=False),
        sa.Column("backend", sa.String(32), nullable=False),
        sa.Column("owner", sa.String(255), nullable=False),
        schema=schema,
    )
    for column in ("kind", "status", "created_at"):
        op.create_index(f"ix_jobs_runs_{column}", "jobs_runs", [column], schema=schema)
    op.create_table(
        "jobs_chunks",
        sa.Column("run_id", sa.String(32), nullable=False),
        sa.Column("chunk_index", sa.Integer, nullable=False),
        sa.Column("state", sa.String(16), nullable=False),
        sa.Column("units", sa.Float, nullable=False),
        sa.Column("summary", sa.JSON),
        sa.Column("attempts", sa.Integer, nullable=False),
        sa.Column("worker", sa.String(255), nullable=False),
        sa.Column("started_at", sa.DateTime),
        sa.Column("heartbeat_at", sa.DateTime),
        sa.Column("finished_at", sa.DateTime),
        sa.PrimaryKeyConstraint("run_id", "chunk_index"),
        schema=schema,
    )
    op.create_table(
        "jobs_tables",
        sa.Column("run_id", sa.String(32), nullable=False),
        sa.Column("chunk_index", sa.Integer, nullable=False),
        sa.Column("name", sa.String(64), nullable=False),
        sa.Column("rows", sa.BigInteger, nullable=False),
        sa.Column("data", sa.LargeBinary, nullable=False),
        sa.PrimaryKeyConstraint("run_id", "chunk_index", "name"),
        schema=schema,
    )


def downgrade() -> None:
    schema = context.config.attributes.get("schema")
    for table in ("jobs_tables", "jobs_chunks", "jobs_runs"):
        op.drop_table(table, schema=schema)
