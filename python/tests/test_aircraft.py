"""psmodel.aircraft(): the embedded database, equal to data/aircraft.csv."""

from __future__ import annotations

import pandas as pd
import pytest

import psmodel


def test_database_is_the_csv(repo):
    db = psmodel.aircraft()
    csv = pd.read_csv(repo / "data" / "aircraft.csv", comment="#").set_index("icao")
    assert len(db) == 67 and list(db.index) == list(csv.index)
    shared = [c for c in csv.columns if c in db.columns]
    assert len(shared) >= 25
    for c in shared:
        assert (db[c] == csv[c]).all(), c
    # A derived column: the A320's MTOM from Eq. (49) is near its real 73.5-78 t.
    assert 70000 < db.loc["A320", "mtom_kg"] < 80000


def test_user_csv_and_bad_files(repo, tmp_path):
    a = psmodel.Aircraft.from_csv(repo / "data" / "aircraft.csv", "b738")
    assert a.code == "B738" and a.info() == psmodel.Aircraft("B738").info()
    with pytest.raises(psmodel.PsmError) as err:
        psmodel.Aircraft.from_csv(tmp_path / "missing.csv", "A320")
    assert err.value.status == psmodel.Status.IO
    with pytest.raises(psmodel.PsmError) as err:
        psmodel.Aircraft.from_csv(repo / "examples_c" / "data" / "bad_aircraft.csv", "A320")
    assert err.value.status == psmodel.Status.BAD_DATA
