"""Shared paths and helpers of the freeswing Python tests."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
FIXTURES = ROOT / "fixtures"


def cli():
    """The freeswing command-line tool of this checkout (built by cargo before the tests)."""
    exe = os.environ.get("FREESWING_CLI") or str(ROOT / "target" / "release" / "freeswing")
    if not os.path.exists(exe):
        pytest.skip(f"no freeswing binary at {exe}: run `cargo build --release` first")
    return exe


def cli_json(*args):
    """Runs the command-line tool with --json and returns its document."""
    out = subprocess.run([cli(), *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)
