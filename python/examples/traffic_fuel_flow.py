"""Fuel flow along a flight from a traffic / OpenSky-style DataFrame, plotted.

The `traffic` library (and OpenSky's Impala history, through it) gives a flight as a
DataFrame with, among others, the columns ``timestamp`` (UTC), ``altitude``
(barometric, ft), ``groundspeed`` (kt), ``track`` (deg) and ``vertical_rate``
(ft/min). This script renames those to the columns psmodel.flight reads, runs the whole
flight and plots altitude and fuel flow against time with matplotlib (Agg backend: no
display needed).

    python traffic_fuel_flow.py [FLIGHT.parquet|FLIGHT.csv] [--aircraft A320]
        [--initial-mass-kg 69000] [-o fuel_flow.png]

Without a file it makes a traffic-style frame from the repository's sample A320 flight
(data/sample_flight.csv). With `traffic` installed, ``flight.data`` of a
``traffic.core.Flight`` can be passed straight to :func:`fuel_flow_from_traffic`.
The ground speed gives the airspeed through the wind triangle (Eq. 14), so the wind
matters: the sample's frame carries ``wind_speed_m_s``/``wind_direction_deg`` and
``air_temperature_k`` columns, as weather joined to the track would give them. Without
them the ground speed stands for the airspeed (a 30 m/s tail wind then reads as
M0.88 at FL350) and the atmosphere is ISA.
"""

from __future__ import annotations

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

import psmodel  # noqa: E402

# traffic's column names -> psmodel.flight's (the unit is in psmodel's name).
TRAFFIC_TO_PSMODEL = {
    "timestamp": "timestamp",
    "altitude": "pressure_altitude_ft",
    "groundspeed": "groundspeed_kt",
    "track": "track_deg",
    "vertical_rate": "vertical_rate_ft_min",
    "latitude": "latitude_deg",
}

REPO = pathlib.Path(__file__).resolve().parents[2]


def sample_as_traffic() -> pd.DataFrame:
    """The repository's sample flight with traffic's column names and dtypes."""
    df = pd.read_csv(REPO / "data" / "sample_flight.csv")
    return pd.DataFrame(
        {
            "timestamp": pd.to_datetime(df.timestamp, utc=True),
            "icao24": "3c6444",
            "callsign": "DLH4AB",
            "latitude": df.latitude_deg,
            "longitude": df.longitude_deg,
            "altitude": df.pressure_altitude_ft,
            "groundspeed": df.groundspeed_kt,
            "track": df.track_deg,
            # Weather along the track (e.g. interpolated from a forecast): psmodel's names.
            "air_temperature_k": df.air_temperature_k,
            "wind_speed_m_s": df.wind_speed_m_s,
            "wind_direction_deg": df.wind_direction_deg,
        }
    )


def fuel_flow_from_traffic(data: pd.DataFrame, aircraft: str, initial_mass_kg: float):
    """psmodel.flight on a traffic-style frame: (points, summary)."""
    frame = data.rename(columns=TRAFFIC_TO_PSMODEL)
    return psmodel.flight(frame, aircraft=aircraft, initial_mass_kg=initial_mass_kg)


def plot(data: pd.DataFrame, points: pd.DataFrame, summary: dict, aircraft: str, path) -> None:
    minutes = (data.timestamp - data.timestamp.iloc[0]).dt.total_seconds() / 60.0
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    top.plot(minutes, points.flight_level, color="tab:blue")
    top.set_ylabel("flight level")
    top.set_title(
        f"{aircraft}: trip fuel {summary['trip_fuel_kg']:.0f} kg "
        f"over {summary['duration_s'] / 3600:.2f} h (psmodel {psmodel.__version__})"
    )
    bottom.plot(minutes, points.fuel_flow_kg_s * 3600.0, color="tab:red", linewidth=0.8)
    bridged = points.point_status == "bridged"
    bottom.plot(minutes[bridged], [0.0] * int(bridged.sum()), "kx", label="bridged rows (bad data)")
    bottom.set_ylabel("fuel flow, kg/h")
    bottom.set_xlabel("minutes from first point")
    bottom.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("flight", nargs="?", help="traffic-style .parquet or .csv (default: sample)")
    ap.add_argument("--aircraft", default="A320")
    ap.add_argument("--initial-mass-kg", type=float, default=69000.0)
    ap.add_argument("-o", "--output", default="fuel_flow.png")
    args = ap.parse_args()
    if args.flight is None:
        data = sample_as_traffic()
    elif args.flight.endswith(".parquet"):
        data = pd.read_parquet(args.flight)
    else:
        data = pd.read_csv(args.flight, parse_dates=["timestamp"])
    points, summary = fuel_flow_from_traffic(data, args.aircraft, args.initial_mass_kg)
    plot(data, points, summary, args.aircraft, args.output)
    print(
        f"{args.aircraft}: {len(points)} points, trip fuel {summary['trip_fuel_kg']:.1f} kg, "
        f"{summary['points_bridged']} bridged; plot: {args.output}"
    )


if __name__ == "__main__":
    main()
