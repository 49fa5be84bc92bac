//! psm_batch_evaluate (struct of arrays) and psm_point_evaluate_array (array of structs):
//! every row equals the single-point call, optional columns work, failed rows are
//! marked and filled with NaN, and bad arguments write nothing.

use super::common::*;
use crate::*;
use std::ptr::{null, null_mut};

/// Columns of n points spanning climb, cruise and descent (all valid).
struct Points {
    mass: Vec<f64>,
    mach: Vec<f64>,
    fl: Vec<f64>,
    roc: Vec<f64>,
    dev: Vec<f64>,
}

fn points(n: usize) -> Points {
    let f = |i: usize| (i % 97) as f64 / 96.0;
    Points {
        mass: (0..n).map(|i| 50_000.0 + 20_000.0 * f(i)).collect(),
        mach: (0..n)
            .map(|i| 0.45 + 0.35 * f((i * 7) % n.max(1)))
            .collect(),
        fl: (0..n)
            .map(|i| 100.0 + 300.0 * f((i * 13) % n.max(1)))
            .collect(),
        roc: (0..n)
            .map(|i| -8.0 + 16.0 * f((i * 29) % n.max(1)))
            .collect(),
        dev: (0..n)
            .map(|i| -10.0 + 20.0 * f((i * 3) % n.max(1)))
            .collect(),
    }
}

fn state(p: &Points, i: usize) -> PsmFlightState {
    let mut s = psm_flight_state_steady(p.mass[i], p.mach[i], p.fl[i]);
    s.rate_of_climb_m_s = p.roc[i];
    s.temperature_kind = PsmTemperatureKind::IsaDeviation as u32;
    s.isa_deviation_k = p.dev[i];
    s
}

fn single(h: *const PsmAircraft, s: &PsmFlightState) -> PsmPointResult {
    let mut r = PsmPointResult::default();
    // SAFETY: valid pointers.
    let st = unsafe { psm_point_evaluate(h, s, &psm_options_default(), &mut r) };
    assert_eq!(st, PsmStatus::PsmOk, "{}", message());
    r
}

fn input(p: &Points) -> PsmBatchInput {
    PsmBatchInput {
        mass_kg: p.mass.as_ptr(),
        flight_level: p.fl.as_ptr(),
        mach: p.mach.as_ptr(),
        true_airspeed_m_s: null(),
        calibrated_airspeed_m_s: null(),
        equivalent_airspeed_m_s: null(),
        isa_deviation_k: p.dev.as_ptr(),
        air_temperature_k: null(),
        rate_of_climb_m_s: p.roc.as_ptr(),
        true_airspeed_rate_m_s2: null(),
        tailwind_m_s: null(),
        tailwind_rate_m_s2: null(),
        latitude_deg: null(),
        groundspeed_m_s: null(),
        track_deg: null(),
        relaxed_limits: 0,
    }
}

fn empty_output(status: &mut [u32]) -> PsmBatchOutput {
    // SAFETY: an all-zero PsmBatchOutput is all-NULL pointers, which is valid.
    let mut o: PsmBatchOutput = unsafe { std::mem::zeroed() };
    o.status = status.as_mut_ptr();
    o
}

fn batch(h: *const PsmAircraft, n: usize, i: &PsmBatchInput, o: &PsmBatchOutput) -> PsmStatus {
    // SAFETY: every column holds n values.
    unsafe { psm_batch_evaluate(h, &psm_options_default(), n, i, o) }
}

