"""Shared fixtures: the repository, the `psmodel` CLI, and a direct handle on the C ABI."""

from __future__ import annotations

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(os.environ.get("PSMODEL_REPO", pathlib.Path(__file__).resolve().parents[2]))
SAMPLE_FLIGHT = REPO / "data" / "sample_flight.csv"


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    return REPO


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `psmodel` executable: $PSMODEL_CLI, else built with cargo (release)."""
    path = os.environ.get("PSMODEL_CLI")
    if path:
        return pathlib.Path(path)
    subprocess.run(["cargo", "build", "--release", "-p", "psmodel-cli"], cwd=REPO, check=True)
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "psmodel"
