//! Records that start or break in the middle of a manoeuvre (issue 3's review): a climb
//! at the first row, a descent across a gap, a forward time glitch, an arrival only, a
//! brake-release start, very long intervals and a mass that would fall below any real
//! aircraft's. Each is checked against an expectation computed without the trajectory
//! module: the point model integrated along the exact kinematics with RK4, or the
//! Section 8 rates summed by hand.

mod trajectory_common;
use psmodel::atmosphere::{isa_temperature_k, speed_of_sound_m_s};
use psmodel::trajectory::{
    run_trajectory, BadData, FlightProcessor, Phase, PointOutput, Sample, Speed, StatusKind,
    Summary, TrajectoryOptions, Vertical,
};
use psmodel::{evaluate, FlightState, ModelOptions};
use trajectory_common::a320;

/// Exact kinematics at time t: (flight level, true airspeed m/s, dh/dt m/s, dV/dt m/s²).
type Kinematics = fn(f64) -> (f64, f64, f64, f64);

/// 1 FL/s in m/s (ISA, constant g: Eq. 15 has no correction).
const FL_PER_S_M_S: f64 = 30.48;

fn exact_state(k: Kinematics, t: f64, mass_kg: f64) -> FlightState {
    let (fl, v, roc, dv) = k(t);
    FlightState {
        mach: v / speed_of_sound_m_s(isa_temperature_k(fl)),
        rate_of_climb_m_s: roc,
        true_airspeed_rate_m_s2: dv,
        ..FlightState::steady(mass_kg, 0.0, fl)
    }
}

/// Fuel burnt from `t0` to `t1` along the exact kinematics: classical RK4 with 1-s
/// steps on dm/dt = −ṁ_f(m, state(t)), straight from `psmodel::evaluate`.
fn exact_fuel_kg(k: Kinematics, m0: f64, t0: f64, t1: f64) -> f64 {
    let a = a320();
    let o = ModelOptions::default();
    let f = |t: f64, m: f64| -> f64 {
        evaluate(a, &exact_state(k, t, m), &o)
            .unwrap()
            .fuel_flow_kg_s
    };
    let (mut t, mut m) = (t0, m0);
    while t < t1 - 1e-9 {
        let h = (t1 - t).min(1.0);
        let k1 = f(t, m);
        let k2 = f(t + 0.5 * h, m - 0.5 * h * k1);
        let k3 = f(t + 0.5 * h, m - 0.5 * h * k2);
        let k4 = f(t + h, m - h * k3);
        m -= h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        t += h;
    }
    m0 - m
}

fn samples(k: Kinematics, times: impl Iterator<Item = f64>) -> Vec<Sample> {
    times
        .map(|t| {
            let (fl, v, _, _) = k(t);
            Sample::new(t, fl, Speed::TrueAirspeed(v))
        })
        .collect()
}

fn run(s: Vec<Sample>, mass_kg: f64, o: TrajectoryOptions) -> (Vec<PointOutput>, Summary) {
    run_trajectory(a320(), mass_kg, s, o).unwrap()
}

fn lto() -> TrajectoryOptions {
    TrajectoryOptions {
        lto: true,
        ..TrajectoryOptions::default()
    }
}

fn no_smoothing() -> TrajectoryOptions {
    TrajectoryOptions {
        smoothing_window_s: 0.0,
        ..TrajectoryOptions::default()
    }
}

fn count(out: &[PointOutput], f: impl Fn(&PointOutput) -> bool) -> usize {
    out.iter().filter(|o| f(o)).count()
}

/// 2,500 ft/min from FL 50 to FL 350 (720 s) while accelerating from 150 to 230 m/s
/// TAS, then level at 230 m/s: the record starts in the climb.
fn climb(t: f64) -> (f64, f64, f64, f64) {
    let r = 2500.0 / 6000.0; // FL/s
    if t < 720.0 {
        (
            50.0 + r * t,
            150.0 + 80.0 / 720.0 * t,
            r * FL_PER_S_M_S,
            80.0 / 720.0,
        )
    } else {
        (350.0, 230.0, 0.0, 0.0)
    }
}

