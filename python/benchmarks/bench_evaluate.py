"""Speed of psmodel.evaluate against the bare C batch call and pycontrails' PS model.

Not a test: prints points per second (thread CPU time, best of --repeat, the three
contenders interleaved round by round in one process) for 10^6 A320 cruise-like points
(55-70 t, M0.70-0.78, FL300-380, given static air temperature), and the CPU.

- "C batch": ``psm_batch_evaluate`` called once through ctypes on preallocated output
  columns (what a C program reusing its buffers gets; examples_c/benchmark.c measures
  the same call from C).
- "psmodel.evaluate": the Python API, numpy arrays in, a fresh DataFrame out.
- "pycontrails": ``PSFlight.calculate_aircraft_performance`` on the same points as
  arrays (pycontrails' vectorised PS functions, nominal cruise: time=None), if installed.

Then the same evaluate calls from 1 and 2 threads (wall clock), to show that the GIL is
released. Usage: python benchmarks/bench_evaluate.py [--points N] [--repeat R]
"""

from __future__ import annotations

import argparse
import ctypes
import os
import platform
import threading
import time

import numpy as np

import psmodel
from psmodel import _capi
from psmodel._arrays import pointer, uint32_pointer

UINT32 = ("flight_idle", "model_flags", "iterations", "status")
COLUMN_SETS = {
    "fuel flow + status": ("fuel_flow_kg_s",),
    # What pycontrails' PSFlight returns per point: fuel flow, thrust, efficiency, TAS.
    "pycontrails' fields": (
        "fuel_flow_kg_s",
        "thrust_n",
        "overall_efficiency_in_service",
        "true_airspeed_m_s",
    ),
    "default columns": psmodel.DEFAULT_COLUMNS,
    "all 33 columns": psmodel.ALL_COLUMNS,
}


def cpu_name() -> str:
    name, flags = platform.processor() or "unknown CPU", ""
    try:
        with open("/proc/cpuinfo") as f:
            info = f.read()
        for line in info.splitlines():
            if line.startswith("model name"):
                name = line.split(":", 1)[1].strip()
                break
        words = set(info.split())
        flags = ", ".join(f for f in ("avx512f", "avx2", "fma") if f in words)
    except OSError:
        pass
    return f"{name} ({flags or 'no AVX2/AVX-512'}), {os.cpu_count()} logical CPUs"


def make_points(n: int, seed: int = 1) -> dict:
    rng = np.random.default_rng(seed)
    mass = rng.uniform(55_000, 70_000, n)
    mach = rng.uniform(0.70, 0.78, n)
    fl = rng.uniform(300, 380, n)
    isa = psmodel.evaluate(
        "A320", mass, mach=mach, flight_level=fl, columns=["air_temperature_k", "true_airspeed_m_s"]
    )
    temperature = isa.air_temperature_k.to_numpy() + rng.uniform(-5, 5, n)
    tas = psmodel.evaluate(
        "A320",
        mass,
        mach=mach,
        flight_level=fl,
        air_temperature_k=temperature,
        columns=["true_airspeed_m_s"],
    )
    return {
        "mass_kg": mass,
        "mach": mach,
        "flight_level": fl,
        "air_temperature_k": temperature,
        "true_airspeed_m_s": tas.true_airspeed_m_s.to_numpy(),
    }


class CBatch:
    """psm_batch_evaluate with preallocated, reused output columns."""

    def __init__(self, points: dict, columns: tuple):
        self.n = len(points["mass_kg"])
        self.aircraft = psmodel.Aircraft("A320")
        self.options = _capi.lib.psm_options_default()
        self.input = _capi.PsmBatchInput()
        for name in ("mass_kg", "mach", "flight_level", "air_temperature_k"):
            setattr(self.input, name, pointer(points[name]))
        self.output = _capi.PsmBatchOutput()
        self.keep = []
        for name in columns:
            if name in UINT32:
                a = np.zeros(self.n, np.uint32)
                setattr(self.output, name, uint32_pointer(a))
            else:
                a = np.zeros(self.n)
                setattr(self.output, name, pointer(a))
            self.keep.append(a)
        self.status = np.zeros(self.n, np.uint32)
        self.output.status = uint32_pointer(self.status)

    def __call__(self):
        code = _capi.lib.psm_batch_evaluate(
            self.aircraft._handle,
            ctypes.byref(self.options),
            self.n,
            ctypes.byref(self.input),
            ctypes.byref(self.output),
        )
        assert code == 0


