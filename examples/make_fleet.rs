//! Writes a synthetic fleet inventory for benchmarking `psmodel fleet`: N flights of a
//! realistic mix of types, each the sample flight's trajectory recorded with its own
//! noise (`trajectory::synthetic::record`, a different seed per flight) and thinned to
//! one row every `--every` seconds, starting every 86,400/N s over a day, interleaved in
//! time as an ADS-B dump is, with `icao24`, `callsign` and `typecode` columns.
//!
//! ```sh
//! cargo run --release --example make_fleet -- 10000 7 /tmp/fleet.csv   # ≈ 10⁷ rows
//! ```

use psmodel::trajectory::synthetic::{record, sample_flight_truth, RecordedRow, START_UNIX_S};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::io::{BufWriter, Write};

/// A mix of types as seen over Europe (mostly narrow-bodies; a few synonyms and types
/// that are not modelled, which the inventory must skip and count), with weights.
const MIX: [(&str, u32); 12] = [
    ("A320", 22),
    ("B738", 18),
    ("A20N", 12),
    ("A321", 9),
    ("A319", 8),
    ("B38M", 6),
    ("E190", 5),
    ("CRJ9", 4),
    ("A19N", 3),
    ("B77W", 3),
    ("A333", 3),
    ("AT76", 7),
];

fn main() -> std::io::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let flights: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let every: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(7).max(1);
    let path = args.get(3).cloned().unwrap_or_else(|| "fleet.csv".into());
    let truth = sample_flight_truth();
    let stagger_s = 86_400.0 / flights as f64;
    let total_weight: u32 = MIX.iter().map(|m| m.1).sum();
    let type_of = |k: u64| {
        let mut x = (k.wrapping_mul(2_654_435_761) % total_weight as u64) as u32;
        for (t, w) in MIX {
            if x < w {
                return t;
            }
            x -= w;
        }
        MIX[0].0
    };
    let mut out = BufWriter::with_capacity(1 << 20, std::fs::File::create(&path)?);
    writeln!(
        out,
        "icao24,callsign,typecode,time_s,latitude_deg,longitude_deg,pressure_altitude_ft,\
         calibrated_airspeed_kt,groundspeed_kt,track_deg,heading_deg,air_temperature_k,\
         wind_speed_m_s,wind_direction_deg"
    )?;
    // Active flights' rows, and a heap of (next time, flight, row) to interleave them.
    let mut active: Vec<Option<Vec<RecordedRow>>> = Vec::new();
    let mut heap: BinaryHeap<Reverse<(u64, usize, usize)>> = BinaryHeap::new();
    let mut next_flight = 0u64;
    let mut rows_written = 0u64;
    let micros = |t: f64| (t * 1e6).round() as u64;
    loop {
        let next_start = (next_flight < flights).then_some(next_flight as f64 * stagger_s);
        let heap_min = heap.peek().map(|Reverse((t, _, _))| *t);
        match (next_start, heap_min) {
            (Some(s), m) if m.is_none_or(|m| micros(s) <= m) => {
                let rows: Vec<RecordedRow> = record(&truth, 1_000 + next_flight)
                    .into_iter()
                    .step_by(every)
                    .map(|mut r| {
                        r.time_s += s;
                        r
                    })
                    .collect();
                let k = active.len();
                heap.push(Reverse((micros(rows[0].time_s), k, 0)));
                active.push(Some(rows));
                next_flight += 1;
            }
            (_, Some(_)) => {
                let Some(Reverse((_, k, i))) = heap.pop() else {
                    break;
                };
                let rows = active[k].as_ref().expect("active");
                let r = &rows[i];
                writeln!(
                    out,
                    "{:06x},PSM{:05},{},{:.0},{:.5},{:.5},{:.0},{:.0},{:.0},{:.1},{:.1},{:.2},{:.1},{:.0}",
                    0x100000 + k,
                    k % 100_000,
                    type_of(k as u64),
                    START_UNIX_S as f64 + r.time_s,
                    r.latitude_deg,
                    r.longitude_deg,
                    r.pressure_altitude_ft,
                    r.calibrated_airspeed_kt,
                    r.groundspeed_kt,
                    r.track_deg,
                    r.heading_deg,
                    r.air_temperature_k,
                    r.wind_speed_m_s,
                    r.wind_direction_deg
                )?;
                rows_written += 1;
                if i + 1 < rows.len() {
                    heap.push(Reverse((micros(rows[i + 1].time_s), k, i + 1)));
                } else {
                    active[k] = None;
                }
            }
            _ => break,
        }
    }
    out.flush()?;
    eprintln!("{path}: {flights} flights, {rows_written} rows");
    Ok(())
}
