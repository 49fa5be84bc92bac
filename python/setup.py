"""The one build step setuptools cannot do alone: compile libpsmodel with cargo.

`pip install ./python` (or `pip wheel ./python`) runs `build_py`, which here first runs
CARGO_COMMAND at the repository root and copies the C library it produces into the
package as `psmodel/libpsmodel.so`; `psmodel._capi` loads it from there by path. The
wheel is tagged for the platform (it holds a native library) but not for a Python
version or ABI: ctypes needs neither.

Environment: CARGO (the cargo executable), CARGO_TARGET_DIR (honoured),
PSMODEL_LIBRARY (a prebuilt libpsmodel to bundle instead of running cargo).
"""

import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

try:  # setuptools >= 70 ships bdist_wheel itself
    from setuptools.command.bdist_wheel import bdist_wheel
except ImportError:  # pragma: no cover - older setuptools with the wheel package
    from wheel.bdist_wheel import bdist_wheel

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent

# The cargo command that builds the C library at the repository root: the C ABI package
# capi/ (library name psmodel; crate types cdylib and staticlib only). The same command
# as scripts/test-c.sh, so the two share one build.
CARGO_COMMAND = ["build", "--release", "-p", "psmodel-capi"]

if sys.platform == "darwin":
    LIBRARY_FILE = "libpsmodel.dylib"
elif sys.platform == "win32":
    LIBRARY_FILE = "psmodel.dll"
else:
    LIBRARY_FILE = "libpsmodel.so"
# The name inside the package is fixed, whatever the platform's, so _capi finds it.
BUNDLED_NAME = "libpsmodel" + pathlib.Path(LIBRARY_FILE).suffix


def build_library() -> pathlib.Path:
    """Runs cargo (unless PSMODEL_LIBRARY names a built library) and returns the library."""
    prebuilt = os.environ.get("PSMODEL_LIBRARY")
    if prebuilt:
        return pathlib.Path(prebuilt)
    if not (REPO / "Cargo.toml").exists():
        sys.exit(
            "psmodel: the Rust sources are not beside python/ (expected %s); build from a "
            "checkout of the repository, or set PSMODEL_LIBRARY to a built %s"
            % (REPO / "Cargo.toml", LIBRARY_FILE)
        )
    cargo = os.environ.get("CARGO", "cargo")
    if shutil.which(cargo) is None:
        sys.exit("psmodel: cargo was not found (install Rust from rustup.rs, or set CARGO)")
    command = [cargo, *CARGO_COMMAND]
    print("psmodel: running " + " ".join(command), flush=True)
    subprocess.run(command, cwd=REPO, check=True)
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    if not target.is_absolute():
        target = REPO / target
    return target / "release" / LIBRARY_FILE


class BuildPyWithCargo(build_py):
    """build_py that also puts the freshly built C library into the package."""

    def run(self):
        super().run()
        library = build_library()
        if not library.is_file():
            sys.exit("psmodel: cargo finished but %s does not exist" % library)
        destination = pathlib.Path(self.build_lib) / "psmodel" / BUNDLED_NAME
        destination.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(library, destination)


class NativeDistribution(Distribution):
    """A distribution with native code (the bundled library), so the wheel is not pure."""

    def has_ext_modules(self):
        return True


class PlatformWheel(bdist_wheel):
    """Tags the wheel py3-none-<platform>: native code, but no Python ABI."""

    def get_tag(self):
        _, _, platform = super().get_tag()
        return "py3", "none", platform


setup(
    distclass=NativeDistribution,
    cmdclass={"build_py": BuildPyWithCargo, "bdist_wheel": PlatformWheel},
)
