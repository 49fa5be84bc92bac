//! Synthetic records for each ground and garbage rule: ground stops against coverage
//! holes, surface rows without altitude, stale speeds after touchdown, the on-ground
//! flag, altitude bursts of 1 to 10 rows, the ceiling and the minimum speed, Unix
//! seconds against milliseconds, times no record can have; and the invariants (phases
//! add up to the trip fuel, initial − final mass, per flight) over many generated
//! records.

mod trajectory_common;

use psmodel::trajectory::process::MASS_FLOOR_FRACTION;
use psmodel::trajectory::{
    run_trajectory, BadData, ColumnMap, FlightStart, GroundReason, Phase, PointOutput, Sample,
    Speed, StatusKind, Summary, TrajectoryOptions,
};
use trajectory_common::{a320, exact_cruise_fuel_kg, FL, M0, TAS_M_S};

fn run_with(s: Vec<Sample>, o: TrajectoryOptions) -> (Vec<PointOutput>, Summary) {
    let n = s.len();
    let (out, sum) = run_trajectory(a320(), M0, s, o).unwrap();
    assert_eq!(out.len(), n);
    (out, sum)
}

fn run(s: Vec<Sample>) -> (Vec<PointOutput>, Summary) {
    run_with(s, TrajectoryOptions::default())
}

/// A short flight at 1 Hz from `t0`: taxi out, roll, climb to FL 100, descent,
/// roll-out and `taxi_in_s` of taxi in.
fn short_flight(t0: f64, taxi_in_s: f64) -> Vec<Sample> {
    let mut s = Vec::new();
    let mut push =
        |t: f64, fl: f64, tas: f64| s.push(Sample::new(t0 + t, fl, Speed::TrueAirspeed(tas)));
    for k in 0..120 {
        push(k as f64, 0.0, 8.0);
    }
    for k in 120..150 {
        push(k as f64, 0.0, 8.0 + 2.2 * (k - 120) as f64);
    }
    for k in 150..750 {
        let x = (k - 150) as f64 / 600.0;
        push(k as f64, 100.0 * x, 75.0 + 55.0 * x);
    }
    for k in 750..1350 {
        let x = (k - 750) as f64 / 600.0;
        push(k as f64, 100.0 * (1.0 - x), 130.0 - 60.0 * x);
    }
    for k in 1350..1380 {
        push(k as f64, 0.0, 70.0 - 55.0 * (k - 1350) as f64 / 30.0);
    }
    for k in 0..taxi_in_s as usize {
        push(1380.0 + k as f64, 0.0, 8.0);
    }
    s
}

fn check_invariants(out: &[PointOutput], s: &Summary) {
    let floor = MASS_FLOOR_FRACTION * a320().mtom_kg;
    let mut total = 0.0;
    for f in &s.flights {
        let phases: f64 = f.phases.values().map(|p| p.fuel_kg).sum();
        let scale = f.trip_fuel_kg.abs().max(1.0);
        assert!(
            (phases - f.trip_fuel_kg).abs() <= 1e-9 * scale,
            "flight {}: phases {phases} trip {}",
            f.flight,
            f.trip_fuel_kg
        );
        assert_eq!(f.trip_fuel_kg, f.initial_mass_kg - f.final_mass_kg);
        assert!(f.final_mass_kg >= floor - 1e-9 && f.final_mass_kg.is_finite());
        total += f.trip_fuel_kg;
    }
    assert!((total - s.trip_fuel_kg).abs() <= 1e-9 * total.abs().max(1.0));
    let phases: f64 = s.phases.values().map(|p| p.fuel_kg).sum();
    assert!((phases - s.trip_fuel_kg).abs() <= 1e-9 * s.trip_fuel_kg.abs().max(1.0));
    let counted: u64 = s.flights.iter().map(|f| f.points).sum();
    assert_eq!(counted, s.points);
    let mut last: Option<(u32, f64)> = None;
    for o in out {
        assert!(o.mass_kg.is_finite() && o.mass_kg >= floor - 1e-9, "{o:?}");
        assert!(o.fuel_burned_kg.is_finite());
        if let Some((f, m)) = last {
            assert!(o.flight >= f);
            if o.flight == f {
                assert!(o.mass_kg <= m + 1e-9, "mass rose at {}", o.time_s);
            }
        }
        last = Some((o.flight, o.mass_kg));
    }
}

