//! Points per second of the core: `evaluate` one point per call (and, for a checked
//! point, `evaluate_checked` against `fuel_flow_checked`), `evaluate_batch`
//! (the SIMD kernel, 16 points at a time, one thread) and `evaluate_batch_parallel`
//! (every core). `PSMODEL_SIMD=avx2|portable` caps the compiled copy. The C calls are measured by
//! `examples_c/benchmark.c` (the C library is its own package, `capi/`, with no Rust
//! library to bench against).
//!
//! `cargo bench --bench point`; criterion prints "thrpt" in elements (points) per second.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use psmodel::performance::{check_point, evaluate_checked, fuel_flow_checked};
use psmodel::{
    evaluate, evaluate_batch, evaluate_batch_parallel, AircraftDatabase, FlightState, ModelOptions,
    PointResult,
};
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
    // A checked point, all of its result or only its fuel flow (the whole-flight
    // integration's call, once per RK4 stage).
    let checked: Vec<_> = states
        .iter()
        .map(|s| check_point(a320, s, &options).unwrap())
        .collect();
    g.bench_function("rust_evaluate_checked", |b| {
        b.iter(|| {
            for p in &checked {
                black_box(evaluate_checked(a320, black_box(p), &options));
            }
        })
    });
    g.bench_function("rust_fuel_flow_checked", |b| {
        b.iter(|| {
            for p in &checked {
                black_box(fuel_flow_checked(a320, black_box(p), &options));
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
    // Every core (wall clock: the scaling needs an idle machine to show).
    let big = states_big();
    let mut results = vec![Ok(PointResult::default()); big.len()];
    g.throughput(Throughput::Elements(big.len() as u64));
    g.bench_function("rust_evaluate_batch_serial_200k", |b| {
        b.iter(|| evaluate_batch(a320, black_box(&big), &options, &mut results))
    });
    g.bench_function("rust_evaluate_batch_parallel_200k", |b| {
        b.iter(|| evaluate_batch_parallel(a320, black_box(&big), &options, &mut results, 0))
    });
    g.finish();
}

/// Enough points for the parallel call to use every core.
fn states_big() -> Vec<FlightState> {
    states(200_000)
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