def python_call(points: dict, columns: tuple, reuse: bool = False):
    """psmodel.evaluate returning a DataFrame; with `reuse`, into the same arrays each time."""
    n = len(points["mass_kg"])
    out = None
    if reuse:  # preallocated once, as the C batch's columns
        out = {
            k: np.zeros(n, np.uint32 if k in UINT32 else np.float64) for k in (*columns, "status")
        }

    def run():
        r = psmodel.evaluate(
            "A320",
            points["mass_kg"],
            mach=points["mach"],
            flight_level=points["flight_level"],
            air_temperature_k=points["air_temperature_k"],
            columns=columns,
            out=out,
        )
        assert r.attrs["first_error"] == ""

    return run


def pycontrails_call(points: dict):
    try:
        from pycontrails.models.ps_model import PSFlight
    except ImportError:
        return None
    model = PSFlight()
    altitude_ft = points["flight_level"] * 100.0

    def run():
        out = model.calculate_aircraft_performance(
            aircraft_type="A320",
            altitude_ft=altitude_ft,
            air_temperature=points["air_temperature_k"],
            time=None,
            true_airspeed=points["true_airspeed_m_s"],
            aircraft_mass=points["mass_kg"],
            engine_efficiency=None,
            fuel_flow=None,
            thrust=None,
            q_fuel=43.13e6,
            correct_fuel_flow=True,
            engine_deterioration_factor=0.025,
        )
        assert np.isfinite(out.fuel_flow).all()

    return run


def cpu_seconds(fn) -> float:
    t0 = time.thread_time()
    fn()
    return time.thread_time() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    n = args.points
    print(f"CPU: {cpu_name()}")
    print(
        f"psmodel {psmodel.__version__}, libpsmodel {psmodel.library_version} "
        f"({_capi.library_path()}), numpy {np.__version__}"
    )
    points = make_points(n)
    pc = pycontrails_call(points)
    print(f"{n} points, best of {args.repeat} by thread CPU time, interleaved\n")
    print(
        f"{'columns':<20} {'C batch':>10} {'evaluate':>10} {'ratio':>6} "
        f"{'out= reused':>11} {'ratio':>6}"
        + (f" {'pycontrails':>11} {'evaluate/pc':>11}" if pc else "")
    )
    pc_best = None
    for label, columns in COLUMN_SETS.items():
        contenders = {
            "c": CBatch(points, columns),
            "py": python_call(points, columns),
            "reuse": python_call(points, columns, reuse=True),
        }
        if pc and pc_best is None:
            contenders["pc"] = pc
        best = {k: float("inf") for k in contenders}
        for fn in contenders.values():  # warm-up
            fn()
        for _ in range(args.repeat):
            for k, fn in contenders.items():
                best[k] = min(best[k], cpu_seconds(fn))
        if "pc" in best:
            pc_best = best["pc"]
        rate = {k: n / v for k, v in best.items()}
        line = (
            f"{label:<20} {rate['c'] / 1e6:>8.2f} M {rate['py'] / 1e6:>8.2f} M "
            f"{rate['py'] / rate['c']:>6.0%} {rate['reuse'] / 1e6:>9.2f} M "
            f"{rate['reuse'] / rate['c']:>6.0%}"
        )
        if pc_best is not None:
            line += (
                f" {n / pc_best / 1e6:>9.2f} M {rate['py'] / (n / pc_best):>5.1f}x /"
                f"{rate['reuse'] / (n / pc_best):>4.1f}x"
            )
        print(line)
    if pc_best is not None:
        print(
            "(pycontrails computes its own set of outputs in every row; its rate is the same"
            " in each line)"
        )

    print(
        "\nthreads: the same points split between 2 threads, each calling evaluate "
        "(default columns); CPU seconds\nof each thread and the wall time. Parallel "
        "(GIL released) if the wall time is below the sum of the CPU times:"
    )
    halves = [{k: v[i::2].copy() for k, v in points.items()} for i in range(2)]
    parts = [python_call(h, psmodel.DEFAULT_COLUMNS) for h in halves]
    cpu = [0.0, 0.0]

    def job(i):
        cpu[i] = cpu_seconds(parts[i])

    for _ in range(3):
        t0 = time.perf_counter()
        _in_threads([lambda: job(0), lambda: job(1)])
        wall = time.perf_counter() - t0
        print(
            f"  CPU {cpu[0]:.3f} s + {cpu[1]:.3f} s = {sum(cpu):.3f} s, wall {wall:.3f} s: "
            f"{sum(cpu) / wall:.2f} threads busy at once "
            f"(load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs)"
        )


def _in_threads(jobs) -> None:
    threads = [threading.Thread(target=j) for j in jobs]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


if __name__ == "__main__":
    main()
