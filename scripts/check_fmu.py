"""The FMU of `edrill fmu` in FMPy (PyPI): validated, simulated against `edrill torsion`, and
called badly.

The binary is the first argument; the FMU's library is EDRILL_FMU_LIBRARY, else the one
`cargo build` put beside the binary.
1. `edrill fmu` on the embedded reaming-200m: FMPy's validation finds no problem.
2. Driven with `edrill torsion`'s own commands (its 5 s smooth ramps of the speed and feed
   references, sampled at each communication point and held over the step), the FMU's rotary
   speed, rig torque, thrust and tool position equal `edrill torsion --json`'s series. The hold
   is the only difference: it falls at first order with the communication step (ratio 1.6-2.5
   from 25 to 12.5 ms), and at 12.5 ms it is below 0.5 % of each signal's range.
3. The blockage example stalls as in `edrill torsion` (tool stuck or stalled at the end, the
   stall within 1 s of torsion's time to stall).
4. Bad calls answer the FMI error status with a logged message, never a crash: a step before
   initialisation, a NaN input, a negative step, a parameter out of range, a fixed parameter set
   while stepping, serialized states. Two instances in one process keep their own states; a
   saved state replays the same step.
The speed of a 60 s run (25 and 12.5 ms steps) through FMPy and of `edrill torsion` is printed.
"""
import ctypes
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
import fmpy
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE,
                       fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE)
from fmpy.logging import addLoggerProxy
from fmpy.validation import validate_fmu

edrill = sys.argv[1]
# The FMU's library: EDRILL_FMU_LIBRARY, else the one `cargo build` put beside the binary.
LIBRARY = ["--library", os.environ["EDRILL_FMU_LIBRARY"]] if "EDRILL_FMU_LIBRARY" in os.environ else []
RAMP_S = 5.0  # the rotary's and the mast's reference ramps in `edrill torsion` (cases.rs)


def run(*args):
    return subprocess.run([edrill, *args], check=True, capture_output=True, text=True).stdout