#[test]
fn a_ground_stop_splits_the_record_and_burns_nothing() {
    let (_, alone) = run(short_flight(0.0, 300.0));
    assert_eq!(alone.flights.len(), 1);
    // A 40-minute gap on the ground (no data, as ADS-B surface coverage goes), and a
    // 12-minute ground stop with data: two flights, each with the fuel of the flight
    // alone, nothing burnt in the stop even with taxi fuel off.
    for (taxi_in, gap) in [(300.0, 2400.0), (720.0, 0.0)] {
        let mut s = short_flight(0.0, taxi_in);
        let t1 = s.last().unwrap().time_s + 1.0 + gap;
        s.extend(short_flight(t1, 300.0));
        let (out, sum) = run(s);
        check_invariants(&out, &sum);
        assert_eq!(sum.flights.len(), 2, "{:#?}", sum.flights);
        assert_eq!(sum.flights[1].start_reason, FlightStart::GroundStop);
        for f in &sum.flights {
            let off = (f.trip_fuel_kg - alone.trip_fuel_kg) / alone.trip_fuel_kg;
            assert!(off.abs() < 1e-6, "flight {}: {off}", f.flight);
            assert_eq!(f.initial_mass_kg, M0);
        }
        // Nothing on the ground but half of the first interval of each roll.
        assert!(sum.phases["ground"].fuel_kg < 2.0, "{:?}", sum.phases);
        // The first row of flight 2 is its first non-ground row, at the initial mass
        // less the first second of the roll (from the last ground row, at the initial
        // mass).
        let first = out.iter().find(|o| o.flight == 2).unwrap();
        assert!(first.status.new_flight && first.phase == Phase::TakeOff);
        assert!(
            first.mass_kg < M0 && first.mass_kg > M0 - 3.0,
            "{}",
            first.mass_kg
        );
        assert_eq!(first.fuel_burned_kg, M0 - first.mass_kg);
    }
    // A touch-and-go (on the ground for 2 minutes) is one flight.
    let mut s = short_flight(0.0, 120.0);
    let t1 = s.last().unwrap().time_s + 1.0;
    s.extend(short_flight(t1, 300.0).into_iter().skip(120));
    let (_, sum) = run(s);
    assert_eq!(sum.flights.len(), 1);
}

#[test]
fn a_coverage_hole_in_the_air_is_bridged_as_flight() {
    // Cruise with 20 minutes missing: one flight, the hole integrated (fuel as for the
    // whole cruise).
    let times = (0..600).chain(1800..2400).map(f64::from);
    let s: Vec<Sample> = times
        .map(|t| Sample::new(t, FL, Speed::TrueAirspeed(TAS_M_S)))
        .collect();
    let (out, sum) = run(s);
    check_invariants(&out, &sum);
    assert_eq!(sum.flights.len(), 1);
    let exact = exact_cruise_fuel_kg(0.0, 2399.0);
    assert!((sum.trip_fuel_kg - exact).abs() / exact < 1e-3);
    // A hole that starts low on the approach and ends on the ground 30 minutes later
    // burns nothing; the next departure is a new flight.
    let mut s = short_flight(0.0, 0.0);
    s.truncate(1300); // on the approach, FL 8
    let t1 = s.last().unwrap().time_s + 1800.0;
    s.extend(short_flight(t1, 60.0));
    let (out, sum) = run(s);
    check_invariants(&out, &sum);
    assert_eq!(sum.flights.len(), 2);
    let before = out[1299].mass_kg;
    assert_eq!(out[1300].mass_kg, before, "no fuel across the stop");
}

#[test]
fn surface_rows_without_altitude_and_stale_speeds_are_ground() {
    // After the roll-out: 5 minutes of surface rows without an altitude repeating
    // 60 m/s (above the 50 m/s ground limit), then rows with the field level and the
    // same stale 60 m/s, then the real taxi speed.
    let mut s = short_flight(0.0, 0.0);
    s.truncate(1361); // rolling out at 51.7 m/s
    let t = s.last().unwrap().time_s;
    for k in 1..=300 {
        s.push(Sample::new(
            t + k as f64,
            f64::NAN,
            Speed::TrueAirspeed(60.0),
        ));
    }
    for k in 301..=360 {
        s.push(Sample::new(t + k as f64, 0.0, Speed::TrueAirspeed(60.0)));
    }
    for k in 361..=400 {
        s.push(Sample::new(t + k as f64, 0.0, Speed::TrueAirspeed(8.0)));
    }
    let (out, sum) = run(s);
    check_invariants(&out, &sum);
    let m = out[1361].mass_kg;
    for o in &out[1361..] {
        assert_eq!(
            o.status.kind,
            StatusKind::Ground,
            "t = {}: {}",
            o.time_s,
            o.status
        );
        assert_eq!(o.mass_kg, m);
    }
    assert_eq!(out[1361].status.ground, Some(GroundReason::NoAltitude));
    assert_eq!(out[1361].status.to_string(), "ground|ground_no_altitude");
    assert_eq!(out[1691].status.ground, Some(GroundReason::StaleSpeed));
    assert_eq!(sum.ground_by_reason["ground_no_altitude"], 300);
    assert_eq!(sum.ground_by_reason["stale_speed"], 60);
    // Surface rows without an altitude before a departure are ground too.
    let mut s: Vec<Sample> = (0..100)
        .map(|k| Sample::new(f64::from(k) - 100.0, f64::NAN, Speed::TrueAirspeed(8.0)))
        .collect();
    s.extend(short_flight(0.0, 60.0));
    let (out, sum) = run(s);
    check_invariants(&out, &sum);
    assert!(out[..100]
        .iter()
        .all(|o| o.status.ground == Some(GroundReason::NoAltitude) && o.mass_kg == M0));
    // In cruise an empty altitude cell is still bad data, bridged.
    let mut s = trajectory_common::cruise((0..600).map(f64::from));
    s[300].flight_level = f64::NAN;
    let (out, _) = run(s);
    assert_eq!(
        out[300].status.kind,
        StatusKind::Bridged(BadData::InvalidAltitude)
    );
}

