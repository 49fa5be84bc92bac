//! Points per second of the whole-flight pipeline in process: `run_trajectory` on the
//! sample flight (data/sample_flight.csv, 6,661 points at 1 Hz, A320 at 0.8 MTOM) with
//! the default cleaning and smoothing, and with `--lto --filter-envelope`. The peer
//! comparison (pycontrails' PSFlight.eval on the same flight, `psm_flight_run` through
//! ctypes) is `benches/peers/run.sh`; `examples/flight_timing.rs` times one run by
//! thread CPU time for profiling.
//!
//! `cargo bench --bench flight`; criterion prints "thrpt" in points per second.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use psmodel::trajectory::{run_trajectory, ColumnMap, Sample, TrajectoryOptions};
use psmodel::AircraftDatabase;
use std::time::Duration;

fn sample_flight() -> Vec<Sample> {
    let text = include_str!("../data/sample_flight.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let map = ColumnMap::from_header(&header).expect("the sample flight's columns");
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            map.parse_row(|i| cells.get(i).copied())
        })
        .collect()
}

fn whole_flight(c: &mut Criterion) {
    let samples = sample_flight();
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let mass_kg = 0.8 * a320.mtom_kg;
    let mut g = c.benchmark_group("whole_flight");
    g.throughput(Throughput::Elements(samples.len() as u64));
    let variants = [
        ("sample_default", TrajectoryOptions::default()),
        (
            "sample_lto_filter",
            TrajectoryOptions {
                lto: true,
                filter_envelope: true,
                ..TrajectoryOptions::default()
            },
        ),
    ];
    for (name, options) in variants {
        g.bench_function(name, |b| {
            b.iter(|| {
                let run = run_trajectory(a320, mass_kg, samples.iter().cloned(), options);
                black_box(run.map(|(points, summary)| (points.len(), summary.trip_fuel_kg)))
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(5));
    targets = whole_flight
}
criterion_main!(benches);
