"""``awe-ltol``: one command for every command line of the project.

Each subcommand is one ``python -m`` entry, its arguments passed on untouched, so whatever
subcommands that entry has (today or after a change) are this command's too:

=====================  ==================================================================
``awe-ltol sizing``    ``python -m sizing`` (table, fig204, sweep, solve, sensitivity)
``awe-ltol simulate``  ``python -m simulation`` (takeoff, run, campaign, ...)
``awe-ltol study``     ``python -m studies study`` (a design study on the job backend)
``awe-ltol power``     ``python -m power`` (curve, yield, sensitivity, system)
``awe-ltol auth``      ``python -m web.auth`` (user, token: the access-control lines)
``awe-ltol serve``     ``python -m web`` / ``make run``: the app at $HOST:$PORT
=====================  ==================================================================

``--help`` works at every level (``awe-ltol --help``, ``awe-ltol simulate --help``,
``awe-ltol simulate run --help``); the usage lines name ``awe-ltol ...``. Exit status: the
entry's own (2 for bad arguments, with one line on stderr).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass

__all__ = ["COMMANDS", "main"]


@dataclass(frozen=True)
class Command:
    """One subcommand: the entry it runs and how its usage lines are renamed."""

    #: the module whose ``main(argv)`` runs it
    module: str
    #: the arguments put before the user's (a ``python -m`` entry's own subcommand)
    prefix: tuple[str, ...]
    #: the ``prog`` the entry's parsers print, and what this command prints instead
    prog: tuple[str, str]
    #: one line for ``awe-ltol --help``
    help: str
    #: the ``python -m`` command it mirrors
    mirrors: str


COMMANDS: dict[str, Command] = {
    "sizing": Command("sizing.cli", (), ("python -m sizing", "awe-ltol sizing"),
                      "take-off sizing, Eqs. 20.1-20.8: table, fig204, sweep, solve, "
                      "sensitivity", "python -m sizing"),
    "simulate": Command("simulation.__main__", (),
                        ("python -m simulation", "awe-ltol simulate"),
                        "the 6-DOF simulation: takeoff, run (a full cycle), campaign, ...",
                        "python -m simulation"),
    "study": Command("studies.cli", ("study",), ("python -m studies study", "awe-ltol study"),
                     "a design study on the job backend: sizing checked by simulation",
                     "python -m studies study"),
    "power": Command("power.cli", (), ("python -m power", "awe-ltol power"),
                     "what a design yields: curve, yield, sensitivity, system (awesIO)",
                     "python -m power"),
    "auth": Command("web.auth", (), ("python -m web.auth", "awe-ltol auth"),
                    "the access control's lines: user NAME, token NAME", "python -m web.auth"),
}


@contextmanager
def _renamed(old: str, new: str) -> Iterator[None]:
    """Parsers made meanwhile whose ``prog`` starts with ``old`` print ``new`` instead (the
    entries build their parsers inside ``main``; their subparsers take the parent's name)."""
    init = argparse.ArgumentParser.__init__

    def renaming(self, *args, **kwargs):
        init(self, *args, **kwargs)
        if self.prog == old or self.prog.startswith(old + " "):
            self.prog = new + self.prog[len(old):]

    argparse.ArgumentParser.__init__ = renaming
    try:
        yield
    finally:
        argparse.ArgumentParser.__init__ = init


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="awe-ltol",
        description="Linear take-off and landing of rigid-wing airborne wind energy aircraft: "
                    "sizing, simulation, design studies, yield and the web app. Each command "
                    "is one 'python -m' entry; 'awe-ltol COMMAND --help' shows its own.",
        epilog="The Python API of the same: docs/api.md (from awe_ltol import api).")
    parser.add_argument("--version", action="store_true", help="print the version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, command in COMMANDS.items():
        sub.add_parser(name, help=f"{command.help} (= {command.mirrors})", add_help=False)
    sub.add_parser("serve", help="serve the web app at $HOST:$PORT, default 127.0.0.1:8050 "
                   "(= python -m web, make run)", add_help=False)
    return parser


def _serve_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="awe-ltol serve",
        description="Serve the web app (the embedded job backend unless JOBS_BACKEND says "
                    "otherwise) until Ctrl-C; the same as 'python -m web' and 'make run'.")
    parser.add_argument("--host", default=None, metavar="HOST",
                        help="address to listen on (default $HOST, else 127.0.0.1)")
    parser.add_argument("--port", type=_port, default=None, metavar="PORT",
                        help="port, 1-65535 (default $PORT, else 8050)")
    return parser


def _port(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number 1-65535, got {text!r}") \
            from None
    if not 1 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"must be within 1-65535, got {text!r}")
    return value


def _serve(argv: list[str]) -> int:
    args = _serve_parser().parse_args(argv)
    if args.host is not None:
        os.environ["HOST"] = args.host
    if args.port is not None:
        os.environ["PORT"] = str(args.port)
    from web.app import main as serve

    serve()
    return 0


def _entry(command: Command) -> Callable[[list[str]], int | None]:
    return importlib.import_module(command.module).main


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("awe-ltol")
    except PackageNotFoundError:
        return "unknown (not installed)"


def main(argv: list[str] | None = None) -> int:
    """Run ``awe-ltol`` with ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = _parser()
    if not argv or argv[0] in ("-h", "--help"):
        parser.print_help(sys.stdout if argv else sys.stderr)
        return 0 if argv else 2
    if argv[0] == "--version":
        print(f"awe-ltol {_version()}")
        return 0
    name, rest = argv[0], argv[1:]
    if name == "serve":
        return _serve(rest)
    if name not in COMMANDS:
        choices = ", ".join([*COMMANDS, "serve"])
        print(f"awe-ltol: error: COMMAND={name!r} is not allowed: must be one of {choices}",
              file=sys.stderr)
        return 2
    command = COMMANDS[name]
    with _renamed(*command.prog):
        try:
            status = _entry(command)([*command.prefix, *rest])
        except SystemExit as done:  # argparse's --help and errors exit; keep their status
            status = done.code
    if isinstance(status, str):  # sys.exit("message"): the message, status 1
        print(status, file=sys.stderr)
        return 1
    return int(status or 0)
