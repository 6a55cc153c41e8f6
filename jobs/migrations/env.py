"""Alembic's environment for the run store: always run from :mod:`jobs.migrations`, on the
connection (and in the transaction) it hands over, never from an ``alembic.ini``."""

from alembic import context

from jobs.migrations import VERSION_TABLE

config = context.config
connection = config.attributes.get("connection")
if connection is None:
    raise RuntimeError("the run store's migrations run through `python -m jobs store upgrade` "
                       "(jobs.migrations), on a connection it opens")
context.configure(connection=connection, version_table=VERSION_TABLE,
                  version_table_schema=config.attributes.get("schema"),
                  # SQLite alters a table by copying it (ALTER TABLE there cannot drop a column)
                  render_as_batch=connection.dialect.name == "sqlite")
with context.begin_transaction():
    context.run_migrations()