#[test]
fn record_starting_in_a_climb_keeps_every_point() {
    let m0 = 68_000.0;
    let expected = exact_fuel_kg(climb, m0, 0.0, 1799.0);
    // An A320 climbing 12 min and cruising 18 min: about 2 t.
    assert!((1_800.0..2_200.0).contains(&expected), "{expected}");
    for (options, tolerance) in [
        // Central differences are exact on this noise-free record.
        (no_smoothing(), 1e-3),
        // The 30-s window rounds the top-of-climb corner over ±15 s; the fuel of the
        // rounded corner is within 0.2 % of the sharp one (first-order terms cancel).
        (TrajectoryOptions::default(), 2e-3),
    ] {
        let (out, s) = run(samples(climb, (0..1800).map(f64::from)), m0, options);
        assert_eq!(s.points_bridged, 0, "{:?}", s.bridged_by_reason);
        assert_eq!(count(&out, |o| o.status.kind == StatusKind::Ok), 1800);
        let rel = s.trip_fuel_kg / expected - 1.0;
        assert!(
            rel.abs() < tolerance,
            "trip fuel {} vs {expected} kg ({rel:+.5})",
            s.trip_fuel_kg
        );
        // The first point's rate of climb comes from a one-sided fit: still exact.
        assert!((out[0].rate_of_climb_m_s - climb(0.0).2).abs() < 1e-6);
        assert_eq!(out[0].phase, Phase::Climb);
    }
}

/// 3,000 ft/min from FL 380 at 200 m/s TAS.
fn descent(t: f64) -> (f64, f64, f64, f64) {
    let r = 3000.0 / 6000.0;
    (380.0 - r * t, 200.0, -r * FL_PER_S_M_S, 0.0)
}

#[test]
fn descent_starting_record_with_a_gap_keeps_every_point() {
    let m0 = 62_000.0;
    // 0..=700 s without 301..=360: a 61-s interval in the middle.
    let times = (0..=700)
        .filter(|t| !(301..=360).contains(t))
        .map(f64::from);
    let (out, s) = run(samples(descent, times), m0, TrajectoryOptions::default());
    assert_eq!(out.len(), 641);
    assert_eq!(s.points_bridged, 0, "{:?}", s.bridged_by_reason);
    assert_eq!(count(&out, |o| o.status.after_gap), 1);
    assert!(
        out.iter()
            .find(|o| o.time_s == 361.0)
            .unwrap()
            .status
            .after_gap
    );
    assert!((s.longest_interval_s - 61.0).abs() < 1e-9);
    // The state is linear across the gap, so RK4 over it is exact too.
    let expected = exact_fuel_kg(descent, m0, 0.0, 700.0);
    let rel = s.trip_fuel_kg / expected - 1.0;
    assert!(
        rel.abs() < 1e-3,
        "{} vs {expected} ({rel:+.5})",
        s.trip_fuel_kg
    );
    assert!(count(&out, |o| o.phase == Phase::Descent) == 641);
}

fn cruise(_t: f64) -> (f64, f64, f64, f64) {
    (350.0, 230.0, 0.0, 0.0)
}