#[test]
fn every_row_equals_the_single_point_call() {
    let h = aircraft("A320");
    let n = 1000; // several chunks and a partial one
    let p = points(n);
    let mut status = vec![77u32; n];
    let mut fuel = vec![0.0; n];
    let mut thrust = vec![0.0; n];
    let mut ld = vec![0.0; n];
    let mut eta = vec![0.0; n];
    let mut flags = vec![0u32; n];
    let mut iterations = vec![0u32; n];
    let mut mach = vec![0.0; n];
    let mut limits = vec![99u32; n];
    let mut o = empty_output(&mut status);
    o.fuel_flow_kg_s = fuel.as_mut_ptr();
    o.thrust_n = thrust.as_mut_ptr();
    o.lift_to_drag = ld.as_mut_ptr();
    o.overall_efficiency_in_service = eta.as_mut_ptr();
    o.model_flags = flags.as_mut_ptr();
    o.iterations = iterations.as_mut_ptr();
    o.mach = mach.as_mut_ptr();
    o.limit_flags = limits.as_mut_ptr();
    assert_eq!(
        batch(h, n, &input(&p), &o),
        PsmStatus::PsmOk,
        "{}",
        message()
    );
    let mut some_flags = false;
    let mut some_limits = false;
    for i in 0..n {
        let s = state(&p, i);
        let r = single(h, &s);
        assert_eq!(status[i], 0);
        assert_eq!(fuel[i], r.fuel_flow_kg_s, "row {i}");
        assert_eq!(thrust[i], r.thrust_n);
        assert_eq!(ld[i], r.lift_to_drag);
        assert_eq!(eta[i], r.overall_efficiency_in_service);
        assert_eq!(flags[i], r.model_flags);
        assert_eq!(iterations[i], r.iterations);
        assert_eq!(mach[i], p.mach[i]);
        let mut lim = 0;
        // SAFETY: valid pointers.
        let st = unsafe { psm_limits_check(h, &s, &psm_options_default(), 0, &mut lim) };
        assert_eq!(st, PsmStatus::PsmOk);
        assert_eq!(limits[i], lim, "row {i}");
        some_flags |= r.model_flags != 0;
        some_limits |= lim != 0;
    }
    // The sample covers flagged points and envelope violations, not just clean cruise.
    assert!(some_flags && some_limits);
    free(h);
}

#[test]
fn every_output_column_equals_the_result_struct() {
    let h = aircraft("A321");
    let n = 70;
    let p = points(n);
    let mut status = vec![0u32; n];
    let mut o = empty_output(&mut status);
    // One column per result field, each a separate vector, filled through the API.
    let mut doubles: Vec<Vec<f64>> = (0..30).map(|_| vec![-1.0; n]).collect();
    let mut ints: Vec<Vec<u32>> = (0..3).map(|_| vec![u32::MAX; n]).collect();
    {
        let mut d = doubles.iter_mut().map(|v| v.as_mut_ptr());
        let mut next = || d.next().unwrap();
        o.mach = next();
        o.static_pressure_pa = next();
        o.air_temperature_k = next();
        o.density_kg_m3 = next();
        o.speed_of_sound_m_s = next();
        o.dynamic_viscosity_pa_s = next();
        o.true_airspeed_m_s = next();
        o.gravity_m_s2 = next();
        o.climb_angle_rad = next();
        o.reynolds_number = next();
        o.skin_friction_coefficient = next();
        o.zero_lift_drag_coefficient = next();
        o.oswald_factor = next();
        o.lift_dependent_drag_factor = next();
        o.crest_critical_mach = next();
        o.wave_drag_variable = next();
        o.wave_drag_coefficient = next();
        o.lift_coefficient = next();
        o.drag_coefficient = next();
        o.lift_to_drag = next();
        o.thrust_n = next();
        o.thrust_coefficient = next();
        o.best_overall_efficiency = next();
        o.thrust_coefficient_at_best_efficiency = next();
        o.normalised_thrust = next();
        o.map_overall_efficiency = next();
        o.overall_efficiency_new = next();
        o.overall_efficiency_in_service = next();
        o.fuel_flow_kg_s = next();
        o.flight_idle_fuel_flow_kg_s = next();
    }
    o.flight_idle = ints[0].as_mut_ptr();
    o.model_flags = ints[1].as_mut_ptr();
    o.iterations = ints[2].as_mut_ptr();
    assert_eq!(batch(h, n, &input(&p), &o), PsmStatus::PsmOk);
    for i in 0..n {
        let r = single(h, &state(&p, i));
        let expected = [
            r.mach,
            r.static_pressure_pa,
            r.air_temperature_k,
            r.density_kg_m3,
            r.speed_of_sound_m_s,
            r.dynamic_viscosity_pa_s,
            r.true_airspeed_m_s,
            r.gravity_m_s2,
            r.climb_angle_rad,
            r.reynolds_number,
            r.skin_friction_coefficient,
            r.zero_lift_drag_coefficient,
            r.oswald_factor,
            r.lift_dependent_drag_factor,
            r.crest_critical_mach,
            r.wave_drag_variable,
            r.wave_drag_coefficient,
            r.lift_coefficient,
            r.drag_coefficient,
            r.lift_to_drag,
            r.thrust_n,
            r.thrust_coefficient,
            r.best_overall_efficiency,
            r.thrust_coefficient_at_best_efficiency,
            r.normalised_thrust,
            r.map_overall_efficiency,
            r.overall_efficiency_new,
            r.overall_efficiency_in_service,
            r.fuel_flow_kg_s,
            r.flight_idle_fuel_flow_kg_s,
        ];
        for (k, e) in expected.iter().enumerate() {
            assert_eq!(doubles[k][i], *e, "column {k}, row {i}");
        }
        assert_eq!(ints[0][i], r.flight_idle);
        assert_eq!(ints[1][i], r.model_flags);
        assert_eq!(ints[2][i], r.iterations);
    }
    free(h);
}

