"""psmodel over a partitioned Parquet dataset with Dask (`map_partitions`).

Writes a small dataset of flight points partitioned by aircraft type (a directory per
type, as Spark or `to_parquet(partition_on=...)` write them), reads it back lazily with
dask.dataframe and evaluates every point with psmodel.evaluate inside
``map_partitions``; then totals the fuel burn per type. The C calls release the GIL,
so Dask's default threaded scheduler runs partitions in parallel on all cores.

    python dask_parquet.py [--points-per-type 200000] [--dir points.parquet]

For whole flights, put each flight in one partition (e.g. ``partition_on`` a flight
id) and call psmodel.flight on each group inside the partition function.
The same partition function works in Spark's ``mapInPandas``.
"""

from __future__ import annotations

import argparse
import pathlib
import tempfile

import dask
import dask.dataframe as dd
import numpy as np
import pandas as pd

import psmodel

TYPES = ("A320", "B738", "A333", "B77W")
OUTPUT = {"fuel_flow_kg_s": "f8", "thrust_n": "f8", "lift_to_drag": "f8", "status": "u4"}


def write_dataset(root: pathlib.Path, points_per_type: int, seed: int = 1) -> None:
    """Cruise-like points (mass in 60-90 % of MTOM, M0.70-0.80, FL300-400, ISA+-10 K)."""
    rng = np.random.default_rng(seed)
    db = psmodel.aircraft()
    frames = []
    for code in TYPES:
        n = points_per_type
        frames.append(
            pd.DataFrame(
                {
                    "aircraft": code,
                    "mass_kg": db.loc[code, "mtom_kg"] * rng.uniform(0.6, 0.9, n),
                    "mach": rng.uniform(0.70, 0.80, n),
                    "flight_level": rng.uniform(300, 400, n),
                    "isa_deviation_k": rng.uniform(-10, 10, n),
                    "duration_s": np.full(n, 60.0),  # each point stands for a minute of flight
                }
            )
        )
    ddf = dd.from_pandas(pd.concat(frames, ignore_index=True), npartitions=8)
    ddf.to_parquet(root, partition_on=["aircraft"], write_index=False)


def evaluate_partition(part: pd.DataFrame) -> pd.DataFrame:
    """psmodel.evaluate for each aircraft type in a partition (one C call per type)."""
    out = []
    for code, rows in part.groupby("aircraft", observed=True):
        r = psmodel.evaluate(
            str(code),
            rows.mass_kg,
            mach=rows.mach,
            flight_level=rows.flight_level,
            isa_deviation_k=rows.isa_deviation_k,
            columns=list(OUTPUT)[:-1],
        )
        out.append(rows.join(r))
    if not out:
        return part.assign(**{k: pd.Series(dtype=v) for k, v in OUTPUT.items()})
    return pd.concat(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points-per-type", type=int, default=200_000)
    ap.add_argument("--dir", help="dataset directory (default: a temporary one)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(args.dir or pathlib.Path(tmp) / "points.parquet")
        write_dataset(root, args.points_per_type)
        ddf = dd.read_parquet(root)
        meta = evaluate_partition(ddf._meta)
        result = ddf.map_partitions(evaluate_partition, meta=meta)
        result = result.assign(
            fuel_kg=result.fuel_flow_kg_s * result.duration_s, failed=result.status != 0
        )
        with dask.config.set(scheduler="threads"):
            totals = (
                result.groupby("aircraft", observed=True)
                .agg(
                    points=("fuel_kg", "size"),
                    fuel_kg=("fuel_kg", "sum"),
                    failed=("failed", "sum"),
                    mean_lift_to_drag=("lift_to_drag", "mean"),
                )
                .compute()
            )
        print(f"{ddf.npartitions} partitions, {int(totals.points.sum())} points")
        print(totals.to_string(float_format=lambda x: f"{x:,.2f}"))


if __name__ == "__main__":
    main()
