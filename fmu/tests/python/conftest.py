"""Fixtures for the FMU tests: the packed FMU and the Rust reference program.

Both are taken from the environment when scripts/test-fmu.sh sets them
(PSMODEL_FMU, PSMODEL_FMU_REFERENCE); otherwise they are built with cargo, so that
`pytest fmu/tests/python` also works on its own.
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]


def _cargo_executable(package: str, binary: str, release: bool = True) -> Path:
    """Builds one binary with cargo and returns its path."""
    profile = ["--release"] if release else []
    out = subprocess.run(
        ["cargo", "build", *profile, "-p", package, "--bin", binary,
         "--message-format=json-render-diagnostics"],
        cwd=REPO, check=True, stdout=subprocess.PIPE, text=True,
    ).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") \
                and msg["target"]["name"] == binary:
            return Path(msg["executable"])
    raise RuntimeError(f"cargo did not report the {binary} executable")


@pytest.fixture(scope="session")
def fmu_path(tmp_path_factory) -> Path:
    env = os.environ.get("PSMODEL_FMU")
    if env:
        path = Path(env)
        assert path.is_file(), f"PSMODEL_FMU={env} does not exist"
        return path
    path = tmp_path_factory.mktemp("fmu") / "PollSchumann.fmu"
    subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "psmodel-fmu", "--bin", "build-fmu",
         "--", "-o", str(path)],
        cwd=REPO, check=True,
    )
    return path


@pytest.fixture(scope="session")
def fmu3_path(tmp_path_factory) -> Path:
    """The same model packed as FMI 3.0 (`build-fmu --fmi-version 3`)."""
    env = os.environ.get("PSMODEL_FMU3")
    if env:
        path = Path(env)
        assert path.is_file(), f"PSMODEL_FMU3={env} does not exist"
        return path
    path = tmp_path_factory.mktemp("fmu3") / "PollSchumann.fmu"
    subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "psmodel-fmu", "--bin", "build-fmu",
         "--", "--fmi-version", "3", "-o", str(path)],
        cwd=REPO, check=True,
    )
    return path


@pytest.fixture(scope="session")
def reference_exe() -> Path:
    env = os.environ.get("PSMODEL_FMU_REFERENCE")
    if env:
        return Path(env)
    return _cargo_executable("psmodel-fmu", "fmu-reference")


@pytest.fixture(scope="session")
def psmodel_exe() -> Path:
    """The CLI (debug build: `cargo test --workspace` has usually built it already)."""
    env = os.environ.get("PSMODEL_CLI")
    if env:
        return Path(env)
    return _cargo_executable("psmodel-cli", "psmodel", release=False)


@pytest.fixture(scope="session")
def unzipped(fmu_path, tmp_path_factory) -> Path:
    from fmpy import extract
    return Path(extract(str(fmu_path), str(tmp_path_factory.mktemp("unzipped"))))


@pytest.fixture(scope="session")
def model_description(fmu_path):
    from fmpy import read_model_description
    return read_model_description(str(fmu_path))
