"""Command line of the job layer: ``python -m jobs store ...``, the run store's upkeep.

::

    python -m jobs store upgrade [--revision REV]   migrate the store to this release (or REV)
    python -m jobs store current                    the store's revision, and this release's
    python -m jobs store history                    every revision, oldest first
    python -m jobs store backup FILE                a portable dump (JSON lines; FILE.gz: gzip)
    python -m jobs store restore FILE               add a dump's runs the store does not have

The store is the app's (``DATABASE_URL``, else ``AWE_DATA_DIR``'s SQLite file; ``AWE_DB_SCHEMA``)
unless ``--url`` / ``--schema`` name another. Bad input (a usage error, a file that is not a dump)
prints one line and exits 2; a store that cannot be reached prints one line and exits 1.
"""

from __future__ import annotations

import argparse
import sys
from typing import NoReturn

__all__ = ["main"]

PROG = "python -m jobs"


class UsageError(Exception):
    """A command-line argument the parser rejected."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, no usage dump, exit 2
        raise UsageError(message)


def _parser() -> _Parser:
    parser = _Parser(prog=PROG, description="The job layer's command line.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    store = sub.add_parser("store", help="the run store: migrations, backup and restore")
    store.add_argument("--url", help="the store's SQLAlchemy URL (default DATABASE_URL, else "
                       "runs.sqlite under AWE_DATA_DIR)")
    store.add_argument("--schema", help="its PostgreSQL schema (default AWE_DB_SCHEMA)")
    actions = store.add_subparsers(dest="action", required=True, parser_class=_Parser)
    up = actions.add_parser("upgrade", help="migrate the store to this release's revision")
    up.add_argument("--revision", default="head", help="a revision of `history` (default head)")
    actions.add_parser("current", help="the store's revision and this release's")
    actions.add_parser("history", help="the revisions, oldest first")
    backup = actions.add_parser("backup", help="dump every run, chunk and result to FILE")
    backup.add_argument("file", metavar="FILE")
    restore = actions.add_parser("restore", help="add the runs of a dump the store does not "
                                 "have (those it has are kept as stored)")
    restore.add_argument("file", metavar="FILE")
    return parser


def location(store) -> str:
    from .migrations import location

    return location(store)


def _open(args, migrate: str | None):
    from .store import Store

    return Store(args.url, args.schema, migrate=migrate)


def _history(args) -> int:
    from .migrations import head, revisions

    top = head()
    for revision, doc in revisions():
        print(f"{revision}  {doc}" + ("  (head)" if revision == top else ""))
    return 0


def _current(args) -> int:
    from .migrations import _is_stamped, current, head

    store = _open(args, "none")
    try:
        with store.engine.connect() as conn:
            revision, stamped = current(conn, store.schema), _is_stamped(conn, store.schema)
    finally:
        store.dispose()
    top = head()
    if revision is None:
        state = "none (an empty store: upgrade creates it)"
    elif revision == top and stamped:
        state = f"{revision} (head)"
    else:
        state = f"{revision} ({'' if stamped else 'from before migrations; '}this release is " \
                f"at {top}: run `{PROG} store upgrade`)"
    print(f"{location(store)}: {state}")
    return 0


def _upgrade(args) -> int:
    from .migrations import revisions, upgrade

    known = [r for r, _ in revisions()]
    if args.revision not in ("head", *known):
        raise UsageError(f"--revision={args.revision!r} is not allowed: head or one of "
                         + ", ".join(known))
    store = _open(args, "none")
    try:
        before, after = upgrade(store, args.revision)
    finally:
        store.dispose()
    past = f", past {args.revision} (upgrade never goes back)" if args.revision not in (
        "head", after) else ""
    print(f"{location(store)}: " + (f"at {after}{past}, nothing to do" if before == after else
                                  f"upgraded from {before or 'an empty store'} to {after}"))
    return 0


def _backup(args) -> int:
    from pathlib import Path

    from .dump import backup

    if not Path(args.file).resolve().parent.is_dir():
        raise UsageError(f"FILE={args.file!r} is not allowed: its folder does not exist")
    store = _open(args, "none")
    try:
        counts = backup(store, args.file)
    finally:
        store.dispose()
    print(f"{args.file}: {counts['runs']} runs, {counts['chunks']} chunks, {counts['tables']} "
          f"result tables of {location(store)}")
    return 0


def _restore(args) -> int:
    from .dump import restore

    store = _open(args, None)
    try:
        out = restore(store, args.file)
    finally:
        store.dispose()
    kept = (f"; {out['kept']} runs the store already had were kept as stored (their rows in "
            "the dump skipped)") if out["kept"] else ""
    print(f"{location(store)}: restored {out['runs']} runs, {out['chunks']} chunks, "
          f"{out['tables']} result tables from {args.file}{kept}")
    return 0


ACTIONS = {"upgrade": _upgrade, "current": _current, "history": _history, "backup": _backup,
           "restore": _restore}


def main(argv: list[str] | None = None) -> int:
    from sqlalchemy.exc import ArgumentError, SQLAlchemyError

    from .dump import DumpError
    from .migrations import StoreSchemaError

    try:
        args = _parser().parse_args(argv)
        return ACTIONS[args.action](args)
    except UsageError as err:
        print(f"{PROG}: {err}", file=sys.stderr)
        return 2
    except DumpError as err:
        print(f"{PROG} store {args.action}: {args.file}: {err}", file=sys.stderr)
        return 2
    except ArgumentError as err:
        print(f"{PROG} store: --url is not allowed: {err}", file=sys.stderr)
        return 2
    except StoreSchemaError as err:
        print(f"{PROG} store {args.action}: {err}", file=sys.stderr)
        return 1
    except (SQLAlchemyError, OSError) as err:
        text = str(getattr(err, "orig", None) or err).strip().splitlines()[0]
        print(f"{PROG} store {args.action}: {type(err).__name__}: {text}", file=sys.stderr)
        return 1