#[test]
fn columns_read_as_lanes_give_the_row_reads_results_and_messages() {
    // Without limit flags the batch reads Mach columns a chunk at a time
    // (`BatchRows::read_lanes`); with them, row by row. Both must give the same
    // statuses, bits and message, with bad rows inside chunks and a partial last chunk.
    let h = aircraft("A320");
    let n = 1000 + 7;
    let mut p = points(n);
    p.mass[17] = f64::NAN;
    p.mach[40] = 1.5;
    p.fl[41] = -100.0;
    p.roc[500] = 400.0; // climb angle above 30°
    p.dev[999] = 80.0;
    let kelvin: Vec<f64> = (0..n).map(|i| 215.0 + (i % 50) as f64).collect();
    let wind: Vec<f64> = (0..n).map(|i| (i % 21) as f64 - 10.0).collect();
    let run = |inp: &PsmBatchInput, with_limits: bool| {
        let mut status = vec![77u32; n];
        let mut fuel = vec![0.0; n];
        let mut thrust = vec![0.0; n];
        let mut flags = vec![0u32; n];
        let mut limits = vec![0u32; n];
        let mut o = empty_output(&mut status);
        o.fuel_flow_kg_s = fuel.as_mut_ptr();
        o.thrust_n = thrust.as_mut_ptr();
        o.model_flags = flags.as_mut_ptr();
        if with_limits {
            o.limit_flags = limits.as_mut_ptr();
        }
        let st = batch(h, n, inp, &o);
        let bits: Vec<u64> = fuel.iter().chain(&thrust).map(|x| x.to_bits()).collect();
        (st, message(), status, bits, flags)
    };
    let mut variants = Vec::new();
    let base = input(&p);
    variants.push(base);
    variants.push(PsmBatchInput {
        isa_deviation_k: null(),
        rate_of_climb_m_s: null(),
        ..base
    });
    variants.push(PsmBatchInput {
        isa_deviation_k: null(),
        air_temperature_k: kelvin.as_ptr(),
        tailwind_m_s: wind.as_ptr(),
        ..base
    });
    for (v, inp) in variants.iter().enumerate() {
        let lanes = run(inp, false);
        let rows = run(inp, true);
        assert_eq!(lanes.0, PsmStatus::PsmErrRowsFailed, "variant {v}");
        assert_eq!(lanes, rows, "variant {v}");
        // The good rows are those of the single-point call.
        let ok = lanes.2.iter().filter(|&&s| s == 0).count();
        assert!(ok > n - 6 && ok < n, "variant {v}: {ok}");
    }
    // The first variant against single calls, row by row.
    let (_, _, status, bits, _) = run(&base, false);
    for i in (0..n).filter(|&i| status[i] == 0) {
        let r = single(h, &state(&p, i));
        assert_eq!(bits[i], r.fuel_flow_kg_s.to_bits(), "row {i}");
        assert_eq!(bits[n + i], r.thrust_n.to_bits(), "row {i}");
    }
    free(h);
}

