"""Writes tests/data/fleet_sample.csv and its Parquet twin fleet_sample.parquet: four
copies of the sample flight (data/sample_flight.csv) thinned to every 30 s, shifted by
0, 5, 10 and 15 minutes and interleaved in time, as an OpenSky-style dump of several
aircraft would be, with the types A320 (modelled), A19N (a synonym), AT76 (not
modelled) and ZZZZ (unknown). Run from the repository root with pandas and pyarrow:

    python tools/make_fleet_sample.py
"""
import csv
import datetime

import pandas as pd

AIRCRAFT = [
    ("3c6444", "DLH4AB", "A320", 0),
    ("4ca7b3", "EIN23C", "A19N", 300),
    ("39856a", "AFR57D", "AT76", 600),
    ("400a1f", "BAW9ZZ", "ZZZZ", 900),
]

rows = list(csv.reader(open("data/sample_flight.csv")))
header, data = rows[0], rows[1::30]
ti = header.index("timestamp")
out = []
for icao24, callsign, typecode, shift in AIRCRAFT:
    for r in data:
        t = datetime.datetime.fromisoformat(r[ti].replace("Z", "+00:00"))
        t += datetime.timedelta(seconds=shift)
        r2 = list(r)
        r2[ti] = t.strftime("%Y-%m-%dT%H:%M:%SZ")
        out.append((t, [icao24, callsign, typecode] + r2))
out.sort(key=lambda x: x[0])
names = ["icao24", "callsign", "typecode"] + header
with open("tests/data/fleet_sample.csv", "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n")
    w.writerow(names)
    w.writerows(r for _, r in out)

df = pd.read_csv("tests/data/fleet_sample.csv", dtype={"icao24": str})
df["timestamp"] = pd.to_datetime(df["timestamp"], utc=True)
df.to_parquet("tests/data/fleet_sample.parquet", index=False)
print(len(df), "rows")