#[test]
fn one_forward_time_glitch_is_one_bad_row() {
    let m0 = 66_000.0;
    let mut s = samples(cruise, (0..3600).map(f64::from));
    s[1800].time_s = 1.0e6;
    let a = a320();
    let mut p = FlightProcessor::new(a, m0, TrajectoryOptions::default()).unwrap();
    let (mut out, mut most_buffered) = (Vec::new(), 0);
    for x in s {
        p.push(x, ());
        most_buffered = most_buffered.max(p.buffered_points());
        while let Some((o, ())) = p.next_output() {
            out.push(o);
        }
    }
    p.finish();
    while let Some((o, ())) = p.next_output() {
        out.push(o);
    }
    let s = p.summary();
    assert_eq!(out.len(), 3600);
    assert_eq!(s.points_bridged, 1, "{:?}", s.bridged_by_reason);
    assert_eq!(
        out[1800].status.kind,
        StatusKind::Bridged(BadData::TimeNotMonotonic)
    );
    // The glitch does not make the record look finished: memory stays at a window.
    assert!(most_buffered < 80, "{most_buffered}");
    // One hour of steady cruise at 66 t: ≈ 2.4 t, the same as without the glitch.
    let expected = exact_fuel_kg(cruise, m0, 0.0, 3599.0);
    assert!((2_200.0..2_700.0).contains(&expected), "{expected}");
    assert!(
        (s.trip_fuel_kg / expected - 1.0).abs() < 1e-4,
        "{} vs {expected}",
        s.trip_fuel_kg
    );
    assert!((s.duration_s - 3599.0).abs() < 1e-9);
    // The same at the very first row, which has no point before it.
    let mut s = samples(cruise, (0..600).map(f64::from));
    s[0].time_s = 1.0e6;
    let (out, s) = run(s, m0, TrajectoryOptions::default());
    assert_eq!(s.points_bridged, 1, "{:?}", s.bridged_by_reason);
    assert_eq!(
        out[0].status.to_string(),
        "bridged|time_not_monotonic:time_s=1000000 (next point at 1)"
    );
    assert!((s.duration_s - 598.0).abs() < 1e-9);
}

/// 700 ft/min from FL 25 at 72 m/s to the runway (FL 0) at t = 214.29 s, then braking
/// at 2 m/s² to 10 m/s and taxiing until t = 400 s.
fn arrival(t: f64) -> (f64, f64, f64, f64) {
    let r = 700.0 / 6000.0;
    let t_td = 25.0 / r;
    if t < t_td {
        (25.0 - r * t, 72.0, -r * FL_PER_S_M_S, 0.0)
    } else {
        let v = (72.0 - 2.0 * (t - t_td)).max(10.0);
        (0.0, v, 0.0, if v > 10.0 { -2.0 } else { 0.0 })
    }
}

#[test]
fn arrival_only_record_is_an_approach() {
    let a = a320();
    let ff = a.record.max_takeoff_fuel_flow_kg_s;
    let times = || (0..=400).map(f64::from);
    // Airborne (≥ 50 m/s) until t = 225 s: 226 points; the ground after burns nothing.
    let airborne = times().filter(|&t| arrival(t).1 >= 50.0).count();
    assert_eq!(airborne, 226);
    let (out, s) = run(samples(arrival, times()), 64_000.0, lto());
    assert_eq!(s.points_bridged, 0, "{:?}", s.bridged_by_reason);
    assert_eq!(s.phases["approach"].points, 226);
    assert_eq!(s.phases["take_off"].points, 0);
    assert_eq!(s.points_ground, 175);
    assert!(out[..226]
        .iter()
        .all(|o| o.status.kind == StatusKind::Lto("approach")));
    // Section 8 approach (0.28 of the maximum take-off fuel flow) over 225 s, plus half
    // of the last second before the ground point (trapezoid); nothing is added: the
    // record starts descending and ends on the ground.
    let expected = 0.28 * ff * 225.5;
    assert_eq!(s.lto_added_fuel_kg, 0.0);
    assert!(
        (s.trip_fuel_kg - expected).abs() < 1e-6,
        "{} vs {expected}",
        s.trip_fuel_kg
    );
    // The clean model labels it the same way.
    let (out, s) = run(samples(arrival, times()), 64_000.0, Default::default());
    assert_eq!(count(&out, |o| o.phase == Phase::Approach), 226);
    assert_eq!(s.phases["take_off"].points, 0);
}

