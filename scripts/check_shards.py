"""The docs' DuckDB query on a sweep run in 3 shards: the merged shards are the unsharded run.

Runs the sweep of scenarios/sweep.toml (cut to 12 cases) with the edrill binary given as the
first argument, once whole and once as shards 1/3, 2/3, 3/3, then docs/cluster/merge.sql in the
shards' folder, and compares the two tables row for row.
"""
import pathlib
import subprocess
import sys
import tempfile

import duckdb

root = pathlib.Path(__file__).resolve().parent.parent
edrill = sys.argv[1]
spec_text = (root / "scenarios" / "sweep.toml").read_text().replace("cases = 200", "cases = 12")
with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    spec = tmp / "sweep.toml"
    spec.write_text(spec_text)
    run = lambda *args: subprocess.run([edrill, "sweep", str(spec), "--quiet", *args],
                                       check=True, stdout=subprocess.DEVNULL)
    run("--out", str(tmp / "whole"))
    for i in (1, 2, 3):
        run("--out", str(tmp / "out"), "--shard", f"{i}/3")
    con = duckdb.connect()
    query = (root / "docs" / "cluster" / "merge.sql").read_text().replace(
        "'out/", f"'{tmp}/out/")
    summary = con.sql(query).fetchall()
    merged = con.sql("SELECT * FROM sweep").fetchall()
    whole = con.sql(
        f"SELECT * FROM read_parquet('{tmp}/whole/sweep-0001-of-0001.parquet') ORDER BY \"case\""
    ).fetchall()
    assert len(merged) == 12, len(merged)
    assert merged == whole, "the merged shards differ from the unsharded run"
    assert sum(row[1] for row in summary) == 12, summary
print(f"duckdb: 3 shards merged by docs/cluster/merge.sql equal the unsharded run ({len(merged)} rows)")
