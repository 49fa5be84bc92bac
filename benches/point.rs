//! Points per second of the core: `evaluate` one point per call, and `evaluate_batch`
//! (the SIMD kernel, 16 points at a time). One thread. The C calls are measured by
//! `examples_c/benchmark.c` (the C library is its own package, `capi/`, with no Rust
//! library to bench against).
//!
//! `cargo bench --bench point`; criterion prints "thrpt" in elements (points) per second.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use psmodel::{evaluate, evaluate_batch, AircraftDatabase, FlightState, ModelOptions, PointResult};
use std::time::Duration;

/// Cruise-like points: 55–70 t, M0.70–0.78, FL300–380 (as examples_c/benchmark.c).
fn states(n: usize) -> Vec<FlightState> {
    let f = |i: usize| (i % 1000) as f64 / 1000.0;
    (0..n)
        .map(|i| {
            FlightState::steady(
                55_000.0 + 15_000.0 * f(i),
                0.70 + 0.08 * f(i),
                300.0 + 80.0 * f(i),
            )
        })
        .collect()
}

fn single_point(c: &mut Criterion) {
    let n = 1000;
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let options = ModelOptions::default();
    let states = states(n);
    let mut g = c.benchmark_group("single_point");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("rust_evaluate", |b| {
        b.iter(|| {
            // black_box on the whole result: every quantity must be computed.
            for s in &states {
                black_box(evaluate(a320, black_box(s), black_box(&options)).unwrap());
            }
        })
    });
    g.finish();
}

fn batch(c: &mut Criterion) {
    let n = 10_000usize;
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let options = ModelOptions::default();
    let states = states(n);
    let mut results = vec![Ok(PointResult::default()); n];
    let mut g = c.benchmark_group("batch");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_with_input(BenchmarkId::new("rust_evaluate_batch", n), &n, |b, _| {
        b.iter(|| evaluate_batch(a320, black_box(&states), &options, &mut results))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    targets = single_point, batch
}
criterion_main!(benches);
