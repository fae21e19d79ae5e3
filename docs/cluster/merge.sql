-- The shards of a sweep (`edrill sweep ... --out out`, one file per shard) as one table, in the
-- order of the cases: the same rows as an unsharded run. Run where `out/` is:
--   duckdb -c ".read docs/cluster/merge.sql"      (or python: duckdb.sql(open(...).read()))
CREATE OR REPLACE TABLE sweep AS
  SELECT * FROM read_parquet('out/sweep-*.parquet') ORDER BY "case";

-- For example: the job's duration by ream speed, and how often the pack ran out.
SELECT "job.reaming[0].advance" AS advance_m_per_min,
       count(*) AS cases,
       round(quantile_cont(duration_h, 0.5), 2) AS median_h,
       round(quantile_cont(duration_h, 0.95), 2) AS p95_h,
       count(*) FILTER (WHERE reason = 'battery-empty') AS pack_ran_out
FROM sweep
GROUP BY ALL
ORDER BY advance_m_per_min;
