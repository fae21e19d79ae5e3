"""Every command's real --json output against its JSON Schema in docs/schema.

The outputs are the golden files of crates/edrill-cli/tests/golden (every command on every
embedded example, recorded by `cargo test`, which checks them against the binary), the JSON
of `edrill calibrate` on the reference job's own ream, of `edrill new` for a 150 m crossing, and
of `edrill design` on its embedded example. A schema is draft 2020-12, from the study
API's report types (`edrill schema --out docs/schema`); the test `schemas_are_current` checks
that the files are the binary's. Fails naming the file, the path in it and what the schema says.
"""

import json
import subprocess
import sys
import tempfile
from pathlib import Path

from jsonschema import Draft202012Validator

ROOT = Path(__file__).resolve().parents[1]


def main():
    edrill = sys.argv[1]
    schemas = {p.name.removesuffix(".schema.json"): json.loads(p.read_text())
               for p in (ROOT / "docs" / "schema").glob("*.schema.json")}
    outputs = []
    for p in sorted((ROOT / "crates" / "edrill-cli" / "tests" / "golden").glob("*.json")):
        command = p.name.split(".")[1]
        value = json.loads(p.read_text())
        if "exit" in value and "error" in value:
            continue  # a refusal, not a report
        if "exit" in value and "output" in value:
            value = value["output"]  # a failing verdict: its report
        outputs.append((p.name, command, value))
    with tempfile.TemporaryDirectory() as tmp:
        run = subprocess.run([edrill, "run", "--quiet", "--out", tmp], check=True,
                             capture_output=True)
        assert run.returncode == 0
        phases = (Path(tmp) / "phases.csv").read_text().splitlines()
        ream = next(l for l in phases if l.startswith("reaming,")).split(",")
        start, duration = float(ream[1]), float(ream[2])
        scenario = Path(tmp) / "reference.toml"
        scenario.write_text(subprocess.run([edrill, "example", "reference"], check=True,
                                           capture_output=True, text=True).stdout)
        done = subprocess.run([edrill, "calibrate", str(Path(tmp) / "power.csv"), "--scenario",
                               str(scenario), "--from", f"{start} h", "--until",
                               f"{start + duration} h", "--json"],
                              check=True, capture_output=True, text=True)
        outputs.append(("calibrate (reference ream)", "calibrate", json.loads(done.stdout)))
        done = subprocess.run([edrill, "new", "--length", "150 m", "--depth", "4 m", "--pipe",
                               "PE4710 160 SDR11", "--soil", "stiff-clay", "--json", "--quiet"],
                              check=True, capture_output=True, text=True)
        outputs.append(("new (150 m in stiff clay)", "new", json.loads(done.stdout)))
        done = subprocess.run([edrill, "design", "--json", "--quiet"], check=True,
                              capture_output=True, text=True)
        outputs.append(("design (the embedded example)", "design", json.loads(done.stdout)))
    failures = []
    seen = set()
    for name, command, value in outputs:
        if command not in schemas:
            failures.append(f"{name}: no schema for {command!r} in docs/schema")
            continue
        seen.add(command)
        validator = Draft202012Validator(schemas[command])
        for error in sorted(validator.iter_errors(value), key=lambda e: list(e.path))[:3]:
            path = "/".join(str(p) for p in error.absolute_path)
            failures.append(f"{name}: /{path}: {error.message[:200]}")
    for command in sorted(set(schemas) - seen):
        failures.append(f"{command}: a schema, but no output checked against it")
    if failures:
        raise SystemExit("schemas:\n  " + "\n  ".join(failures))
    print(f"schemas: {len(outputs)} outputs of {len(seen)} commands valid against docs/schema")


if __name__ == "__main__":
    main()
