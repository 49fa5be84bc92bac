"""psmodel against its peers on the same work, in one run, interleaved, by thread CPU
time (process CPU time for the CLI runs), best of the rounds. Prints the ratios.

Jobs:
  batch   10^6 A320 cruise points (55-70 t, M0.70-0.78, FL300-380, ISA): fuel flow.
          psmodel: psm_batch_evaluate (fuel flow + status) through ctypes, once per
          compiled copy (PSMODEL_SIMD=avx512|avx2|portable, each in its own worker
          process) and psm_batch_evaluate_parallel on every core; pycontrails:
          PSFlight.calculate_aircraft_performance on the same arrays (its vectorised
          chain); OpenAP: FuelFlow.enroute.
  csv     the same points as a CSV file: `psmodel batch` against pandas read_csv +
          the pycontrails chain + to_csv.
  flight  the sample flight (data/sample_flight.csv, 6,661 points at 1 Hz): `psmodel
          flight` (the CLI, CPU time of the process) and psm_flight_run (in process)
          against PSFlight.eval. A flight takes milliseconds, so each round runs the
          three flight jobs `--flight-repeats` times, interleaved: the best of
          rounds x repeats, the same number of tries for each side. Then the two
          in-process flight jobs back to back (each run `--flight-repeats` times in a
          row, three groups alternated): warm, as an inventory's loop runs them.

Run through benches/peers/run.sh (builds, creates the venv). Usage:
  peers.py [--points N] [--rounds R] [--flight-repeats K]
"""

import argparse
import ctypes
import os
import platform
import re
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
LIB = os.path.join(ROOT, "target", "release", "libpsmodel.so")
CLI = os.path.join(ROOT, "target", "release", "psmodel")
HEADER = os.path.join(ROOT, "include", "psmodel.h")
SAMPLE = os.path.join(ROOT, "data", "sample_flight.csv")


def points(n):
    f = (np.arange(n) % 1000) / 1000.0
    mass = 55_000.0 + 15_000.0 * f
    mach = 0.70 + 0.08 * f
    fl = 300.0 + 80.0 * f
    return mass, mach, fl


def isa_temperature_k(fl):
    h = fl * 100.0 * 0.3048
    return np.where(h < 11_000.0, 288.15 - 0.0065 * h, 216.65)


# ---------------------------------------------------------------- psmodel via ctypes
CTYPES = {"double": ctypes.c_double, "uint8_t": ctypes.c_uint8, "uint32_t": ctypes.c_uint32,
          "uint64_t": ctypes.c_uint64, "char": ctypes.c_char}


def struct_fields(name):
    """The fields of a C struct of the header, as ctypes fields (scalars, pointers,
    fixed arrays, and the structs defined here)."""
    text = open(HEADER).read()
    body = re.search(r"typedef struct %s \{(.*?)\} %s;" % (name, name), text, re.S).group(1)
    body = re.sub(r"/\*.*?\*/", "", body, flags=re.S)
    fields = []
    for line in body.split(";"):
        line = line.strip()
        if not line:
            continue
        m = re.match(r"(const )?(struct )?(\w+) (\*?)(\w+)(\[(\d+)\])?$", line)
        base = CTYPES.get(m.group(3)) or globals()[m.group(3)]
        if m.group(4):
            base = ctypes.POINTER(base)
        if m.group(7):
            base = base * int(m.group(7))
        fields.append((m.group(5), base))
    return fields


class PsmOptions(ctypes.Structure):
    _fields_ = [
        ("deterioration_factor", ctypes.c_double),
        ("lower_calorific_value_j_kg", ctypes.c_double),
        ("flight_idle_floor", ctypes.c_uint32),
        ("constant_gravity", ctypes.c_uint32),
    ]


class PsmFlightOptions(ctypes.Structure):
    _fields_ = struct_fields("PsmFlightOptions")


class PsmFlightInput(ctypes.Structure):
    _fields_ = struct_fields("PsmFlightInput")


class PsmFlightOutput(ctypes.Structure):
    _fields_ = struct_fields("PsmFlightOutput")


class PsmFlightSummary(ctypes.Structure):
    _fields_ = struct_fields("PsmFlightSummary")


class PsmBatchInput(ctypes.Structure):
    _fields_ = struct_fields("PsmBatchInput")


