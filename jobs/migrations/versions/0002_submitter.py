"""Who submitted each run (``jobs_runs.submitter``, indexed: the per-user queue limit counts
by it). Before migrations the store added this column itself, without the index.

Revision ID: 0002
Revises: 0001
"""

import sqlalchemy as sa
from alembic import context, op

revision = "0002"
down_revision = "0001"
branch_labels = None
depends_on = None


def upgrade() -> None:
    schema = context.config.attributes.get("schema")
    with op.batch_alter_table("jobs_runs", schema=schema) as batch:
        batch.add_column(sa.Column("submitter", sa.String(255), nullable=False,
                                   server_default=""))
    op.create_index("ix_jobs_runs_submitter", "jobs_runs", ["submitter"], schema=schema)


def downgrade() -> None:
    schema = context.config.attributes.get("schema")
    op.drop_index("ix_jobs_runs_submitter", "jobs_runs", schema=schema)
    with op.batch_alter_table("jobs_runs", schema=schema) as batch:
        batch.drop_column("submitter")
