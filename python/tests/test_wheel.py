"""The wheel: built from python/ with cargo, installed in a clean venv, imported from
another directory, it carries libpsmodel.so and computes what this process computes."""

from __future__ import annotations

import json
import os
import pathlib
import subprocess
import sys
import venv
import zipfile

import numpy as np

import psmodel

PACKAGE = pathlib.Path(__file__).resolve().parents[1]


def test_installed_package_is_the_one_tested():
    # scripts/test-python.sh runs pytest outside python/: the installed wheel is used.
    if os.environ.get("PSMODEL_TEST_ALL"):
        assert "site-packages" in psmodel.__file__, psmodel.__file__
    assert psmodel._capi.library_path().is_file()


def test_wheel_builds_installs_and_imports_in_a_clean_venv(tmp_path):
    dist = tmp_path / "dist"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-q",
            "-w",
            str(dist),
            str(PACKAGE),
        ],
        check=True,
    )
    (wheel,) = dist.glob("psmodel-*.whl")
    # Native code but no Python ABI: py3-none-<platform>.
    assert wheel.name.startswith("psmodel-0.3.0-py3-none-") and "any" not in wheel.name
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
    assert {"psmodel/libpsmodel.so", "psmodel/py.typed", "psmodel/evaluate.py"} <= names

    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True, clear=True)
    python = env_dir / "bin" / "python"
    # The wheel and its two dependencies (numpy, pandas) from the package index/cache.
    subprocess.run([str(python), "-m", "pip", "install", "-q", str(wheel)], check=True)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    code = (
        "import json, psmodel\n"
        "r = psmodel.evaluate('A320', 65000.0, mach=0.78, flight_level=350.0)\n"
        "print(json.dumps({'file': psmodel.__file__, 'lib': str(psmodel._capi.library_path()),"
        " 'ff': r.fuel_flow_kg_s[0].hex(), 'version': psmodel.library_version}))\n"
    )
    clean_env = {k: v for k, v in os.environ.items() if not k.startswith(("PSMODEL", "PYTHON"))}
    out = subprocess.run(
        [str(python), "-c", code],
        cwd=elsewhere,
        env=clean_env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    got = json.loads(out)
    assert got["file"].startswith(str(env_dir)) and got["lib"].startswith(str(env_dir))
    here = psmodel.evaluate("A320", 65000.0, mach=0.78, flight_level=350.0)
    assert got["ff"] == float(here.fuel_flow_kg_s[0]).hex()
    assert got["version"] == psmodel.library_version
    assert np.isfinite(float.fromhex(got["ff"]))
