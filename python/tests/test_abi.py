"""The ctypes declarations match include/psmodel.h: every size and field offset, as a C
compiler sees them, and the loaded library's version is the header's."""

from __future__ import annotations

import ctypes
import importlib
import re
import shutil
import subprocess

import pytest

import psmodel
from psmodel import _capi


def test_header_and_library_versions_agree(repo):
    header = (repo / "include" / "psmodel.h").read_text()
    number = re.search(r"#define PSM_VERSION_STRING \"([^\"]+)\"", header).group(1)
    assert psmodel.library_version == number
    assert _capi.lib.psm_version_number() == sum(
        int(x) * f for x, f in zip(number.split("."), (10000, 100, 1))
    )


def test_every_structure_matches_the_header_layout(repo, tmp_path):
    cc = shutil.which("cc")
    if cc is None:
        pytest.fail("a C compiler (cc) is needed to check the ABI layout")
    lines = [
        "#include <stdio.h>",
        "#include <stddef.h>",
        '#include "psmodel.h"',
        "int main(void) {",
    ]
    expected = []
    for struct in _capi.STRUCTURES:
        name = struct.__name__
        lines.append(f'  printf("%zu\\n", sizeof({name}));')
        expected.append(ctypes.sizeof(struct))
        for field, _ in struct._fields_:
            lines.append(f'  printf("%zu\\n", offsetof({name}, {field}));')
            expected.append(getattr(struct, field).offset)
    lines.append("  return 0;\n}")
    source = tmp_path / "layout.c"
    source.write_text("\n".join(lines))
    exe = tmp_path / "layout"
    subprocess.run(
        [cc, "-std=c99", "-Wall", "-Werror", f"-I{repo / 'include'}", str(source), "-o", str(exe)],
        check=True,
    )
    measured = [
        int(x)
        for x in subprocess.run(
            [str(exe)], capture_output=True, text=True, check=True
        ).stdout.split()
    ]
    assert measured == expected


def test_each_struct_has_every_header_field(repo):
    # The converse of the offsets test: a field in the header that ctypes lacks.
    header = re.sub(r"/\*.*?\*/", "", (repo / "include" / "psmodel.h").read_text(), flags=re.S)
    for struct in _capi.STRUCTURES:
        body = re.search(
            r"typedef struct %s \{(.*?)\} %s;" % (struct.__name__, struct.__name__), header, re.S
        ).group(1)
        names = re.findall(r"(\w+)(?:\[\d+\])?;", body)
        assert names == [f for f, _ in struct._fields_], struct.__name__


def test_the_code_names_are_the_header_enums(repo):
    # Each name tuple of psmodel.flight is indexed by the C code: position k is the
    # header's enumerator with value k ("" for NONE).
    flight = importlib.import_module("psmodel.flight")  # the module, not the function

    header = (repo / "include" / "psmodel.h").read_text()

    def codes(prefix):
        found = re.findall(r"\b%s_([A-Z0-9_]+) = (\d+)," % prefix, header)
        assert found, prefix
        return {name.lower(): int(value) for name, value in found}

    for names, prefix, strip in (
        (flight.PHASES, "PSM_PHASE", ""),
        (flight.BAD_DATA, "PSM_BAD_DATA", ""),
        (flight.LTO_MODES, "PSM_LTO_MODE_KIND", ""),
        (flight.GROUND_REASONS, "PSM_GROUND_REASON", "ground_"),
        (flight.BAD_DATA_CONTEXTS, "PSM_BAD_DATA_CONTEXT", ""),
        (flight.FLIGHT_STARTS, "PSM_FLIGHT_START", ""),
    ):
        table = codes(prefix)
        if prefix == "PSM_BAD_DATA":  # not the PSM_BAD_DATA_CONTEXT_ enumerators
            table = {k: v for k, v in table.items() if not k.startswith("context_")}
        expected = {(name.removeprefix(strip) or "none"): k for k, name in enumerate(names)}
        assert expected == table, prefix
