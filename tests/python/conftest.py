"""Shared fixtures of the Python tests: the repository, the `mps` command line, scratch folders."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli_path() -> pathlib.Path:
    """The `mps` binary: $MPS_CLI, else the one `cargo test` or `cargo build --release` left."""
    if "MPS_CLI" in os.environ:
        return pathlib.Path(os.environ["MPS_CLI"])
    for profile in ("debug", "release"):
        path = ROOT / "target" / profile / "mps"
        if path.exists():
            return path
    pytest.skip("no mps binary: run cargo build first or set MPS_CLI")


@pytest.fixture
def run_cli():
    """Runs the command line with arguments; returns the completed process."""

    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([str(cli_path()), *args], capture_output=True, text=True)

    return run


def case_path(name: str) -> pathlib.Path:
    return ROOT / "cases" / name