def smooth(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def commands(md, stop, interval):
    """torsion's references, sampled at the communication points (FMPy holds them)."""
    start = {v.name: float(v.start) for v in md.modelVariables if v.start is not None}
    t = np.arange(0.0, stop + interval / 2, interval)
    names = ["time", "rotary_speed_command", "rotary_torque_command", "mast_speed_command",
             "mast_force_command"]
    signals = np.zeros(len(t), dtype=[(n, float) for n in names])
    signals["time"] = t
    signals["rotary_speed_command"] = start["rotary_speed_command"] * smooth(t / RAMP_S)
    signals["mast_speed_command"] = start["mast_speed_command"] * smooth(t / RAMP_S)
    return signals


OUTPUTS = ["rotary_speed", "rotary_torque", "thrust", "tool_position", "tool_motion"]
TORSION = {"rotary_speed": "rotary_speed_rad_s", "rotary_torque": "rotary_torque_nm",
           "thrust": "thrust_n"}


def simulate(fmu, stop, interval):
    md = fmpy.read_model_description(fmu)
    return fmpy.simulate_fmu(fmu, stop_time=stop, output_interval=interval,
                             input=commands(md, stop, interval), output=OUTPUTS)


def differences(result, torsion, every):
    samples = torsion["samples"]
    rows = result[::every][: len(samples)]
    assert len(rows) == len(samples), (len(rows), len(samples))
    out = {}
    for name, key in TORSION.items():
        reference = np.array([s[key] for s in samples])
        out[name] = (np.max(np.abs(rows[name] - reference)), np.max(np.abs(reference)))
    start = torsion["string_length_m"]
    reference = np.array([start - s["advance_distance_m"] for s in samples])
    out["tool_position"] = (np.max(np.abs(rows["tool_position"] - reference)),
                            np.max(np.abs(reference - start)))
    return out


work = pathlib.Path(tempfile.mkdtemp(prefix="edrill-fmu-"))
try:
    fmu = str(work / "string.fmu")
    print(run("fmu", "--out", fmu, *LIBRARY).strip())
    problems = validate_fmu(fmu)
    assert problems == [], problems
    print("fmu: FMPy validates the FMU (no problem)")

    started = time.perf_counter()
    torsion = json.loads(run("torsion", "--json"))
    torsion_s = time.perf_counter() - started
    interval = torsion["samples"][1]["time_s"]
    stop = torsion["samples"][-1]["time_s"]
    errors = {}
    for h in (0.025, 0.0125):
        started = time.perf_counter()
        result = simulate(fmu, stop, h)
        elapsed = time.perf_counter() - started
        errors[h] = differences(result, torsion, round(interval / h))
        print(f"fmu: {stop:.0f} s at {h * 1e3:g} ms steps in {elapsed:.2f} s through FMPy "
              f"(edrill torsion: {torsion_s:.2f} s)")
    for name in TORSION.keys() | {"tool_position"}:
        (coarse, scale), (fine, _) = errors[0.025][name], errors[0.0125][name]
        ratio = coarse / fine
        print(f"fmu: {name}: largest difference {fine:.3e} at 12.5 ms ({fine / scale:.2e} of "
              f"its range), {coarse:.3e} at 25 ms (ratio {ratio:.2f})")
        assert fine < 5e-3 * scale, (name, fine, scale)
        assert 1.6 < ratio < 2.5, (name, ratio)

    # The blockage.
    blockage = work / "blockage.toml"
    blockage.write_text(run("example", "blockage"))
    blocked = str(work / "blockage.fmu")
    run("fmu", str(blockage), "--out", blocked, *LIBRARY)
    reference = json.loads(run("torsion", str(blockage), "--json"))
    assert reference["stalled"], "edrill torsion's blockage stalls"
    stop = reference["samples"][-1]["time_s"]
    result = simulate(blocked, stop, reference["samples"][1]["time_s"])
    assert result["tool_motion"][-1] in (2, 3), result["tool_motion"][-1]
    moving = np.nonzero(result["tool_motion"] == 1)[0]
    stalled_at = result["time"][moving[-1] + 1]
    assert abs(stalled_at - reference["time_to_stall_s"]) < 1.0, (
        stalled_at, reference["time_to_stall_s"])
    print(f"fmu: the blockage stalls at {stalled_at:.2f} s "
          f"(edrill torsion: {reference['time_to_stall_s']:.2f} s)")

    # Bad calls, two instances, a saved state.
    md = fmpy.read_model_description(fmu)
    folder = fmpy.extract(fmu, str(work / "unzipped"))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    messages = []

    def logger(env, name, status, category, message):
        messages.append(message.decode())

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(lambda n, s: None)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(lambda p: None)
    addLoggerProxy(ctypes.byref(callbacks))

    def slave(name):
        s = FMU2Slave(guid=md.guid, unzipDirectory=folder,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        s.instantiate(callbacks=callbacks)
        return s

    def refused(call, expect):
        messages.clear()
        try:
            call()
        except FMICallException as e:
            assert "status 3" in str(e), e
            assert any(expect in m for m in messages), (expect, messages)
            return
        raise AssertionError(f"not refused: {expect}")

    a = slave("a")
    refused(lambda: a.doStep(0.0, 0.01), "not allowed")
    refused(lambda: a.setReal([vr["friction_factor"]], [-1.0]), "friction_factor")
    refused(lambda: a.setInteger([vr["elements"]], [0]), "elements")
    a.setupExperiment(startTime=0.0)
    a.enterInitializationMode()
    a.exitInitializationMode()
    refused(lambda: a.setReal([vr["rotary_speed_command"]], [float("nan")]), "finite")
    refused(lambda: a.doStep(0.0, -0.01), "positive")
    refused(lambda: a.setReal([vr["efficiency"]], [0.5]), "fixed parameter")
    refused(lambda: a.serializeFMUstate(a.getFMUstate()), "not supported")

    b = slave("b")
    b.setupExperiment(startTime=0.0)
    b.enterInitializationMode()
    b.exitInitializationMode()
    for s, speed in ((a, 8.0), (b, 2.0)):
        s.setReal([vr["mast_speed_command"]], [0.0])
        s.setReal([vr["rotary_speed_command"]], [speed])
    for k in range(100):
        a.doStep(k * 0.1, 0.1)
        b.doStep(k * 0.1, 0.1)
    (wa,), (wb,) = a.getReal([vr["rotary_speed"]]), b.getReal([vr["rotary_speed"]])
    assert abs(wa / 8.0 - 1) < 0.05 and abs(wb / 2.0 - 1) < 0.05, (wa, wb)
    state = a.getFMUstate()
    a.doStep(10.0, 0.5)
    first = a.getReal([vr["rotary_torque"]])
    a.setFMUstate(state)
    a.doStep(10.0, 0.5)
    assert a.getReal([vr["rotary_torque"]]) == first
    a.freeFMUstate(state)
    for s in (a, b):
        s.terminate()
        s.freeInstance()
    print("fmu: bad calls refused with their messages; two instances apart; a saved state replays")
finally:
    shutil.rmtree(work, ignore_errors=True)
print("fmu: all checks passed")
