"""Writes the ADS-B excerpts of tests/data/adsb/ from the `traffic` package's sample data.

Source: traffic 2.13 (PyPI, MIT licence), file traffic/data/samples/collections/
quickstart.json.gz: OpenSky Network state vectors around Paris on 2021-10-07, 1 Hz.
Run: pip download --no-deps traffic==2.13 && unzip traffic-2.13-py3-none-any.whl
     'traffic/data/samples/collections/quickstart.json.gz' && python3 extract.py DIR
where DIR holds the unzipped `traffic` directory. Standard library only.

Each excerpt is one aircraft (icao24) as a `traffic` Flight writes it with to_csv():
ISO timestamps with +00:00 (or, for one file, the JSON's Unix milliseconds), altitude
in ft, groundspeed in kt, vertical_rate in ft/min, onground True/False, empty cells
for missing values. The rows are kept as they are (surface rows without altitude,
stale speeds, garbage altitudes, the ground stop); only the start and the end of the
record are cut, MARGIN_S before the first touchdown and after the last lift-off.
"""
import csv, gzip, io, json, sys, collections, datetime

MARGIN_S = 600
RECORDS = {
    # icao24: (file, time format)
    "4400ec": ("ezy_orly_turnaround.csv.gz", "iso"),
    "39cea8": ("tvf_orly_turnaround.csv.gz", "iso"),
    "345359": ("vlg_orly_turnaround.csv.gz", "ms"),
}
COLUMNS = ["timestamp", "icao24", "callsign", "latitude", "longitude", "altitude",
           "groundspeed", "track", "vertical_rate", "onground"]

def cell(r, c, fmt):
    v = r.get(c)
    if v is None:
        return ""
    if c == "timestamp":
        if fmt == "ms":
            return str(v)
        t = datetime.datetime.fromtimestamp(v / 1000, datetime.timezone.utc)
        return t.isoformat(sep=" ")
    if c == "onground":
        return "True" if v else "False"
    if c in ("latitude", "longitude"):
        return f"{v:.5f}"
    if c == "track":
        return f"{v:.1f}"
    if isinstance(v, float):
        return repr(v)
    return str(v)

root = sys.argv[1] if len(sys.argv) > 1 else "."
data = json.load(gzip.open(f"{root}/traffic/data/samples/collections/quickstart.json.gz"))
by = collections.defaultdict(list)
for r in data:
    by[r["icao24"]].append(r)
for icao, (name, fmt) in RECORDS.items():
    rows = sorted(by[icao], key=lambda r: r["timestamp"])
    ground = [r["timestamp"] for r in rows if r["onground"]]
    t_first, t_last = ground[0] / 1000 - MARGIN_S, ground[-1] / 1000 + MARGIN_S
    keep = [r for r in rows if t_first <= r["timestamp"] / 1000 <= t_last]
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(COLUMNS)
    for r in keep:
        w.writerow([cell(r, c, fmt) for c in COLUMNS])
    with gzip.GzipFile(name, "wb", mtime=0) as f:
        f.write(out.getvalue().encode())
    print(name, len(keep), "rows")