#[test]
fn optional_columns_match_the_flight_state_fields() {
    let h = aircraft("A320");
    let n = 5;
    let p = points(n);
    let kelvin = [220.0, 225.0, 230.0, 235.0, 240.0];
    let tas = [200.0, 210.0, 220.0, 230.0, 240.0];
    let acc = [0.1, 0.0, -0.1, 0.2, 0.3];
    let wind = [10.0, -20.0, 30.0, 0.0, 5.0];
    let wind_rate = [0.01, 0.0, -0.02, 0.0, 0.03];
    let lat = [0.0, 20.0, 40.0, 60.0, -50.0];
    let gs = [230.0, 240.0, 250.0, 260.0, 220.0];
    let track = [0.0, 90.0, 180.0, 270.0, 45.0];
    let mut inp = input(&p);
    inp.mach = null();
    inp.true_airspeed_m_s = tas.as_ptr();
    inp.isa_deviation_k = null();
    inp.air_temperature_k = kelvin.as_ptr();
    inp.true_airspeed_rate_m_s2 = acc.as_ptr();
    inp.tailwind_m_s = wind.as_ptr();
    inp.tailwind_rate_m_s2 = wind_rate.as_ptr();
    inp.latitude_deg = lat.as_ptr();
    inp.groundspeed_m_s = gs.as_ptr();
    inp.track_deg = track.as_ptr();
    let mut status = vec![0u32; n];
    let mut fuel = vec![0.0; n];
    let mut g = vec![0.0; n];
    let mut o = empty_output(&mut status);
    o.fuel_flow_kg_s = fuel.as_mut_ptr();
    o.gravity_m_s2 = g.as_mut_ptr();
    assert_eq!(batch(h, n, &inp, &o), PsmStatus::PsmOk, "{}", message());
    for i in 0..n {
        let mut s = psm_flight_state_steady(p.mass[i], f64::NAN, p.fl[i]);
        s.speed_kind = PsmSpeedKind::TrueAirspeed as u32;
        s.true_airspeed_m_s = tas[i];
        s.temperature_kind = PsmTemperatureKind::StaticAirTemperature as u32;
        s.air_temperature_k = kelvin[i];
        s.rate_of_climb_m_s = p.roc[i];
        s.true_airspeed_rate_m_s2 = acc[i];
        s.tailwind_m_s = wind[i];
        s.tailwind_rate_m_s2 = wind_rate[i];
        s.has_latitude = 1;
        s.latitude_deg = lat[i];
        s.has_ground_track = 1;
        s.groundspeed_m_s = gs[i];
        s.track_deg = track[i];
        let r = single(h, &s);
        assert_eq!(fuel[i], r.fuel_flow_kg_s);
        assert_eq!(g[i], r.gravity_m_s2);
    }
    // Local gravity was used (Appendix A, Eq. 7), not the constant 9.80665 m/s²: at
    // 3–12 km it lies between 9.70 and 9.83 m/s² on every row.
    assert!(
        g.iter().all(|&g| g != 9.80665 && (9.70..9.83).contains(&g)),
        "{g:?}"
    );
    free(h);
}

#[test]
fn failed_rows_are_marked_filled_with_nan_and_do_not_stop_the_rest() {
    let h = aircraft("A320");
    let n = 6;
    let mut p = points(n);
    p.mass[1] = f64::NAN;
    p.mach[3] = 1.5;
    p.fl[4] = -100.0;
    let mut status = vec![0u32; n];
    let mut fuel = vec![0.0; n];
    let mut flags = vec![7u32; n];
    let mut limits = vec![7u32; n];
    let mut o = empty_output(&mut status);
    o.fuel_flow_kg_s = fuel.as_mut_ptr();
    o.model_flags = flags.as_mut_ptr();
    o.limit_flags = limits.as_mut_ptr();
    let st = batch(h, n, &input(&p), &o);
    assert_failed(
        st,
        PsmStatus::PsmErrRowsFailed,
        &["3 of 6 rows failed", "first: row 1", "mass_kg = NaN"],
    );
    let out_of_range = PsmStatus::PsmErrOutOfRange as u32;
    assert_eq!(status, [0, out_of_range, 0, out_of_range, out_of_range, 0]);
    for i in [1, 3, 4] {
        assert!(fuel[i].is_nan());
        assert_eq!((flags[i], limits[i]), (0, 0));
    }
    for i in [0, 2, 5] {
        assert_eq!(fuel[i], single(h, &state(&p, i)).fuel_flow_kg_s);
    }
    free(h);
}

