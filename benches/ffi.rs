//! Points per second: the Rust `evaluate` called directly, the same through the C ABI
//! one point per call (`psm_evaluate`), and the batch calls (`psm_evaluate_batch`,
//! struct of arrays; `psm_evaluate_array`, array of structs; the Rust
//! `evaluate_batch`). One thread.
//!
//! `cargo bench --bench ffi`; criterion prints "thrpt" in elements (points) per second.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use psmodel::ffi::*;
use psmodel::{evaluate, evaluate_batch, AircraftDatabase, FlightState, ModelOptions, PointResult};
use std::ffi::CString;
use std::ptr::null_mut;
use std::time::Duration;

/// Cruise-like points: 55–70 t, M0.70–0.78, FL300–380 (as examples_c/benchmark.c).
fn columns(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let f = |i: usize| (i % 1000) as f64 / 1000.0;
    (
        (0..n).map(|i| 55_000.0 + 15_000.0 * f(i)).collect(),
        (0..n).map(|i| 0.70 + 0.08 * f(i)).collect(),
        (0..n).map(|i| 300.0 + 80.0 * f(i)).collect(),
    )
}

fn handle() -> *mut PsmAircraft {
    let mut h = null_mut();
    let code = CString::new("A320").unwrap();
    // SAFETY: valid C string and out pointer.
    assert_eq!(
        unsafe { psm_aircraft_new(code.as_ptr(), &mut h) },
        PsmStatus::PsmOk
    );
    h
}

fn single_point(c: &mut Criterion) {
    let n = 1000;
    let (mass, mach, fl) = columns(n);
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let options = ModelOptions::default();
    let rust_states: Vec<FlightState> = (0..n)
        .map(|i| FlightState::steady(mass[i], mach[i], fl[i]))
        .collect();
    let c_states: Vec<PsmFlightState> = (0..n)
        .map(|i| psm_flight_state_steady(mass[i], mach[i], fl[i]))
        .collect();
    let h = handle();
    let c_options = psm_options_default();

    let mut g = c.benchmark_group("single_point");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("rust_evaluate", |b| {
        b.iter(|| {
            // black_box on the whole result: every quantity must be computed, as the C
            // call computes and copies them all.
            for s in &rust_states {
                black_box(evaluate(a320, black_box(s), black_box(&options)).unwrap());
            }
        })
    });
    g.bench_function("c_abi_psm_evaluate", |b| {
        b.iter(|| {
            let mut r = PsmPointResult::default();
            for s in &c_states {
                // SAFETY: valid pointers.
                let st = unsafe { psm_evaluate(h, black_box(s), black_box(&c_options), &mut r) };
                black_box((st, &r));
            }
        })
    });
    g.finish();
    // SAFETY: h came from psm_aircraft_new.
    unsafe { psm_aircraft_free(h) };
}

fn batch(c: &mut Criterion) {
    let h = handle();
    let c_options = psm_options_default();
    let mut g = c.benchmark_group("batch");
    let n = 10_000usize;
    let (mass, mach, fl) = columns(n);
    let c_states: Vec<PsmFlightState> = (0..n)
        .map(|i| psm_flight_state_steady(mass[i], mach[i], fl[i]))
        .collect();
    let mut status = vec![0u32; n];
    let mut fuel = vec![0.0; n];
    let mut results = vec![PsmPointResult::default(); n];
    // SAFETY: all-NULL pointers are a valid PsmBatchInput/Output.
    let mut input: PsmBatchInput = unsafe { std::mem::zeroed() };
    input.mass_kg = mass.as_ptr();
    input.mach = mach.as_ptr();
    input.flight_level = fl.as_ptr();
    // SAFETY: as above.
    let mut few: PsmBatchOutput = unsafe { std::mem::zeroed() };
    few.status = status.as_mut_ptr();
    few.fuel_flow_kg_s = fuel.as_mut_ptr();
    g.throughput(Throughput::Elements(n as u64));
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let options = ModelOptions::default();
    let rust_states: Vec<FlightState> = (0..n)
        .map(|i| FlightState::steady(mass[i], mach[i], fl[i]))
        .collect();
    let mut rust_results = vec![Ok(PointResult::default()); n];
    g.bench_with_input(BenchmarkId::new("rust_evaluate_batch", n), &n, |b, _| {
        b.iter(|| evaluate_batch(a320, black_box(&rust_states), &options, &mut rust_results))
    });
    g.bench_with_input(BenchmarkId::new("c_abi_soa_fuel_flow", n), &n, |b, &n| {
        // SAFETY: every column holds n values.
        b.iter(|| unsafe { psm_evaluate_batch(h, &c_options, n, &input, &few) })
    });
    let mut all = vec![0.0; 30 * n];
    let mut ints = vec![0u32; 3 * n];
    let mut every = few;
    {
        let mut cols = all.chunks_mut(n).map(|c| c.as_mut_ptr());
        let mut next = || cols.next().unwrap();
        every.mach = next();
        every.static_pressure_pa = next();
        every.air_temperature_k = next();
        every.density_kg_m3 = next();
        every.speed_of_sound_m_s = next();
        every.dynamic_viscosity_pa_s = next();
        every.true_airspeed_m_s = next();
        every.gravity_m_s2 = next();
        every.climb_angle_rad = next();
        every.reynolds_number = next();
        every.skin_friction_coefficient = next();
        every.zero_lift_drag_coefficient = next();
        every.oswald_factor = next();
        every.lift_dependent_drag_factor = next();
        every.crest_critical_mach = next();
        every.wave_drag_variable = next();
        every.wave_drag_coefficient = next();
        every.lift_coefficient = next();
        every.drag_coefficient = next();
        every.lift_to_drag = next();
        every.thrust_n = next();
        every.thrust_coefficient = next();
        every.best_overall_efficiency = next();
        every.thrust_coefficient_at_best_efficiency = next();
        every.normalised_thrust = next();
        every.map_overall_efficiency = next();
        every.overall_efficiency = next();
        every.overall_efficiency_in_service = next();
        every.fuel_flow_kg_s = next();
        every.flight_idle_fuel_flow_kg_s = next();
    }
    let (i0, rest) = ints.split_at_mut(n);
    let (i1, i2) = rest.split_at_mut(n);
    every.flight_idle = i0.as_mut_ptr();
    every.model_flags = i1.as_mut_ptr();
    every.iterations = i2.as_mut_ptr();
    g.bench_with_input(BenchmarkId::new("c_abi_soa_all_columns", n), &n, |b, &n| {
        // SAFETY: every column holds n values.
        b.iter(|| unsafe { psm_evaluate_batch(h, &c_options, n, &input, &every) })
    });
    g.bench_with_input(BenchmarkId::new("c_abi_aos", n), &n, |b, &n| {
        b.iter(|| {
            // SAFETY: arrays of n elements.
            unsafe {
                psm_evaluate_array(
                    h,
                    &c_options,
                    n,
                    c_states.as_ptr(),
                    results.as_mut_ptr(),
                    status.as_mut_ptr(),
                )
            }
        })
    });
    g.finish();
    // SAFETY: h came from psm_aircraft_new.
    unsafe { psm_aircraft_free(h) };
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
