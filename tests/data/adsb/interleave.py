"""Writes paris_interleaved.csv.gz and paris_interleaved.parquet: the three real OpenSky
records of this directory (see README.md and extract.py for their source and licence)
merged into one file in time order, as an ADS-B dump of several aircraft is stored.

The rows are those of the three excerpts, unchanged, but for two things:
- the `vlg` excerpt's Unix milliseconds are written as the ISO timestamps of the other
  two (one time format per file);
- a `typecode` column is added. The records carry no type; the designators are assigned
  for the tests: A320 for 4400ec (modelled), A19N for 345359 (a synonym, computed as
  the A20N) and ZZZZ for 39cea8 (ICAO Doc 8643's code for a type without designator:
  not in the database nor in the synonyms, an unknown type).

Rows of the same second keep the order of the aircraft below. Run from this directory
with pandas and pyarrow (for the Parquet twin):  python interleave.py
"""
import csv
import datetime
import gzip
import io

import pandas as pd

FILES = [
    ("ezy_orly_turnaround.csv.gz", "A320"),
    ("tvf_orly_turnaround.csv.gz", "ZZZZ"),
    ("vlg_orly_turnaround.csv.gz", "A19N"),
]

rows = []
header = None
for order, (name, typecode) in enumerate(FILES):
    reader = csv.reader(io.TextIOWrapper(gzip.open(name), encoding="utf-8"))
    header = next(reader)
    ti = header.index("timestamp")
    for r in reader:
        t = r[ti]
        if t.isdigit():
            dt = datetime.datetime.fromtimestamp(int(t) / 1000, datetime.timezone.utc)
            r[ti] = dt.isoformat(sep=" ")
        else:
            dt = datetime.datetime.fromisoformat(t)
        rows.append((dt, order, r + [typecode]))
rows.sort(key=lambda x: (x[0], x[1]))
out = io.StringIO()
w = csv.writer(out, lineterminator="\n")
w.writerow(header + ["typecode"])
w.writerows(r for _, _, r in rows)
with gzip.GzipFile("paris_interleaved.csv.gz", "wb", mtime=0) as f:
    f.write(out.getvalue().encode())

df = pd.read_csv(io.StringIO(out.getvalue()), dtype={"icao24": str, "callsign": str})
df["timestamp"] = pd.to_datetime(df["timestamp"], utc=True)
df.to_parquet("paris_interleaved.parquet", index=False, compression="zstd")
print(len(rows), "rows")
