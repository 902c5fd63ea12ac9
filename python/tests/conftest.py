"""Shared fixtures: the CLI built beside the package, the source tree, a CLI runner."""
import json
import os
import subprocess
from pathlib import Path

import pytest

SOURCE = Path(os.environ.get("BIPED_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CLI = os.environ.get("BIPED_CLI", str(SOURCE / "build/release/apps/biped/biped"))


def cli(*args, check=True):
    """Runs `biped ARGS...`; returns the CompletedProcess (text)."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"biped {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
    return p


def cli_json(*args):
    return json.loads(cli(*args).stdout)


@pytest.fixture
def source():
    return SOURCE


@pytest.fixture(scope="session")
def paper_run(tmp_path_factory):
    """`biped run scenarios/paper.yaml --json` and biped.run of the same file."""
    import biped
    out = tmp_path_factory.mktemp("paper")
    summary = cli_json("run", SOURCE / "scenarios/paper.yaml", "--out", out, "--json", "--no-plots")
    return summary, biped.run(SOURCE / "scenarios/paper.yaml")
