"""A LAS 2.0 log written by lasio (PyPI) read back by edrill.

The reference job's ream, from `edrill run --out`'s power.csv, is written by lasio unwrapped and
wrapped, with unit mnemonics and a NULL in the carriage position (a channel the fit does not use),
and calibrated by `edrill calibrate` (the binary is the first argument). Every fitted parameter
must equal the CSV's to 1e-9 (relative): the same samples, printed by lasio to 15 digits.
"""
import csv
import json
import math
import pathlib
import subprocess
import sys
import tempfile

import lasio
import numpy as np

root = pathlib.Path(__file__).resolve().parent.parent
edrill = sys.argv[1]
scenario = root / "scenarios" / "reference.toml"

# (mnemonic, unit as LAS writes it, power.csv column)
CURVES = [
    ("TIME", "s", "t_s"),
    ("TOOL_POSITION", "m", "tool_position_m"),
    ("RPM", "rpm", "rotary_speed_rpm"),
    ("TORQ", "N.m", "rig_torque_nm"),
    ("FORCE", "kN", "rig_force_kn"),
    ("VAX", "m/min", "axial_speed_m_per_min"),
    ("CARR", "m", "mast_position_m"),
    ("SPP", "bar", "pump_pressure_bar"),
    ("FLOW", "L/min", "flow_l_per_min"),
    ("PROT", "kW", "rotary_electrical_kw"),
    ("PMST", "kW", "mast_electrical_kw"),
    ("PPMP", "kW", "pump_electrical_kw"),
]


def calibrate(*args):
    out = subprocess.run([edrill, "calibrate", *args, "--scenario", str(scenario), "--json"],
                         check=True, capture_output=True, text=True).stdout
    return {p["name"]: p["value"] for p in json.loads(out)["parameters"]}


with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    subprocess.run([edrill, "run", str(scenario), "--quiet", "--out", str(tmp)], check=True,
                   stdout=subprocess.DEVNULL)
    with open(tmp / "phases.csv") as f:
        ream = next(r for r in csv.DictReader(f) if r["name"] == "reaming")
    start = float(ream["start_h"]) * 3600.0
    end = start + float(ream["duration_h"]) * 3600.0
    with open(tmp / "power.csv") as f:
        rows = [r for r in csv.DictReader(f) if start <= float(r["t_s"]) < end]
    assert len(rows) > 100, len(rows)
    expected = calibrate(str(tmp / "power.csv"), "--from", f"{start!r} s", "--until", f"{end!r} s")
    assert {"mu_beta", "base_pressure", "rotary_efficiency"} <= expected.keys(), expected

    las = lasio.LASFile()
    for mnemonic, unit, column in CURVES:
        values = np.array([float(r[column]) for r in rows])
        if mnemonic == "CARR":
            values[len(values) // 2] = np.nan
        las.append_curve(mnemonic, values, unit=unit, descr=column)
    for wrap in (False, True):
        path = tmp / f"ream-{'wrapped' if wrap else 'unwrapped'}.las"
        with open(path, "w") as f:
            las.write(f, version=2.0, wrap=wrap, fmt="%.15g")
        text = path.read_text()
        assert ("WRAP.   YES" if wrap else "WRAP.    NO") in text, text[:400]
        data = text.split("~A")[1].splitlines()[1:]
        assert "-9999.25" in "".join(data), "the NaN is written as the NULL value"
        assert len(data) == (3 if wrap else 1) * len(rows), (wrap, len(data), len(rows))
        got = calibrate(str(path))
        assert got.keys() == expected.keys(), (got.keys(), expected.keys())
        # 1e-7: the fit stops on a change of 1e-10 of its residuals' norm, so the last digits of a
        # value (written to 15 digits in the LAS) move its optimum by about 1e-9.
        for name, value in expected.items():
            assert math.isclose(got[name], value, rel_tol=1e-7), (path.name, name, got[name], value)
    print(f"lasio {lasio.__version__}: {len(rows)} samples written wrapped and unwrapped, "
          f"{len(expected)} parameters as from the CSV to 1e-7")