#[test]
fn bad_arguments_write_nothing() {
    let h = aircraft("A320");
    let n = 4;
    let p = points(n);
    let mut status = vec![55u32; n];
    let mut fuel = vec![-1.0; n];
    let mut o = empty_output(&mut status);
    o.fuel_flow_kg_s = fuel.as_mut_ptr();
    let base = input(&p);
    let tas = [200.0; 4];
    let cases: Vec<(PsmBatchInput, PsmStatus, &str)> = vec![
        (
            PsmBatchInput {
                mass_kg: null(),
                ..base
            },
            PsmStatus::PsmErrNullPointer,
            "input->mass_kg is NULL",
        ),
        (
            PsmBatchInput {
                flight_level: null(),
                ..base
            },
            PsmStatus::PsmErrNullPointer,
            "input->flight_level is NULL",
        ),
        (
            PsmBatchInput {
                mach: null(),
                ..base
            },
            PsmStatus::PsmErrInvalidArgument,
            "exactly one of",
        ),
        (
            PsmBatchInput {
                true_airspeed_m_s: tas.as_ptr(),
                ..base
            },
            PsmStatus::PsmErrInvalidArgument,
            "(2 are)",
        ),
        (
            PsmBatchInput {
                air_temperature_k: tas.as_ptr(),
                ..base
            },
            PsmStatus::PsmErrInvalidArgument,
            "both given",
        ),
        (
            PsmBatchInput {
                groundspeed_m_s: tas.as_ptr(),
                ..base
            },
            PsmStatus::PsmErrInvalidArgument,
            "must be given together",
        ),
        (
            PsmBatchInput {
                groundspeed_m_s: tas.as_ptr(),
                track_deg: tas.as_ptr(),
                ..base
            },
            PsmStatus::PsmErrInvalidArgument,
            "need input->latitude_deg",
        ),
        (
            PsmBatchInput {
                relaxed_limits: 3,
                ..base
            },
            PsmStatus::PsmErrInvalidArgument,
            "relaxed_limits = 3",
        ),
    ];
    for (inp, expected, part) in cases {
        let st = batch(h, n, &inp, &o);
        assert_failed(st, expected, &["psm_batch_evaluate", part]);
        assert_eq!(status, [55; 4], "{part}: status written");
        assert_eq!(fuel, [-1.0; 4], "{part}: output written");
    }
    let no_status = PsmBatchOutput {
        status: null_mut(),
        ..o
    };
    assert_failed(
        batch(h, n, &base, &no_status),
        PsmStatus::PsmErrNullPointer,
        &["output->status is NULL"],
    );
    // SAFETY: NULL arguments are what is tested.
    unsafe {
        let o2 = psm_options_default();
        let st = psm_batch_evaluate(null(), &o2, n, &base, &o);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["aircraft is NULL"]);
        let st = psm_batch_evaluate(h, null(), n, &base, &o);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["options is NULL"]);
        let st = psm_batch_evaluate(h, &o2, n, null(), &o);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["input is NULL"]);
        let st = psm_batch_evaluate(h, &o2, n, &base, null());
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["output is NULL"]);
        // A count no array can hold.
        let st = psm_batch_evaluate(h, &o2, usize::MAX / 4, &base, &o);
        assert_failed(st, PsmStatus::PsmErrInvalidArgument, &["too large"]);
        let bad = PsmOptions {
            flight_idle_floor: 4,
            ..o2
        };
        let st = psm_batch_evaluate(h, &bad, n, &base, &o);
        assert_failed(
            st,
            PsmStatus::PsmErrInvalidArgument,
            &["flight_idle_floor = 4"],
        );
        // Option values are checked once, before any row: nothing is written.
        let bad = PsmOptions {
            deterioration_factor: 3.0,
            ..o2
        };
        let st = psm_batch_evaluate(h, &bad, n, &base, &o);
        assert_failed(
            st,
            PsmStatus::PsmErrOutOfRange,
            &["deterioration_factor = 3"],
        );
        let mut results = [PsmPointResult::default(); 4];
        let states = [psm_flight_state_steady(60_000.0, 0.7, 300.0); 4];
        let mut status2 = [55u32; 4];
        let st = psm_point_evaluate_array(
            h,
            &bad,
            n,
            states.as_ptr(),
            results.as_mut_ptr(),
            status2.as_mut_ptr(),
        );
        assert_failed(
            st,
            PsmStatus::PsmErrOutOfRange,
            &["psm_point_evaluate_array", "deterioration_factor = 3"],
        );
        assert_eq!(status2, [55; 4]);
    }
    assert_eq!(status, [55; 4]);
    // Zero rows is fine and writes nothing.
    assert_eq!(batch(h, 0, &base, &o), PsmStatus::PsmOk);
    free(h);
}

