"""Shared set-up of the Python module's tests (ctest label python; docs/python.md).

ctest sets PYTHONPATH to the build's python/ folder, NEEDLESTEER_CLI to the needlesteer program
and NEEDLESTEER_SOURCE_DIR to the repository; by hand:
    PYTHONPATH=build/release/python NEEDLESTEER_CLI=build/release/needlesteer python3 -m pytest tests/python
"""
import os
import sqlite3
import subprocess

import pytest

ROOT = os.environ.get("NEEDLESTEER_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
CLI = os.environ.get("NEEDLESTEER_CLI", os.path.join(ROOT, "build", "release", "needlesteer"))


def study_path(name):
    return os.path.join(ROOT, "studies", name)


def cli(*args, check=True):
    """Runs the needlesteer program; returns the CompletedProcess (text)."""
    r = subprocess.run([CLI, *args], capture_output=True, text=True, cwd=ROOT)
    if check and r.returncode != 0:
        raise AssertionError(f"needlesteer {' '.join(args)} exited {r.returncode}:\n{r.stderr}")
    return r


def cli_error(*args):
    """The message the CLI prints for a refused input (its stderr without 'error: '), and its exit code."""
    r = cli(*args, check=False)
    at = r.stderr.find("error: ")
    assert at >= 0 and r.returncode != 0, f"no error from needlesteer {' '.join(args)}: exit {r.returncode}"
    return r.stderr[at + len("error: "):].rstrip("\n"), r.returncode


def run_study(db, study, variants, trials, overrides):
    """`needlesteer study` into `db` (one thread: the stored trials are the same on any count)."""
    args = ["study", study, "--db", str(db), "--trials", str(trials), "--threads", "1", "--quiet"]
    for v in variants:
        args += ["--variant", v]
    for s in overrides:
        args += ["--set", s]
    cli(*args)


def stored_steps(db, variant, trial):
    """(step, tip_error) of every stored step of one trial, in order."""
    with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as con:
        return con.execute(
            "SELECT s.step, s.tip_error FROM step s JOIN trial t ON s.trial_id = t.id JOIN variant v"
            " ON t.variant_id = v.id WHERE v.name = ? AND t.trial_index = ? ORDER BY s.step", (variant, trial)).fetchall()


def stored_trial(db, variant, trial):
    with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as con:
        return con.execute(
            "SELECT t.status, t.n_steps FROM trial t JOIN variant v ON t.variant_id = v.id"
            " WHERE v.name = ? AND t.trial_index = ?", (variant, trial)).fetchone()


@pytest.fixture(scope="session")
def ns():
    import needlesteer
    return needlesteer