class PsmBatchOutput(ctypes.Structure):
    _fields_ = struct_fields("PsmBatchOutput")


def dptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


class Psmodel:
    def __init__(self):
        self.lib = ctypes.CDLL(LIB)
        self.lib.psm_options_default.restype = PsmOptions
        self.aircraft = ctypes.c_void_p()
        assert self.lib.psm_aircraft_new(b"A320", ctypes.byref(self.aircraft)) == 0
        self.options = self.lib.psm_options_default()

    def batch(self, mass, mach, fl, threads=None):
        n = len(mass)
        fuel = np.empty(n)
        status = np.empty(n, dtype=np.uint32)
        inp = PsmBatchInput(mass_kg=dptr(mass), mach=dptr(mach), flight_level=dptr(fl))
        out = PsmBatchOutput(
            status=status.ctypes.data_as(ctypes.POINTER(ctypes.c_uint32)),
            fuel_flow_kg_s=dptr(fuel),
        )
        args = [self.aircraft, ctypes.byref(self.options), ctypes.c_size_t(n),
                ctypes.byref(inp), ctypes.byref(out)]
        if threads is None:
            rc = self.lib.psm_batch_evaluate(*args)
        else:
            rc = self.lib.psm_batch_evaluate_parallel(*args, ctypes.c_size_t(threads))
        assert rc == 0, rc
        return fuel


class SampleFlight:
    """The sample flight's columns as `psmodel flight` reads them (time from the
    timestamps, flight level, Mach, temperature, latitude, track, heading, wind) and
    the outputs a PSFlight user gets (fuel flow, thrust, efficiency, mass) + status."""

    def __init__(self, psm):
        import pandas as pd

        df = pd.read_csv(SAMPLE)
        t = pd.to_datetime(df["timestamp"])
        self.cols = {
            "time_s": (t - t.iloc[0]).dt.total_seconds().to_numpy(),
            "flight_level": df["pressure_altitude_ft"].to_numpy(float) / 100.0,
            "mach": df["mach"].to_numpy(float),
            "air_temperature_k": df["air_temperature_k"].to_numpy(float),
            "latitude_deg": df["latitude_deg"].to_numpy(float),
            "track_deg": df["track_deg"].to_numpy(float),
            "heading_deg": df["heading_deg"].to_numpy(float),
            "wind_speed_m_s": df["wind_speed_m_s"].to_numpy(float),
            "wind_from_deg": df["wind_direction_deg"].to_numpy(float),
        }
        self.n = len(df)
        self.psm = psm
        psm.lib.psm_flight_options_default.restype = PsmFlightOptions
        self.options = psm.lib.psm_flight_options_default()

    def run(self):
        n = self.n
        out = {k: np.empty(n) for k in ("fuel_flow_kg_s", "thrust_n", "overall_efficiency_in_service",
                                        "mass_kg")}
        status = np.empty(n, dtype=np.uint32)
        inp = PsmFlightInput(**{k: dptr(v) for k, v in self.cols.items()})
        o = PsmFlightOutput(point_status=status.ctypes.data_as(ctypes.POINTER(ctypes.c_uint32)),
                            **{k: dptr(v) for k, v in out.items()})
        summary = PsmFlightSummary()
        rc = self.psm.lib.psm_flight_run(
            self.psm.aircraft, ctypes.byref(self.options), ctypes.c_double(68_000.0),
            ctypes.c_size_t(n), ctypes.byref(inp), ctypes.byref(o), ctypes.byref(summary))
        assert rc == 0, rc
        return summary.trip_fuel_kg


def worker(n):
    """A psmodel worker for one compiled copy (PSMODEL_SIMD set by the parent): reads
    'go' lines, answers with the thread CPU seconds of one batch."""
    psm = Psmodel()
    mass, mach, fl = points(n)
    for line in sys.stdin:
        if line.strip() != "go":
            break
        t = time.thread_time()
        psm.batch(mass, mach, fl)
        print(time.thread_time() - t, flush=True)


