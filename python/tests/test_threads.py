"""Threads calling the library at once get the serial results, and the GIL is released
during the C call (so that threads run in parallel)."""

from __future__ import annotations

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pandas as pd
import pytest
from conftest import SAMPLE_FLIGHT

import psmodel
from psmodel import _capi


def inputs(seed, n):
    rng = np.random.default_rng(seed)
    mach = rng.uniform(0.6, 0.8, n)
    mach[::97] = np.nan  # some rows fail, each with its own status and message
    return rng.uniform(55000, 75000, n), mach, rng.uniform(250, 390, n)


def test_concurrent_calls_equal_serial_calls():
    codes = ["A320", "B738", "A333", "B77W"]
    jobs = [(codes[i % 4], *inputs(i, 20_000)) for i in range(16)]

    def run(job):
        code, mass, mach, fl = job
        r = psmodel.evaluate(code, mass, mach=mach, flight_level=fl, columns="all")
        return r, r.attrs["first_error"]

    serial = [run(j) for j in jobs]
    with ThreadPoolExecutor(max_workers=8) as pool:
        parallel = list(pool.map(run, jobs))
    for (a, ea), (b, eb) in zip(serial, parallel):
        pd.testing.assert_frame_equal(a, b, check_exact=True)
        assert ea == eb and "row 0" in ea  # the per-thread error message is not mixed up

    df = pd.read_csv(SAMPLE_FLIGHT)
    with ThreadPoolExecutor(max_workers=4) as pool:
        flights = list(pool.map(lambda m: psmodel.flight(df, "A320", m), [64000.0, 69000.0] * 2))
    assert flights[0][1] == flights[2][1] and flights[1][1] == flights[3][1]
    assert flights[0][1]["trip_fuel_kg"] < flights[1][1]["trip_fuel_kg"]


def test_the_gil_is_released_during_the_c_call(monkeypatch):
    # While one thread is inside psm_batch_evaluate (2 million points, ~0.1 s), the
    # main thread keeps running Python code: it records the time in a loop, and some of
    # those times fall in the middle of the C call. With the GIL held during the call it
    # could not run at all between the call's start and end.
    mass, mach, fl = inputs(7, 2_000_000)
    original = _capi.lib.psm_batch_evaluate
    call = {}

    def timed(*args):
        call["start"] = time.perf_counter()
        status = original(*args)
        call["end"] = time.perf_counter()
        return status

    monkeypatch.setattr(_capi.lib, "psm_batch_evaluate", timed)
    done = threading.Event()

    def work():
        psmodel.evaluate("A320", mass, mach=mach, flight_level=fl, columns="fuel_flow_kg_s")
        done.set()

    ticks = []
    thread = threading.Thread(target=work)
    thread.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
    thread.join()
    start, end = call["start"], call["end"]
    middle = [t for t in ticks if start + 0.25 * (end - start) < t < end - 0.25 * (end - start)]
    # (With ctypes.PyDLL, which keeps the GIL, `middle` is empty.)
    assert len(middle) > 1000, (end - start, len(ticks))


def test_threads_keyword_gives_the_serial_bits_statuses_and_message():
    # psm_batch_evaluate_parallel: the rows split over 0 (one per core), 1, 2, 3 and 7
    # threads give the serial call's bits, statuses and first-error message; 50 000
    # rows so that 3 and 7 parts of at least 4096 rows exist.
    rng = np.random.default_rng(7)
    n = 50_000
    mass = rng.uniform(55000, 75000, n)
    mach = rng.uniform(0.3, 0.85, n)
    mach[12_345::9_973] = np.nan  # failing rows in later parts only: row 12345 first
    fl = rng.uniform(0, 410, n)
    roc = rng.uniform(-15, 15, n)
    serial = psmodel.evaluate(
        "A320", mass, mach=mach, flight_level=fl, rate_of_climb_m_s=roc, columns="all", limits=True
    )
    assert "row 12345" in serial.attrs["first_error"]
    bad = serial.status != 0
    assert bad.sum() == len(range(12_345, n, 9_973))
    for threads in (0, 1, 2, 3, 7):
        r = psmodel.evaluate(
            "A320",
            mass,
            mach=mach,
            flight_level=fl,
            rate_of_climb_m_s=roc,
            columns="all",
            limits=True,
            threads=threads,
        )
        for name in serial.columns:
            a, b = serial[name].to_numpy(), r[name].to_numpy()
            if a.dtype == np.float64:
                a, b = a.view(np.uint64), b.view(np.uint64)
            assert (a == b).all(), (threads, name)
        # The same message, after the name of the function that reports it.
        function = "psm_batch_evaluate_parallel" if threads is not None else "psm_batch_evaluate"
        assert r.attrs["first_error"] == serial.attrs["first_error"].replace(
            "psm_batch_evaluate:", f"{function}:", 1
        ), threads
    for wrong in (-1, 1.5, True, "2"):
        with pytest.raises(ValueError, match="threads"):
            psmodel.evaluate("A320", 65000.0, mach=0.78, flight_level=350.0, threads=wrong)