/// Brake release at t = 0 (FL 0): 2 m/s² to 80 m/s at t = 40 s, lift-off, then
/// 2,000 ft/min at 80 m/s.
fn brake_release(t: f64) -> (f64, f64, f64, f64) {
    let r = 2000.0 / 6000.0;
    if t < 40.0 {
        (0.0, 2.0 * t, 0.0, 2.0)
    } else {
        (r * (t - 40.0), 80.0, r * FL_PER_S_M_S, 0.0)
    }
}

#[test]
fn brake_release_start_is_the_take_off() {
    let a = a320();
    let ff = a.record.max_takeoff_fuel_flow_kg_s;
    let times = || (0..=120).map(f64::from);
    let (out, s) = run(samples(brake_release, times()), 70_000.0, lto());
    assert_eq!(s.points_bridged, 0, "{:?}", s.bridged_by_reason);
    // The whole record is the departure below FL 30: take-off (ICAO 0.7 min, from brake
    // release) then climb-out (0.82), trapezoid across the switch at 42 s.
    assert_eq!(s.phases["take_off"].points, 121);
    assert_eq!(s.points_ground, 0);
    let expected = ff * (41.0 + 0.5 * (1.0 + 0.82) + 0.82 * 78.0);
    assert!(
        (s.trip_fuel_kg - expected).abs() < 1e-6,
        "{} vs {expected}",
        s.trip_fuel_kg
    );
    assert_eq!(s.lto_added_fuel_kg, 0.0, "the record has the take-off");
    assert_eq!(out[41].status.kind, StatusKind::Lto("take_off"));
    assert_eq!(out[42].status.kind, StatusKind::Lto("climb_out"));
    // Without --lto the roll below 50 m/s is the take-off too, at the take-off fuel
    // flow (the clean model cannot describe it, and zero would lose ~50 kg).
    let (out, s) = run(
        samples(brake_release, times()),
        70_000.0,
        Default::default(),
    );
    assert_eq!(s.points_bridged, 0, "{:?}", s.bridged_by_reason);
    for o in &out[..25] {
        assert_eq!(o.phase, Phase::TakeOff, "t={}", o.time_s);
        assert_eq!(o.status.kind, StatusKind::Lto("take_off"), "t={}", o.time_s);
        assert_eq!(o.fuel_flow_kg_s, ff);
    }
    assert!((out[24].fuel_burned_kg - 24.0 * ff).abs() < 1e-9);
    assert!(out[25..].iter().all(|o| o.status.kind == StatusKind::Ok));
    // The roll is found with a wide smoothing window too (its acceleration is taken
    // over ±5 s at most).
    let wide = TrajectoryOptions {
        smoothing_window_s: 120.0,
        ..TrajectoryOptions::default()
    };
    let (out, _) = run(samples(brake_release, times()), 70_000.0, wide);
    assert_eq!(count(&out[..25], |o| o.phase == Phase::TakeOff), 25);
}

/// A brisk taxi: 1.5 m/s² (as hard as a take-off roll) to 10 m/s, 60 s at 10 m/s,
/// stop.
fn taxi_burst(t: f64) -> (f64, f64, f64, f64) {
    let v = if t < 70.0 {
        (1.5 * t).min(10.0)
    } else {
        (10.0 - 1.5 * (t - 70.0)).max(0.0)
    };
    (1.0, v, 0.0, 0.0)
}

#[test]
fn an_acceleration_without_lift_off_is_taxi() {
    let (out, s) = run(
        samples(taxi_burst, (0..=120).map(f64::from)),
        70_000.0,
        Default::default(),
    );
    assert_eq!(s.points_ground, 121, "{:?}", s.phases);
    assert_eq!(s.trip_fuel_kg, 0.0);
    assert!(out.iter().all(|o| o.phase == Phase::Ground));
}