#[test]
fn the_on_ground_flag_wins_over_garbage_altitude_and_speed() {
    let mut s = short_flight(0.0, 400.0);
    // 100 taxi-in rows flagged on the ground with 35,000 ft and 250 m/s of garbage.
    for x in &mut s[1500..1600] {
        x.flight_level = 350.0;
        x.speed = Speed::TrueAirspeed(250.0);
        x.on_ground = Some(true);
    }
    let (out, sum) = run(s);
    check_invariants(&out, &sum);
    for o in &out[1500..1600] {
        assert_eq!(o.status.to_string(), "ground|on_ground_flag");
        assert_eq!(o.mass_kg, out[1499].mass_kg);
    }
    assert_eq!(sum.ground_by_reason["on_ground_flag"], 100);
}

#[test]
fn altitude_bursts_of_any_length_are_bad_data() {
    let clean = trajectory_common::cruise((0..3000).map(f64::from));
    let (_, base) = run(clean.clone());
    for len in 1..=10 {
        let mut s = clean.clone();
        for k in 0..len {
            // Repeated or not: 27,000 and 5,000 ft in turn.
            s[1000 + k].flight_level = if k % 2 == 0 { 270.0 } else { 50.0 };
        }
        let (out, sum) = run(s);
        check_invariants(&out, &sum);
        for o in &out[1000..1000 + len] {
            assert_eq!(
                o.status.kind,
                StatusKind::Bridged(BadData::AltitudeBurst),
                "{len}: {}",
                o.status
            );
        }
        assert!(out[1000 + len].status.is_integrated());
        let off = (sum.trip_fuel_kg - base.trip_fuel_kg) / base.trip_fuel_kg;
        assert!(off.abs() < 1e-4, "{len}: {off}");
    }
    // Above (FL)MO + 20 (A320: FL 410): above_ceiling (a record at FL 440 from the
    // start: a jump there would be a burst); at FL 350 at 52 m/s TAS (C_L of 3.65 at
    // 0.3 MTOM): below_minimum_speed.
    let high: Vec<Sample> = (0..100)
        .map(|t| Sample::new(f64::from(t), 440.0, Speed::TrueAirspeed(TAS_M_S)))
        .collect();
    let (out, _) = run(high);
    let st = out[50].status.to_string();
    assert_eq!(
        st,
        "bridged|above_ceiling:flight_level=440 (allowed -20..430)"
    );
    let mut s = clean.clone();
    s[2000].speed = Speed::TrueAirspeed(52.0);
    let (out, _) = run(s);
    assert_eq!(
        out[2000].status.kind,
        StatusKind::Bridged(BadData::BelowMinimumSpeed)
    );
}

#[test]
fn unix_milliseconds_read_as_seconds() {
    let csv = |ms: bool| {
        let mut text = String::from("timestamp,pressure_altitude_ft,true_airspeed_m_s\n");
        for k in 0..600 {
            let t = 1_633_614_304 + k;
            let t = if ms { format!("{t}000") } else { t.to_string() };
            text.push_str(&format!("{t},{},{}\n", 35000 + (k % 7) * 25, 230));
        }
        text
    };
    let samples = |text: &str| -> Vec<Sample> {
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let names: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let map = ColumnMap::from_header(&refs).unwrap();
        r.records()
            .map(|x| map.parse_row(|i| x.as_ref().unwrap().get(i)))
            .collect()
    };
    let (a, sa) = run(samples(&csv(false)));
    let (b, sb) = run(samples(&csv(true)));
    assert_eq!(sa.trip_fuel_kg, sb.trip_fuel_kg);
    assert_eq!(a[0].time_s, 1_633_614_304.0);
    assert_eq!(b[0].time_s, 1_633_614_304.0);
    assert_eq!(sa.points_bridged, 0);
}