# ---------------------------------------------------------------------- the peers
def pycontrails_chain(ps, mass, mach, fl):
    t = isa_temperature_k(fl)
    tas = mach * np.sqrt(1.4 * 287.05287 * t)
    perf = ps.calculate_aircraft_performance(
        aircraft_type="A320",
        altitude_ft=fl * 100.0,
        air_temperature=t,
        time=None,
        true_airspeed=tas,
        aircraft_mass=mass,
        engine_efficiency=None,
        fuel_flow=None,
        thrust=None,
        q_fuel=43.13e6,
        correct_fuel_flow=ps.params["correct_fuel_flow"],
        engine_deterioration_factor=ps.params["engine_deterioration_factor"],
    )
    return perf.fuel_flow


def openap_enroute(ff, mass, mach, fl):
    t = isa_temperature_k(fl)
    tas_kt = mach * np.sqrt(1.4 * 287.05287 * t) / 0.514444
    return ff.enroute(mass=mass, tas=tas_kt, alt=fl * 100.0, vs=0)


def cpu(f, *args):
    t = time.thread_time()
    r = f(*args)
    return time.thread_time() - t, r


def child_cpu(cmd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def sample_flight_for_pycontrails():
    import pandas as pd
    from pycontrails import Flight

    df = pd.read_csv(SAMPLE)
    t = df["air_temperature_k"].to_numpy()
    tas = df["mach"].to_numpy() * np.sqrt(1.4 * 287.05287 * t)
    data = pd.DataFrame({
        "longitude": df["longitude_deg"],
        "latitude": df["latitude_deg"],
        "altitude_ft": df["pressure_altitude_ft"].astype(float),
        "time": pd.to_datetime(df["timestamp"]).dt.tz_localize(None),
        "air_temperature": t,
        "true_airspeed": tas,
    })
    return Flight(data=data, attrs={"aircraft_type": "A320", "takeoff_mass": 68_000.0})


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--flight-repeats", type=int, default=10)
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        return worker(args.points)

    from openap import FuelFlow
    from pycontrails.models.ps_model import PSFlight

    cpu_model = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo")
                      if l.startswith("model name")), platform.processor())
    flags = open("/proc/cpuinfo").read()
    simd = [f for f in ("avx512f", "avx2", "fma") if re.search(r"\b%s\b" % f, flags)]
    print(f"CPU: {cpu_model} ({os.cpu_count()} cores; {', '.join(simd)})")
    from importlib.metadata import version

    print(f"pycontrails {version('pycontrails')}, openap {version('openap')}, "
          f"numpy {np.__version__}, python {platform.python_version()}")
    print(f"{args.points} points, {args.rounds} rounds interleaved, best round, CPU time; "
          f"flights best of {args.rounds} x {args.flight_repeats}\n")

    n = args.points
    mass, mach, fl = points(n)
    copies = ["avx512", "avx2", "portable"]
    workers = {}
    for c in copies:
        env = dict(os.environ, PSMODEL_SIMD=c)
        workers[c] = subprocess.Popen(
            [sys.executable, __file__, "--worker", "--points", str(n)],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env)
    psm = Psmodel()
    ps = PSFlight()
    ff = FuelFlow("A320")
    # Agreement of the fuel flows (not timed).
    ours = psm.batch(mass, mach, fl)
    theirs = pycontrails_chain(ps, mass, mach, fl)
    diff = np.median(np.abs(ours / theirs - 1.0)) * 100.0
    print(f"fuel flow, psmodel vs pycontrails chain: median |difference| {diff:.2f} %\n")

    tmp = tempfile.mkdtemp(prefix="psm-peers-")
    csv_in = os.path.join(tmp, "points.csv")
    import pandas as pd
    pd.DataFrame({"aircraft": "A320", "mass_kg": mass, "mach": mach,
                  "flight_level": fl}).to_csv(csv_in, index=False)
    fl_obj = sample_flight_for_pycontrails()
    sample = SampleFlight(psm)
    print(f"sample flight trip fuel: psm_flight_run {sample.run():.1f} kg, "
          f"PSFlight.eval {float(np.nansum(ps.eval(fl_obj.copy())['fuel_burn'])):.1f} kg\n")

    best = {}

    def keep(name, seconds):
        best[name] = min(best.get(name, float("inf")), seconds)

    for _ in range(args.rounds):
        for c in copies:
            workers[c].stdin.write("go\n")
            workers[c].stdin.flush()
            keep(f"psmodel batch ({c})", float(workers[c].stdout.readline()))
        keep("pycontrails chain", cpu(pycontrails_chain, ps, mass, mach, fl)[0])
        keep("openap FuelFlow.enroute", cpu(openap_enroute, ff, mass, mach, fl)[0])
        # Parallel: wall time of the call on every core (CPU time would count both).
        t = time.perf_counter()
        psm.batch(mass, mach, fl, threads=0)
        keep("psmodel batch parallel (wall)", time.perf_counter() - t)
        t = time.perf_counter()
        psm.batch(mass, mach, fl)
        keep("psmodel batch serial (wall)", time.perf_counter() - t)
        out = os.path.join(tmp, "out.csv")
        keep("psmodel batch CLI", child_cpu([CLI, "batch", csv_in, "-o", out]))

        def pandas_chain():
            df = pd.read_csv(csv_in)
            df["fuel_flow_kg_s"] = pycontrails_chain(
                ps, df["mass_kg"].to_numpy(), df["mach"].to_numpy(),
                df["flight_level"].to_numpy())
            df.to_csv(out, index=False)
        keep("pandas + pycontrails + to_csv", cpu(pandas_chain)[0])
        for _ in range(args.flight_repeats):
            keep("psmodel flight CLI", child_cpu([CLI, "flight", SAMPLE, "--aircraft", "A320",
                                                  "--initial-mass-kg", "68000",
                                                  "-o", os.path.join(tmp, "flight.csv")]))
            keep("psmodel psm_flight_run (in process)", cpu(sample.run)[0])
            keep("pycontrails PSFlight.eval", cpu(lambda: ps.eval(fl_obj.copy()))[0])
    # The flights back to back (warm): each side run `flight_repeats` times in a row,
    # three such groups alternated. A program that runs many flights one after the
    # other (an inventory) sees these; the interleaved figures above have the other
    # jobs' memory and caches in between, which costs PSFlight (pandas, numpy
    # allocations) more than psm_flight_run.
    warm = {}
    for _ in range(3):
        for name, job in (("psmodel psm_flight_run, back to back", sample.run),
                          ("pycontrails PSFlight.eval, back to back",
                           lambda: ps.eval(fl_obj.copy()))):
            for _ in range(args.flight_repeats):
                warm[name] = min(warm.get(name, float("inf")), cpu(job)[0])
    best.update(warm)
    for w in workers.values():
        w.stdin.write("stop\n")
        w.stdin.close()
        w.wait()

    print(f"{'job':48} {'s':>8} {'M points/s':>11}")
    for name, s in best.items():
        rate = (6661 if "flight" in name.lower() or "PSFlight" in name else n) / s / 1e6
        print(f"{name:48} {s:8.4f} {rate:11.2f}")
    print()
    chain = best["pycontrails chain"]
    for c in copies:
        print(f"batch {c:8} / pycontrails chain: {chain / best[f'psmodel batch ({c})']:5.2f} x"
              f"   / openap: {best['openap FuelFlow.enroute'] / best[f'psmodel batch ({c})']:5.2f} x")
    print(f"parallel batch on {os.cpu_count()} cores (wall): "
          f"{best['psmodel batch serial (wall)'] / best['psmodel batch parallel (wall)']:5.2f} x serial")
    print(f"CLI batch / pandas chain:        {best['pandas + pycontrails + to_csv'] / best['psmodel batch CLI']:5.2f} x"
          f"  ({n / best['psmodel batch CLI'] / 1e6:.2f} M rows per CPU second)")
    print(f"flight in process / PSFlight.eval: "
          f"{best['pycontrails PSFlight.eval'] / best['psmodel psm_flight_run (in process)']:5.2f} x"
          "  (psm_flight_run through ctypes; the flight copied for PSFlight is in its time)")
    print(f"flight CLI / PSFlight.eval:      {best['pycontrails PSFlight.eval'] / best['psmodel flight CLI']:5.2f} x")
    print(f"flight back to back / PSFlight.eval back to back: "
          f"{best['pycontrails PSFlight.eval, back to back'] / best['psmodel psm_flight_run, back to back']:5.2f} x"
          "  (each side's runs in a row: warm caches and allocator)")


if __name__ == "__main__":
    main()