#[test]
fn array_of_structs_equals_single_calls() {
    let h = aircraft("E190");
    let n = 130;
    let p = points(n);
    let mut states: Vec<PsmFlightState> = (0..n).map(|i| state(&p, i)).collect();
    states[5].mass_kg = -1.0;
    states[9].speed_kind = 42;
    let mut results = vec![PsmPointResult::default(); n];
    let mut status = vec![0u32; n];
    // SAFETY: arrays of n elements.
    let st = unsafe {
        psm_point_evaluate_array(
            h,
            &psm_options_default(),
            n,
            states.as_ptr(),
            results.as_mut_ptr(),
            status.as_mut_ptr(),
        )
    };
    assert_failed(
        st,
        PsmStatus::PsmErrRowsFailed,
        &["2 of 130", "row 5", "mass_kg = -1"],
    );
    for i in 0..n {
        match i {
            5 => assert_eq!(status[i], PsmStatus::PsmErrOutOfRange as u32),
            9 => assert_eq!(status[i], PsmStatus::PsmErrInvalidArgument as u32),
            _ => {
                assert_eq!(status[i], 0);
                assert_eq!(results[i], single(h, &states[i]));
            }
        }
    }
    assert!(results[5].fuel_flow_kg_s.is_nan() && results[5].lift_to_drag.is_nan());
    assert_eq!((results[9].model_flags, results[9].iterations), (0, 0));
    // SAFETY: NULL arguments are what is tested.
    unsafe {
        let o = psm_options_default();
        let st =
            psm_point_evaluate_array(h, &o, n, null(), results.as_mut_ptr(), status.as_mut_ptr());
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["states is NULL"]);
        let st =
            psm_point_evaluate_array(h, &o, n, states.as_ptr(), null_mut(), status.as_mut_ptr());
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["results is NULL"]);
        let st =
            psm_point_evaluate_array(h, &o, n, states.as_ptr(), results.as_mut_ptr(), null_mut());
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["statuses is NULL"]);
    }
    free(h);
}

#[test]
fn the_parallel_batch_gives_the_serial_batchs_outputs_status_and_message() {
    let h = aircraft("A320");
    let n = 20_000;
    let mut p = points(n);
    // Failed rows in several parts: the message must name the first by its row number.
    for i in [9_000, 9_001, 15_000, 19_999] {
        p.mass[i] = f64::NAN;
    }
    p.fl[12_345] = 900.0;
    let run = |threads: Option<usize>| {
        let mut status = vec![u32::MAX; n];
        let mut fuel = vec![-1.0; n];
        let mut thrust = vec![-1.0; n];
        let mut flags = vec![u32::MAX; n];
        let mut o = empty_output(&mut status);
        o.fuel_flow_kg_s = fuel.as_mut_ptr();
        o.thrust_n = thrust.as_mut_ptr();
        o.model_flags = flags.as_mut_ptr();
        let inp = input(&p);
        let opts = psm_options_default();
        // SAFETY: every column holds n values.
        let st = unsafe {
            match threads {
                None => psm_batch_evaluate(h, &opts, n, &inp, &o),
                Some(t) => psm_batch_evaluate_parallel(h, &opts, n, &inp, &o, t),
            }
        };
        let m = message();
        let bits: Vec<u64> = fuel.iter().chain(&thrust).map(|x| x.to_bits()).collect();
        (
            st,
            m.replace("psm_batch_evaluate_parallel", "psm_batch_evaluate"),
            status,
            bits,
            flags,
        )
    };
    let serial = run(None);
    assert_eq!(serial.0, PsmStatus::PsmErrRowsFailed);
    assert!(
        serial.1.contains("5 of 20000 rows failed; first: row 9000"),
        "{}",
        serial.1
    );
    for threads in [0, 1, 2, 3, 8] {
        assert!(run(Some(threads)) == serial, "{threads} threads");
    }
    // A bad argument is reported before any thread starts, and nothing is written.
    let mut status = vec![u32::MAX; n];
    let o = empty_output(&mut status);
    let mut inp = input(&p);
    inp.mass_kg = null();
    // SAFETY: the NULL column is the error under test.
    let st = unsafe { psm_batch_evaluate_parallel(h, &psm_options_default(), n, &inp, &o, 2) };
    assert_eq!(st, PsmStatus::PsmErrNullPointer, "{}", message());
    assert!(status.iter().all(|&s| s == u32::MAX));
    free(h);
}