#[test]
fn times_no_record_can_have_are_rejected_and_masses_stay_finite() {
    // Issue 11, item 2: a row 1e305 s after the others gave mass -inf with status ok.
    let mut s = trajectory_common::cruise((0..100).map(f64::from));
    s[50].time_s = 1e305;
    s.push(Sample::new(2e305, FL, Speed::TrueAirspeed(TAS_M_S)));
    let (out, sum) = run(s);
    check_invariants(&out, &sum);
    for i in [50, 100] {
        let st = out[i].status.to_string();
        assert!(
            st.starts_with("bridged|invalid_time:time_s=1e305")
                || st.starts_with("bridged|invalid_time:time_s=2e305"),
            "{st}"
        );
    }
    assert!(out
        .iter()
        .all(|o| o.mass_kg.is_finite() && o.fuel_burned_kg.is_finite()));
    // An interval of more than a day ends the flight, whatever the phase.
    let mut s = trajectory_common::cruise((0..100).map(f64::from));
    s.extend(trajectory_common::cruise(
        (0..100).map(|t| 200_000.0 + f64::from(t)),
    ));
    let (out, sum) = run(s);
    check_invariants(&out, &sum);
    assert_eq!(sum.flights.len(), 2);
    assert_eq!(sum.flights[1].start_reason, FlightStart::LongInterval);
    assert_eq!(out[100].mass_kg, M0);
}

#[test]
fn added_take_off_fuel_is_clamped_at_the_mass_floor() {
    // Issue 11, item 3: with --lto, a record starting airborne in a climb and an
    // initial mass within the added take-off fuel of the floor gave trip 0 kg and a
    // take-off phase of 323 kg.
    let floor = MASS_FLOOR_FRACTION * a320().mtom_kg;
    let s: Vec<Sample> = (0..300)
        .map(|k| {
            let t = f64::from(k);
            Sample::new(t, 20.0 + t / 6.0, Speed::TrueAirspeed(90.0 + 0.1 * t))
        })
        .collect();
    let o = TrajectoryOptions {
        lto: true,
        ..TrajectoryOptions::default()
    };
    let (out, sum) = run_trajectory(a320(), floor + 50.0, s, o).unwrap();
    let phases: f64 = sum.phases.values().map(|p| p.fuel_kg).sum();
    assert!(
        (phases - sum.trip_fuel_kg).abs() < 1e-9,
        "{phases} {}",
        sum.trip_fuel_kg
    );
    assert!(sum.trip_fuel_kg <= 50.0 + 1e-9 && sum.lto_added_fuel_kg <= 50.0 + 1e-9);
    assert!(out.iter().all(|o| o.mass_kg >= floor - 1e-9));
}

/// A small deterministic generator (64-bit LCG), for records without a crate.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() * n as f64) as usize % n.max(1)
    }
}

#[test]
fn phases_add_up_to_trip_fuel_over_many_generated_records() {
    let mut rng = Lcg(20_261_217);
    for case in 0..300 {
        let mut s = Vec::new();
        let mut t = 0.0;
        let flights = 1 + rng.below(3);
        for _ in 0..flights {
            let taxi = (rng.below(800)) as f64;
            let mut f = short_flight(t, taxi);
            // Start some records airborne, in a climb or descent.
            if rng.next() < 0.3 {
                let cut = 150 + rng.below(1000);
                f.drain(..cut.min(f.len() - 1));
            }
            t = f.last().unwrap().time_s + 1.0 + [0.0, 5.0, 700.0, 3000.0][rng.below(4)];
            s.extend(f);
        }
        // Defects: missing cells, bursts, flags, duplicate and absurd times.
        let n = s.len();
        for _ in 0..rng.below(30) {
            let i = rng.below(n);
            match rng.below(6) {
                0 => s[i].flight_level = f64::NAN,
                1 => s[i].flight_level = 300.0 * rng.next(),
                2 => s[i].speed = Speed::TrueAirspeed(f64::NAN),
                3 => s[i].on_ground = Some(rng.next() < 0.8),
                4 if i > 0 => s[i].time_s = s[i - 1].time_s,
                _ => s[i].time_s = [1e305, -1e12, f64::INFINITY][rng.below(3)],
            }
        }
        let floor = MASS_FLOOR_FRACTION * a320().mtom_kg;
        let mass = floor + rng.next() * (1.2 * a320().mtom_kg - floor);
        let o = TrajectoryOptions {
            lto: rng.next() < 0.5,
            taxi_fuel: rng.next() < 0.3,
            filter_envelope: rng.next() < 0.2,
            smoothing_window_s: [0.0, 10.0, 30.0, 120.0][rng.below(4)],
            ..TrajectoryOptions::default()
        };
        let (out, sum) = run_trajectory(a320(), mass, s, o).unwrap();
        assert_eq!(out.len(), n, "case {case}");
        check_invariants(&out, &sum);
    }
}