#[test]
fn a_mass_that_would_go_below_the_floor_is_held_there() {
    // Two Section 8 points 40,000 s apart: the trapezoid would burn 78 t of a 70-t
    // aircraft. The mass stops at 0.3 MTOM, with a status and a warning.
    let a = a320();
    // Climbing at 5 m/s (given): a long interval that starts low and level or
    // descending would be a ground stop (no fuel, a new flight).
    let climbing = |t: f64, fl: f64| Sample {
        vertical: Vertical::RateOfClimb(5.0),
        ..Sample::new(t, fl, Speed::TrueAirspeed(80.0))
    };
    let s = vec![climbing(0.0, 10.0), climbing(40_000.0, 10.2)];
    let (out, s) = run(s, 70_000.0, lto());
    let floor = 0.3 * a.mtom_kg;
    assert!(
        (s.final_mass_kg - floor).abs() < 1e-9,
        "{}",
        s.final_mass_kg
    );
    assert!((s.trip_fuel_kg - (70_000.0 - floor)).abs() < 1e-9);
    assert_eq!(out[1].mass_kg, floor);
    assert!(out.iter().all(|o| o.mass_kg >= floor));
    assert_eq!(s.points_at_mass_floor, 1);
    assert_eq!(s.long_intervals, 1);
    // Two points 40,000 s apart: no neighbour for a spike test either.
    let text = out[1].status.to_string();
    assert_eq!(
        text,
        "lto|climb_out|after_gap|spike_unchecked|long_interval|mass_floor"
    );
    assert!(
        s.warnings.iter().any(|w| w.contains("held there")),
        "{:?}",
        s.warnings
    );
    // Climbing at the first point: the take-off before it is added, within the mass.
    assert!(s.lto_added_fuel_kg > 0.0 && s.lto_added_fuel_kg <= 70_000.0 - floor);
}

#[test]
fn a_very_long_interval_is_flagged_and_counted() {
    // Cruise, 20,086 s without data, cruise: integrated across (the state is steady, so
    // exactly), but flagged.
    let m0 = 66_000.0;
    let times = (0..=100).chain(20_186..=20_286).map(f64::from);
    let (out, s) = run(samples(cruise, times), m0, TrajectoryOptions::default());
    assert_eq!(s.points_bridged, 0);
    assert_eq!(s.long_intervals, 1);
    assert_eq!(count(&out, |o| o.status.long_interval), 1);
    let after = &out[101];
    assert_eq!(after.time_s, 20_186.0);
    assert_eq!(after.status.to_string(), "ok|after_gap|long_interval");
    assert!((s.longest_interval_s - 20_086.0).abs() < 1e-9);
    assert!(
        s.warnings.iter().any(|w| w.contains("20086 s")),
        "{:?}",
        s.warnings
    );
    let expected = exact_fuel_kg(cruise, m0, 0.0, 20_286.0);
    assert!((s.trip_fuel_kg / expected - 1.0).abs() < 1e-4);
}

