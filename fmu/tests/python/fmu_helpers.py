"""Shared helpers of the FMU tests: a logger that records the FMU's messages, a slave
instantiated with it, and the Rust reference trajectory (psmodel's integrate_mass
driven directly, see fmu/src/bin/fmu-reference.rs)."""

import json
import subprocess
from ctypes import byref

import numpy as np
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
)
from fmpy.fmi1 import calloc, free
from fmpy.logging import addLoggerProxy
from fmpy.simulation import Input

INPUT_NAMES = ["mach", "flight_level", "isa_deviation", "air_temperature", "rate_of_climb",
               "true_airspeed_rate", "tailwind", "tailwind_rate", "latitude"]


class Log:
    """Collects (status, category, message) of every logger call."""

    def __init__(self):
        self.messages = []

    def __call__(self, env, instance_name, status, category, message):
        self.messages.append((status, category.decode(), message.decode()))

    def text(self):
        return "\n".join(m for _, _, m in self.messages)

    def clear(self):
        self.messages.clear()


def callbacks_for(log):
    """fmi2CallbackFunctions whose logger records into `log`. fmpy's native proxy formats
    the printf message with vsnprintf before Python sees it, as a C master would."""
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(log)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(cb))
    return cb


def open_slave(unzipped, md, log=None, name="test", guid=None, logging_on=False):
    """An instantiated FMU2Slave (the caller frees it)."""
    log = log if log is not None else Log()
    slave = FMU2Slave(guid=guid or md.guid, unzipDirectory=str(unzipped),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    slave._test_log = log
    slave._test_callbacks = callbacks_for(log)  # keep alive as long as the slave
    slave.instantiate(callbacks=slave._test_callbacks, loggingOn=logging_on)
    return slave


def vrs(md):
    """Variable name → value reference."""
    return {v.name: v.valueReference for v in md.modelVariables}


def initialise(slave, start_time=0.0, stop_time=None):
    slave.setupExperiment(startTime=start_time, stopTime=stop_time)
    slave.enterInitializationMode()
    slave.exitInitializationMode()


def signal_table(rows, names):
    """A structured array (time first) as fmpy.simulate_fmu wants it."""
    dtype = [("time", np.float64)] + [(n, np.float64) for n in names]
    return np.array([tuple(r) for r in rows], dtype=dtype)


def input_values(signals, times):
    """The values fmpy applies at each communication point: its own interpolation
    (Input.interpolate), after events, as in its co-simulation loop."""
    t = signals["time"]
    names = [n for n in signals.dtype.names if n != "time"]
    table = np.stack([signals[n] for n in names])
    out = {n: np.empty(len(times)) for n in names}
    for k, tk in enumerate(times):
        v, _ = Input.interpolate(time=tk, t=t, table=table, discrete=False, after_event=k > 0)
        for i, n in enumerate(names):
            out[n][k] = v[i]
    return out


def run_reference(exe, spec):
    """Runs fmu-reference with `spec` (a dict, see its doc) and returns arrays."""
    def plain(x):
        return x.tolist() if isinstance(x, np.ndarray) else x
    payload = {k: plain(v) for k, v in spec.items()}
    if "inputs" in payload:
        payload["inputs"] = {k: plain(v) for k, v in spec["inputs"].items()}
    out = subprocess.run([str(exe)], input=json.dumps(payload), stdout=subprocess.PIPE,
                         text=True, check=True).stdout
    return {k: np.asarray(v) for k, v in json.loads(out).items()}
