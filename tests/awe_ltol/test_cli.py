"""``awe-ltol``: every ``python -m`` entry as a subcommand, its arguments passed on, ``--help`` at
every level, the same output and exit status as the entry itself, and ``serve`` serving."""

from __future__ import annotations

import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from awe_ltol import cli

ROOT = Path(__file__).resolve().parents[2]


def _run(*args: str, timeout: float = 180) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True,
                          timeout=timeout)


def _subcommands(parser: argparse.ArgumentParser) -> set[str]:
    (action,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return set(action.choices)


def test_top_level_help_lists_every_command(capsys):
    assert cli.main(["--help"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: awe-ltol")
    for name in (*cli.COMMANDS, "serve"):
        assert f"    {name} " in out, name
    assert "python -m simulation" in out and "python -m studies study" in out


def test_no_command_is_usage_on_stderr_and_status_2(capsys):
    assert cli.main([]) == 2
    assert capsys.readouterr().err.startswith("usage: awe-ltol")


def test_an_unknown_command_is_one_line_naming_it(capsys):
    assert cli.main(["simulation"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "COMMAND='simulation'" in err and "simulate" in err


@pytest.mark.parametrize("name", ["sizing", "simulate", "power", "auth"])
def test_each_command_has_the_entry_s_subcommands(name, capsys):
    """Whatever subcommands the ``python -m`` entry has (read from its own parser, so a new one
    shows up here without a change), ``awe-ltol NAME --help`` lists them and names itself."""
    parsers = {"sizing": lambda: __import__("sizing.cli").cli._build_parser(),
               "simulate": lambda: __import__("simulation.__main__").__main__.build_parser(),
               "power": lambda: __import__("power.cli").cli._build_parser()}
    assert cli.main([name, "--help"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: awe-ltol {name} ")
    if name in parsers:
        for sub in _subcommands(parsers[name]()):
            assert sub in out, sub
            assert cli.main([name, sub, "--help"]) == 0
            assert capsys.readouterr().out.startswith(f"usage: awe-ltol {name} {sub} ")


def test_study_is_the_studies_study_command(capsys):
    assert cli.main(["study", "--help"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: awe-ltol study [-h]") and "--wingspan RANGE" in out


def test_the_parsers_are_named_as_before_afterwards(capsys):
    """The usage lines are renamed only while the command runs."""
    cli.main(["sizing", "--help"])
    capsys.readouterr()
    from sizing.cli import _build_parser

    assert _build_parser().prog == "python -m sizing"


def test_a_bad_argument_gives_the_entry_s_status_and_one_line(capsys):
    assert cli.main(["simulate", "takeoff", "--wind", "99"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--wind" in err and "[0, 20]" in err


def test_the_same_output_as_python_m(tmp_path):
    """``awe-ltol simulate takeoff ...`` is ``python -m simulation takeoff ...``."""
    args = ["takeoff", "--duration", "1", "--format", "json"]
    ours = _run("-m", "awe_ltol", "simulate", *args)
    theirs = _run("-m", "simulation", *args)
    assert ours.returncode == theirs.returncode == 0, ours.stderr + theirs.stderr
    assert json.loads(ours.stdout) == json.loads(theirs.stdout)


def test_the_power_system_command_through_awe_ltol(tmp_path):
    out = tmp_path / "system.yml"
    done = _run("-m", "awe_ltol", "power", "system", "--wingspan", "10", "-o", str(out))
    assert done.returncode == 0, done.stderr
    assert "schema: system_schema.yml" in out.read_text()


def test_serve_checks_its_port(capsys):
    with pytest.raises(SystemExit) as done:
        cli.main(["serve", "--port", "0"])
    assert done.value.code == 2 and "--port" in capsys.readouterr().err


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_serve_serves_the_app_until_ctrl_c(tmp_path):
    port = _free_port()
    # run from an empty directory (the run store there), this checkout's code on the path
    env = {**os.environ, "AWE_DATA_DIR": str(tmp_path), "JOBS_BACKEND": "embedded",
           "PYTHONPATH": str(ROOT)}
    env.pop("DATABASE_URL", None)
    proc = subprocess.Popen([sys.executable, "-m", "awe_ltol", "serve", "--port", str(port)],
                            cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        deadline, status = time.monotonic() + 90, None
        while time.monotonic() < deadline and proc.poll() is None:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=2) as r:
                    status = r.status
                    break
            except OSError:
                time.sleep(0.5)
        assert status == 200, proc.stdout.read() if proc.poll() is not None else "no answer"
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/sizing", timeout=10) as page:
            assert page.status == 200
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            raise
    assert proc.returncode == 0, proc.stdout.read()