#[test]
fn acceleration_from_a_ground_speed_is_that_of_the_true_airspeed() {
    // A pull-up at a constant 150 m/s TAS: dh/dt ramps 0 → 30 m/s from 50 to 110 s.
    // The ground speed (no wind) is V cos θ, which falls by 3 %; dV/dt must stay 0
    // (the slope of V cos θ would be −dh/dt·d²h/dt²/V_h = −0.050 m/s² at 80 s).
    let v = 150.0;
    let roc = |t: f64| (0.5 * (t - 50.0)).clamp(0.0, 30.0);
    let height_m = |t: f64| {
        let r = (t - 50.0).clamp(0.0, 60.0);
        0.25 * r * r + 30.0 * (t - 110.0).max(0.0)
    };
    let s: Vec<Sample> = (0..=200)
        .map(|k| {
            let t = f64::from(k);
            let vh = (v * v - roc(t) * roc(t)).sqrt();
            Sample {
                track_deg: Some(90.0),
                ..Sample::new(t, 100.0 + height_m(t) / FL_PER_S_M_S, Speed::Ground(vh))
            }
        })
        .collect();
    let (out, s) = run(s, 64_000.0, TrajectoryOptions::default());
    assert_eq!(s.points_bridged, 0, "{:?}", s.bridged_by_reason);
    for o in &out[70..=90] {
        assert!(
            (o.rate_of_climb_m_s - roc(o.time_s)).abs() < 1e-6,
            "t={}",
            o.time_s
        );
        assert!((o.true_airspeed_m_s - v).abs() < 1e-6, "t={}", o.time_s);
        // Exact where every neighbour's own window is inside the ramp (at 80 s); within
        // 4 % of the old error where a neighbour's window reaches a corner.
        let tolerance = if o.time_s == 80.0 { 1e-9 } else { 2e-3 };
        assert!(
            o.true_airspeed_rate_m_s2.abs() < tolerance,
            "t={}: {}",
            o.time_s,
            o.true_airspeed_rate_m_s2
        );
    }
}

#[test]
fn a_long_run_of_bad_rows_does_not_grow_memory_without_bound() {
    // 5,000 rows without a speed between two cruise stretches: the bridged rows are
    // held for the next good point only up to MAX_PENDING_POINTS.
    use psmodel::trajectory::process::MAX_PENDING_POINTS;
    let mut s = samples(cruise, (0..6200).map(f64::from));
    for x in &mut s[600..5600] {
        x.speed = Speed::TrueAirspeed(f64::NAN);
    }
    let mut p = FlightProcessor::new(a320(), 66_000.0, TrajectoryOptions::default()).unwrap();
    let (mut out, mut most_buffered) = (Vec::new(), 0);
    for x in s {
        p.push(x, ());
        most_buffered = most_buffered.max(p.buffered_points());
        while let Some((o, ())) = p.next_output() {
            out.push(o);
        }
    }
    p.finish();
    while let Some((o, ())) = p.next_output() {
        out.push(o);
    }
    assert_eq!(out.len(), 6200);
    assert_eq!(p.summary().points_bridged, 5000);
    assert!(most_buffered <= MAX_PENDING_POINTS + 64, "{most_buffered}");
    assert!(out.windows(2).all(|w| w[1].mass_kg <= w[0].mass_kg));
    assert_eq!(p.summary().long_intervals, 1);
    // Steady state: the trip fuel is that of the whole 6,199 s.
    let expected = exact_fuel_kg(cruise, 66_000.0, 0.0, 6199.0);
    assert!((p.summary().trip_fuel_kg / expected - 1.0).abs() < 1e-4);
}

#[test]
fn spikes_in_a_climb_are_caught_one_by_one() {
    // A 30,000-ft spike and, later, two adjacent 1,000-ft ones in the 2,500 ft/min climb:
    // exactly those three points are rejected, their neighbours are not.
    let mut s = samples(climb, (0..1800).map(f64::from));
    s[300].flight_level += 300.0;
    s[500].flight_level += 10.0;
    s[501].flight_level += 10.0;
    let (out, s) = run(s, 68_000.0, TrajectoryOptions::default());
    assert_eq!(s.points_bridged, 3, "{:?}", s.bridged_by_reason);
    // The 30,000-ft jump within a second is garbage (`altitude_burst`); the 1,000-ft
    // spikes are the spike test's.
    assert_eq!(
        out[300].status.kind,
        StatusKind::Bridged(BadData::AltitudeBurst)
    );
    for i in [500, 501] {
        assert_eq!(
            out[i].status.kind,
            StatusKind::Bridged(BadData::SpikeAltitude),
            "row {i}"
        );
    }
    let expected = exact_fuel_kg(climb, 68_000.0, 0.0, 1799.0);
    assert!((s.trip_fuel_kg / expected - 1.0).abs() < 2e-3);
}
