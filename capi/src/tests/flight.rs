//! psm_flight_run: the whole sample flight through the C ABI gives exactly the
//! trajectory module's results; bad rows are bridged and reported; bad arguments are
//! statuses with nothing written.

use super::common::*;
use crate::*;
use psmodel::trajectory::synthetic::SAMPLE_INITIAL_MASS_KG;
use psmodel::trajectory::{
    run_trajectory, BadData, ColumnMap, Phase, Sample, Speed, StatusKind, TrajectoryOptions,
    Vertical,
};
use psmodel::{AirTemperature, AircraftDatabase};
use std::ptr::{null, null_mut};

const SAMPLE: &str = include_str!("../../../data/sample_flight.csv");

fn samples() -> Vec<Sample> {
    let mut reader = csv::Reader::from_reader(SAMPLE.as_bytes());
    let names: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let map = ColumnMap::from_header(&refs).unwrap();
    reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            map.parse_row(|i| r.get(i))
        })
        .collect()
}

/// The sample's columns (it has Mach, static temperature, wind, latitude, heading, track).
struct Columns {
    time: Vec<f64>,
    fl: Vec<f64>,
    mach: Vec<f64>,
    temp: Vec<f64>,
    wind: Vec<f64>,
    wind_from: Vec<f64>,
    lat: Vec<f64>,
    heading: Vec<f64>,
    track: Vec<f64>,
}

fn columns(s: &[Sample]) -> Columns {
    let mut c = Columns {
        time: vec![],
        fl: vec![],
        mach: vec![],
        temp: vec![],
        wind: vec![],
        wind_from: vec![],
        lat: vec![],
        heading: vec![],
        track: vec![],
    };
    for x in s {
        c.time.push(x.time_s);
        c.fl.push(x.flight_level);
        let Speed::Mach(m) = x.speed else {
            panic!("the sample gives Mach")
        };
        c.mach.push(m);
        let AirTemperature::Kelvin(t) = x.temperature else {
            panic!("and kelvin")
        };
        c.temp.push(t);
        assert_eq!(x.vertical, Vertical::Derive);
        let w = x.wind.unwrap();
        c.wind.push(w.speed_m_s);
        c.wind_from.push(w.from_deg);
        c.lat.push(x.latitude_deg.unwrap());
        c.heading.push(x.heading_deg.unwrap());
        c.track.push(x.track_deg.unwrap());
    }
    c
}

fn input(c: &Columns) -> PsmFlightInput {
    // SAFETY: all-NULL is a valid PsmFlightInput.
    let mut i: PsmFlightInput = unsafe { std::mem::zeroed() };
    i.time_s = c.time.as_ptr();
    i.flight_level = c.fl.as_ptr();
    i.mach = c.mach.as_ptr();
    i.air_temperature_k = c.temp.as_ptr();
    i.wind_speed_m_s = c.wind.as_ptr();
    i.wind_from_deg = c.wind_from.as_ptr();
    i.latitude_deg = c.lat.as_ptr();
    i.heading_deg = c.heading.as_ptr();
    i.track_deg = c.track.as_ptr();
    i
}

fn empty_output() -> PsmFlightOutput {
    // SAFETY: all-NULL is a valid PsmFlightOutput.
    unsafe { std::mem::zeroed() }
}

fn empty_summary() -> PsmFlightSummary {
    // SAFETY: all-zero is a valid PsmFlightSummary.
    unsafe { std::mem::zeroed() }
}

#[test]
fn sample_flight_matches_the_trajectory_module_exactly() {
    let s = samples();
    let n = s.len();
    let c = columns(&s);
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    for lto in [0u32, 1] {
        let core_options = TrajectoryOptions {
            lto: lto == 1,
            ..TrajectoryOptions::default()
        };
        let (expected, summary) = run_trajectory(
            a320,
            SAMPLE_INITIAL_MASS_KG,
            s.iter().copied(),
            core_options,
        )
        .unwrap();
        assert_eq!(expected.len(), n);
        let h = aircraft("A320");
        let mut options = psm_flight_options_default();
        options.lto = lto;
        let mut mass = vec![0.0; n];
        let mut fuel_flow = vec![0.0; n];
        let mut burned = vec![0.0; n];
        let mut ld = vec![0.0; n];
        let mut mach = vec![0.0; n];
        let mut roc = vec![0.0; n];
        let mut status = vec![99u32; n];
        let mut bad = vec![99u32; n];
        let mut phase = vec![99u32; n];
        let mut limits = vec![99u32; n];
        let mut out = empty_output();
        out.mass_kg = mass.as_mut_ptr();
        out.fuel_flow_kg_s = fuel_flow.as_mut_ptr();
        out.fuel_burned_kg = burned.as_mut_ptr();
        out.lift_to_drag = ld.as_mut_ptr();
        out.mach = mach.as_mut_ptr();
        out.rate_of_climb_m_s = roc.as_mut_ptr();
        out.point_status = status.as_mut_ptr();
        out.bad_data = bad.as_mut_ptr();
        out.phase = phase.as_mut_ptr();
        out.limit_flags = limits.as_mut_ptr();
        let mut sum = empty_summary();
        let inp = input(&c);
        // SAFETY: columns of n values.
        let st =
            unsafe { psm_flight_run(h, &options, SAMPLE_INITIAL_MASS_KG, n, &inp, &out, &mut sum) };
        assert_eq!(st, PsmStatus::PsmOk, "{}", message());
        let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
        let mut phases_seen = [false; 7];
        for (i, e) in expected.iter().enumerate() {
            assert!(
                same(mass[i], e.mass_kg),
                "row {i}: {} vs {}",
                mass[i],
                e.mass_kg
            );
            assert!(same(fuel_flow[i], e.fuel_flow_kg_s), "row {i}");
            assert!(same(burned[i], e.fuel_burned_kg), "row {i}");
            assert!(same(ld[i], e.lift_to_drag), "row {i}");
            assert!(same(mach[i], e.mach), "row {i}");
            assert!(same(roc[i], e.rate_of_climb_m_s), "row {i}");
            assert_eq!(phase[i] as usize, e.phase.index(), "row {i}");
            assert_eq!(limits[i], e.limits.bits());
            let (k, b) = match e.status.kind {
                StatusKind::Ok => (PsmFlightPointStatus::Computed, 0),
                StatusKind::Lto(_) => (PsmFlightPointStatus::Lto, 0),
                StatusKind::Ground => (PsmFlightPointStatus::Ground, 0),
                StatusKind::Filtered => (PsmFlightPointStatus::Filtered, 0),
                StatusKind::Bridged(b) => (
                    PsmFlightPointStatus::Bridged,
                    BadData::ALL.iter().position(|x| *x == b).unwrap() as u32 + 1,
                ),
            };
            assert_eq!((status[i], bad[i]), (k as u32, b), "row {i}");
            phases_seen[phase[i] as usize] = true;
        }
        // A whole flight: ground, take-off, climb, cruise, descent, approach.
        assert!(phases_seen[..6].iter().all(|&x| x), "{phases_seen:?}");
        assert_eq!(sum.points, summary.points);
        assert_eq!(sum.trip_fuel_kg, summary.trip_fuel_kg);
        assert_eq!(sum.final_mass_kg, summary.final_mass_kg);
        assert_eq!(sum.initial_mass_kg, SAMPLE_INITIAL_MASS_KG);
        assert_eq!(sum.duration_s, summary.duration_s);
        assert_eq!(sum.points_computed, summary.points_computed);
        assert_eq!(sum.points_lto, summary.points_lto);
        assert_eq!(sum.points_bridged, summary.points_bridged);
        assert_eq!(sum.points_spike_unchecked, summary.points_spike_unchecked);
        assert_eq!(sum.lto_added_fuel_kg, summary.lto_added_fuel_kg);
        assert!(same(
            sum.cruise_mean_lift_to_drag,
            summary.cruise_mean_lift_to_drag
        ));
        for p in Phase::ALL {
            let (f, t) = summary
                .phases
                .get(p.name())
                .map_or((0.0, 0.0), |x| (x.fuel_kg, x.time_s));
            assert_eq!(sum.phase_fuel_kg[p.index()], f, "{p}");
            assert_eq!(sum.phase_time_s[p.index()], t, "{p}");
        }
        // Every kilogram is in a phase; the last row's mass is the final mass.
        let phase_total: f64 = sum.phase_fuel_kg.iter().sum();
        assert!((phase_total - sum.trip_fuel_kg).abs() < 1e-6 * sum.trip_fuel_kg);
        assert!(
            (sum.trip_fuel_kg - (SAMPLE_INITIAL_MASS_KG - mass[n - 1])).abs()
                <= sum.lto_added_fuel_kg + 1e-9
        );
        // An A320 on a 1 h 51 min trip burns 3-6 t; cruise L/D 15-19 (Table 2 optimum 17.9).
        assert!(
            (3_000.0..6_000.0).contains(&sum.trip_fuel_kg),
            "{}",
            sum.trip_fuel_kg
        );
        assert!((15.0..19.0).contains(&sum.cruise_mean_lift_to_drag));
        free(h);
    }
}

#[test]
fn bad_rows_are_bridged_with_their_reason() {
    let s = samples();
    let mut c = columns(&s[..2000]);
    let n = c.time.len();
    c.mach[1500] = f64::NAN;
    c.fl[1600] = 900.0;
    c.temp[1700] = 20.0;
    c.time[1800] = c.time[1799]; // duplicate time
    let h = aircraft("A320");
    let mut status = vec![0u32; n];
    let mut bad = vec![0u32; n];
    let mut mass = vec![0.0; n];
    let mut out = empty_output();
    out.point_status = status.as_mut_ptr();
    out.bad_data = bad.as_mut_ptr();
    out.mass_kg = mass.as_mut_ptr();
    let mut sum = empty_summary();
    // SAFETY: columns of n values.
    let st = unsafe {
        psm_flight_run(
            h,
            &psm_flight_options_default(),
            SAMPLE_INITIAL_MASS_KG,
            n,
            &input(&c),
            &out,
            &mut sum,
        )
    };
    assert_eq!(st, PsmStatus::PsmOk, "{}", message());
    let bridged = PsmFlightPointStatus::Bridged as u32;
    assert_eq!(
        (status[1500], bad[1500]),
        (bridged, PsmBadData::InvalidSpeed as u32)
    );
    assert_eq!(
        (status[1600], bad[1600]),
        (bridged, PsmBadData::InvalidAltitude as u32)
    );
    assert_eq!(
        (status[1700], bad[1700]),
        (bridged, PsmBadData::InvalidTemperature as u32)
    );
    assert_eq!(
        (status[1800], bad[1800]),
        (bridged, PsmBadData::DuplicateTime as u32)
    );
    // The summary's counts by reason are the rows' reasons.
    for (k, count) in sum.bridged_by_reason.iter().enumerate().skip(1) {
        let rows = bad.iter().filter(|&&b| b as usize == k).count() as u64;
        assert_eq!(*count, rows, "reason {k}");
    }
    assert_eq!(sum.bridged_by_reason[0], 0);
    assert!(sum.bridged_by_reason[PsmBadData::DuplicateTime as usize] >= 1);
    assert!(sum.points_bridged >= 4);
    // The bridged rows get masses between their neighbours', never above.
    for i in [1500, 1600, 1700] {
        assert!(mass[i] <= mass[i - 1] && mass[i] >= mass[i + 1], "row {i}");
    }
    free(h);
}

#[test]
fn codes_are_the_cores_names() {
    let h = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../include/psmodel.h"))
        .unwrap();
    for p in Phase::ALL {
        let line = format!("PSM_PHASE_{} = {},", p.name().to_uppercase(), p.index());
        assert!(h.contains(&line), "{line}");
    }
    for (i, b) in BadData::ALL.iter().enumerate() {
        let line = format!("PSM_BAD_DATA_{} = {},", b.name().to_uppercase(), i + 1);
        assert!(h.contains(&line), "{line}");
    }
}

#[test]
fn warnings_reach_the_summary() {
    let s = samples();
    let c = columns(&s[..300]);
    let h = aircraft("A320");
    let mut sum = empty_summary();
    // SAFETY: columns of 300 values.
    let st = unsafe {
        psm_flight_run(
            h,
            &psm_flight_options_default(),
            80_000.0,
            300,
            &input(&c),
            &empty_output(),
            &mut sum,
        )
    };
    assert_eq!(st, PsmStatus::PsmOk);
    let text = text(sum.warnings.as_ptr());
    assert!(sum.warning_count >= 1, "{text}");
    assert!(
        text.contains("initial mass 80000 kg is above the MTOM"),
        "{text}"
    );
    assert_eq!(
        text.matches("; ").count() as u64,
        sum.warning_count - 1,
        "{text}"
    );
    free(h);
}

#[test]
fn bad_arguments_are_statuses_and_write_nothing() {
    let s = samples();
    let c = columns(&s[..100]);
    let n = 100;
    let h = aircraft("A320");
    let o = psm_flight_options_default();
    let base = input(&c);
    let mut mass = vec![-7.0; n];
    let mut out = empty_output();
    out.mass_kg = mass.as_mut_ptr();
    let extra = vec![1.0; n];
    let cases: Vec<(PsmFlightInput, PsmStatus, &str)> = vec![
        (
            PsmFlightInput {
                time_s: null(),
                ..base
            },
            PsmStatus::PsmErrNullPointer,
            "input->time_s is NULL",
        ),
        (
            PsmFlightInput {
                flight_level: null(),
                ..base
            },
            PsmStatus::PsmErrNullPointer,
            "input->flight_level is NULL",
        ),
        (
            PsmFlightInput {
                mach: null(),
                ..base
            },
            PsmStatus::PsmErrInvalidArgument,
            "exactly one speed column",
        ),
        (
            PsmFlightInput {
                true_airspeed_m_s: extra.as_ptr(),
                ..base
            },
            PsmStatus::PsmErrInvalidArgument,
            "(2 are)",
        ),
        (
            PsmFlightInput {
                isa_deviation_k: extra.as_ptr(),
                ..base
            },
            PsmStatus::PsmErrInvalidArgument,
            "at most one temperature column",
        ),
        (
            PsmFlightInput {
                rate_of_climb_m_s: extra.as_ptr(),
                vertical_rate_ft_min: extra.as_ptr(),
                ..base
            },
            PsmStatus::PsmErrInvalidArgument,
            "vertical-speed",
        ),
        (
            PsmFlightInput {
                wind_from_deg: null(),
                ..base
            },
            PsmStatus::PsmErrInvalidArgument,
            "must be given together",
        ),
        (
            PsmFlightInput {
                mach: null(),
                groundspeed_m_s: extra.as_ptr(),
                track_deg: null(),
                ..base
            },
            PsmStatus::PsmErrInvalidArgument,
            "needs input->track_deg",
        ),
    ];
    let mut sum = empty_summary();
    for (inp, expected, part) in cases {
        // SAFETY: columns of n values.
        let st = unsafe { psm_flight_run(h, &o, 65_000.0, n, &inp, &out, &mut sum) };
        assert_failed(st, expected, &["psm_flight_run", part]);
        assert!(mass.iter().all(|&m| m == -7.0), "{part}: written");
        assert_eq!(sum.points, 0, "{part}: summary written");
    }
    let bad_options: Vec<(PsmFlightOptions, PsmStatus, &str)> = vec![
        (
            PsmFlightOptions { lto: 2, ..o },
            PsmStatus::PsmErrInvalidArgument,
            "options.lto = 2",
        ),
        (
            PsmFlightOptions { taxi_fuel: 5, ..o },
            PsmStatus::PsmErrInvalidArgument,
            "options.taxi_fuel = 5",
        ),
        (
            PsmFlightOptions {
                filter_envelope: 3,
                ..o
            },
            PsmStatus::PsmErrInvalidArgument,
            "filter_envelope = 3",
        ),
        (
            PsmFlightOptions { reserved: 1, ..o },
            PsmStatus::PsmErrInvalidArgument,
            "reserved",
        ),
        (
            PsmFlightOptions {
                smoothing_window_s: -1.0,
                ..o
            },
            PsmStatus::PsmErrOutOfRange,
            "smoothing_window_s = -1",
        ),
        (
            PsmFlightOptions {
                model: PsmOptions {
                    deterioration_factor: 0.1,
                    ..o.model
                },
                ..o
            },
            PsmStatus::PsmErrOutOfRange,
            "deterioration_factor = 0.1",
        ),
    ];
    for (opt, expected, part) in bad_options {
        // SAFETY: columns of n values.
        let st = unsafe { psm_flight_run(h, &opt, 65_000.0, n, &base, &out, &mut sum) };
        assert_failed(st, expected, &[part]);
        assert!(mass.iter().all(|&m| m == -7.0));
    }
    // SAFETY: NULL and bad scalars are what is tested.
    unsafe {
        let st = psm_flight_run(h, &o, f64::NAN, n, &base, &out, &mut sum);
        assert_failed(st, PsmStatus::PsmErrOutOfRange, &["initial_mass_kg = NaN"]);
        let st = psm_flight_run(null(), &o, 65_000.0, n, &base, &out, &mut sum);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["aircraft is NULL"]);
        let st = psm_flight_run(h, null(), 65_000.0, n, &base, &out, &mut sum);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["options is NULL"]);
        let st = psm_flight_run(h, &o, 65_000.0, n, null(), &out, &mut sum);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["input is NULL"]);
        let st = psm_flight_run(h, &o, 65_000.0, n, &base, null(), &mut sum);
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["output is NULL"]);
        let st = psm_flight_run(h, &o, 65_000.0, n, &base, &out, null_mut());
        assert_failed(st, PsmStatus::PsmErrNullPointer, &["summary is NULL"]);
    }
    assert!(mass.iter().all(|&m| m == -7.0));
    // Zero rows: a valid, empty flight.
    // SAFETY: zero-length columns.
    let st = unsafe { psm_flight_run(h, &o, 65_000.0, 0, &base, &out, &mut sum) };
    assert_eq!(st, PsmStatus::PsmOk);
    assert_eq!((sum.points, sum.trip_fuel_kg), (0, 0.0));
    free(h);
}

#[test]
fn default_flight_options_are_the_cores() {
    let o = psm_flight_options_default();
    let d = TrajectoryOptions::default();
    assert_eq!(o.smoothing_window_s, d.smoothing_window_s);
    assert_eq!(o.smoothing_window_s, 30.0);
    assert_eq!(
        (o.lto, o.filter_envelope, o.taxi_fuel, o.reserved),
        (0, 0, 0, 0)
    );
    assert_eq!(o.model, psm_options_default());
}

#[test]
fn gap_and_spike_unchecked_bits_and_count_are_the_cores() {
    // Cruise every 10 s, 0–600 s, two rows alone at 1000 and 1010 s, then 2000–2600 s.
    // The spike window (±45 s at 10 s) holds 4 neighbours beside every row but the two
    // alone, which have 1: those are spike_unchecked; 1000 and 2000 follow gaps.
    let times: Vec<f64> = (0..=60)
        .map(|k| 10.0 * f64::from(k))
        .chain([1000.0, 1010.0])
        .chain((200..=260).map(|k| 10.0 * f64::from(k)))
        .collect();
    let n = times.len();
    let fl = vec![350.0; n];
    let tas = vec![230.0; n];
    let samples: Vec<Sample> = times
        .iter()
        .map(|&t| Sample::new(t, 350.0, Speed::TrueAirspeed(230.0)))
        .collect();
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let (expected, summary) =
        run_trajectory(a320, 66_000.0, samples, TrajectoryOptions::default()).unwrap();
    let h = aircraft("A320");
    // SAFETY: all-NULL is a valid PsmFlightInput.
    let mut inp: PsmFlightInput = unsafe { std::mem::zeroed() };
    inp.time_s = times.as_ptr();
    inp.flight_level = fl.as_ptr();
    inp.true_airspeed_m_s = tas.as_ptr();
    let (mut gap, mut unchecked) = (vec![99u32; n], vec![99u32; n]);
    let mut out = empty_output();
    out.after_gap = gap.as_mut_ptr();
    out.spike_unchecked = unchecked.as_mut_ptr();
    let mut sum = empty_summary();
    // SAFETY: columns of n values.
    let st = unsafe {
        psm_flight_run(
            h,
            &psm_flight_options_default(),
            66_000.0,
            n,
            &inp,
            &out,
            &mut sum,
        )
    };
    assert_eq!(st, PsmStatus::PsmOk, "{}", message());
    for (i, e) in expected.iter().enumerate() {
        assert_eq!(gap[i], u32::from(e.status.after_gap), "row {i}");
        assert_eq!(unchecked[i], u32::from(e.status.spike_unchecked), "row {i}");
    }
    let rows = |c: &[u32]| (0..n).filter(|&i| c[i] == 1).collect::<Vec<_>>();
    assert_eq!(rows(&gap), vec![61, 63]);
    assert_eq!(rows(&unchecked), vec![61, 62]);
    assert!(gap.iter().chain(&unchecked).all(|&b| b <= 1));
    assert_eq!(sum.points_spike_unchecked, 2);
    assert_eq!(sum.points_spike_unchecked, summary.points_spike_unchecked);
    assert_eq!(sum.points_bridged, 0);
    let text = text(sum.warnings.as_ptr());
    assert!(
        text.contains("2 points could not be checked for spikes"),
        "{text}"
    );
    free(h);
}

#[test]
fn a_record_of_two_flights_is_reported_flight_by_flight() {
    // The sample flight twice, an hour apart on the ground: two flights, each the
    // sample's own numbers, the rows numbered 1 and 2, and the on-ground flag read.
    let one = samples();
    let end = one.last().unwrap().time_s;
    let mut two = one.clone();
    two.extend(one.iter().map(|x| Sample {
        time_s: x.time_s + (end - one[0].time_s) + 3600.0,
        ..*x
    }));
    let c = columns(&two);
    let n = two.len();
    let mut on_ground = vec![2u8; n];
    on_ground[100] = 1; // taxi-out row flagged: ground anyway
    let mut inp = input(&c);
    inp.on_ground = on_ground.as_ptr();
    let h = aircraft("A320");
    let mut flight = vec![0u32; n];
    let mut mass = vec![0.0; n];
    let mut out = empty_output();
    out.mass_kg = mass.as_mut_ptr();
    let mut sum = empty_summary();
    let mut flights: [PsmRecordFlight; 3] = unsafe { std::mem::zeroed() };
    let mut count = 0usize;
    let opts = psm_flight_options_default();
    // SAFETY: columns of n values, room for n outputs and 3 flights.
    let st = unsafe {
        psm_flight_run_flights(
            h,
            &opts,
            SAMPLE_INITIAL_MASS_KG,
            n,
            &inp,
            &out,
            flight.as_mut_ptr(),
            &mut sum,
            flights.as_mut_ptr(),
            3,
            &mut count,
        )
    };
    assert_eq!(st, PsmStatus::PsmOk);
    assert_eq!(count, 2);
    let (_, core) = run_trajectory(
        a320(),
        SAMPLE_INITIAL_MASS_KG,
        one.clone(),
        TrajectoryOptions::default(),
    )
    .unwrap();
    for (k, f) in flights[..2].iter().enumerate() {
        assert_eq!(f.flight, k as u32 + 1);
        assert!((f.trip_fuel_kg - core.trip_fuel_kg).abs() < 1e-6 * core.trip_fuel_kg);
        assert_eq!(f.initial_mass_kg, SAMPLE_INITIAL_MASS_KG);
        let phases: f64 = f.phase_fuel_kg.iter().sum();
        assert!((phases - f.trip_fuel_kg).abs() < 1e-6);
    }
    assert_eq!(flights[1].start_reason, PsmFlightStart::GroundStop as u32);
    assert!((sum.trip_fuel_kg - 2.0 * core.trip_fuel_kg).abs() < 1e-5 * core.trip_fuel_kg);
    assert!(flight[..one.len()].iter().all(|f| *f == 1));
    assert_eq!(flight[n - 1], 2);
    // The count alone, with no room for flights.
    let mut count = 0usize;
    // SAFETY: as above, no flights wanted.
    let st = unsafe {
        psm_flight_run_flights(
            h,
            &opts,
            SAMPLE_INITIAL_MASS_KG,
            n,
            &inp,
            &empty_output(),
            null_mut(),
            &mut sum,
            null_mut(),
            0,
            &mut count,
        )
    };
    assert_eq!((st, count), (PsmStatus::PsmOk, 2));
    // A capacity without room is a NULL-pointer error.
    // SAFETY: as above.
    let st = unsafe {
        psm_flight_run_flights(
            h,
            &opts,
            SAMPLE_INITIAL_MASS_KG,
            n,
            &inp,
            &empty_output(),
            null_mut(),
            &mut sum,
            null_mut(),
            2,
            &mut count,
        )
    };
    assert_eq!(st, PsmStatus::PsmErrNullPointer);
    free(h);
}

fn a320() -> &'static psmodel::Aircraft {
    AircraftDatabase::embedded().get("A320").unwrap()
}

/// Runs `psm_flight_run` on columns and returns the status.
fn run(
    inp: &PsmFlightInput,
    out: &PsmFlightOutput,
    n: usize,
    sum: &mut PsmFlightSummary,
) -> PsmStatus {
    let h = aircraft("A320");
    // SAFETY: the callers' columns hold n values.
    let st = unsafe {
        psm_flight_run(
            h,
            &psm_flight_options_default(),
            SAMPLE_INITIAL_MASS_KG,
            n,
            inp,
            out,
            sum,
        )
    };
    free(h);
    st
}

#[test]
fn wind_components_are_the_wind_they_stand_for() {
    // The sample's wind as east/north components (u = −s·sin θ, v = −s·cos θ for a
    // wind from θ): the C call equals the core run on the wind those components give
    // (`wind_from_components`) bit for bit, and the speed/direction run to rounding.
    let s = samples();
    let n = s.len();
    let c = columns(&s);
    let rad = |d: f64| d.to_radians();
    let u: Vec<f64> = (0..n)
        .map(|i| -c.wind[i] * rad(c.wind_from[i]).sin())
        .collect();
    let v: Vec<f64> = (0..n)
        .map(|i| -c.wind[i] * rad(c.wind_from[i]).cos())
        .collect();
    let via: Vec<Sample> = s
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let (speed_m_s, from_deg) = psmodel::kinematics::wind_from_components(u[i], v[i]);
            Sample {
                wind: Some(psmodel::trajectory::Wind {
                    speed_m_s,
                    from_deg,
                }),
                ..*x
            }
        })
        .collect();
    let (expected, _) = run_trajectory(
        a320(),
        SAMPLE_INITIAL_MASS_KG,
        via,
        TrajectoryOptions::default(),
    )
    .unwrap();
    let mut inp = input(&c);
    inp.wind_speed_m_s = null();
    inp.wind_from_deg = null();
    inp.wind_u_m_s = u.as_ptr();
    inp.wind_v_m_s = v.as_ptr();
    let (mut tail, mut burned) = (vec![0.0; n], vec![0.0; n]);
    let mut out = empty_output();
    out.tailwind_m_s = tail.as_mut_ptr();
    out.fuel_burned_kg = burned.as_mut_ptr();
    let mut sum = empty_summary();
    assert_eq!(
        run(&inp, &out, n, &mut sum),
        PsmStatus::PsmOk,
        "{}",
        message()
    );
    let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
    for (i, e) in expected.iter().enumerate() {
        assert!(same(tail[i], e.tailwind_m_s), "row {i}");
        assert!(same(burned[i], e.fuel_burned_kg), "row {i}");
    }
    // Against the speed/direction columns: the same wind to rounding (the sample's
    // winds reach 40 m/s; a tail wind matters, so it must not be ignored).
    let (mut tail_polar, mut burned_polar) = (vec![0.0; n], vec![0.0; n]);
    let mut out_polar = empty_output();
    out_polar.tailwind_m_s = tail_polar.as_mut_ptr();
    out_polar.fuel_burned_kg = burned_polar.as_mut_ptr();
    let mut sum_polar = empty_summary();
    assert_eq!(
        run(&input(&c), &out_polar, n, &mut sum_polar),
        PsmStatus::PsmOk
    );
    let max_tail = tail_polar
        .iter()
        .fold(0.0f64, |m, t| if t.is_nan() { m } else { m.max(t.abs()) });
    assert!(max_tail > 5.0, "{max_tail}");
    for i in 0..n {
        assert!(
            (tail[i] - tail_polar[i]).abs() < 1e-9 || (tail[i].is_nan() && tail_polar[i].is_nan()),
            "row {i}: {} vs {}",
            tail[i],
            tail_polar[i]
        );
    }
    assert!((sum.trip_fuel_kg - sum_polar.trip_fuel_kg).abs() < 1e-9 * sum.trip_fuel_kg);
    // One component alone, or both pairs: argument errors naming the columns.
    let mut half = inp;
    half.wind_v_m_s = null();
    assert_eq!(
        run(&half, &out, n, &mut sum),
        PsmStatus::PsmErrInvalidArgument
    );
    assert!(
        message().contains("input->wind_u_m_s and input->wind_v_m_s"),
        "{}",
        message()
    );
    let mut both = inp;
    both.wind_speed_m_s = c.wind.as_ptr();
    both.wind_from_deg = c.wind_from.as_ptr();
    assert_eq!(
        run(&both, &out, n, &mut sum),
        PsmStatus::PsmErrInvalidArgument
    );
    assert!(message().contains("at most one wind pair"), "{}", message());
}

/// The header's number for `PSM_<PREFIX>_<NAME>` (the enums' names are the core's).
fn header_code(prefix: &str, name: &str) -> u32 {
    let h = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../include/psmodel.h"))
        .unwrap();
    let key = format!("PSM_{prefix}_{} = ", name.to_uppercase());
    let at = h
        .find(&key)
        .unwrap_or_else(|| panic!("{key} not in the header"))
        + key.len();
    h[at..].split(',').next().unwrap().trim().parse().unwrap()
}

#[test]
fn row_details_and_their_counts_are_the_cores() {
    // The sample twice with a ground stop, at a low mass (0.31 MTOM: the mass floor of
    // 0.3 MTOM is reached in the first flight), with lto, a 400-s hole in the first
    // cruise (a long interval), bad rows, and the on-ground flag on the second taxi-out.
    let one = samples();
    let end = one.last().unwrap().time_s;
    let mut two: Vec<Sample> = one[..3000].iter().chain(&one[3400..]).copied().collect();
    let k = two.len();
    two.extend(one.iter().map(|x| Sample {
        time_s: x.time_s + (end - one[0].time_s) + 3600.0,
        on_ground: Some(false),
        ..*x
    }));
    for x in &mut two[k..k + 200] {
        x.on_ground = Some(true);
    }
    two[1500].speed = Speed::Mach(f64::NAN);
    two[1600].flight_level = 900.0;
    two[1800].time_s = two[1799].time_s;
    two[2500].time_s = two[2499].time_s - 5.0;
    let n = two.len();
    let mass = 0.31 * a320().mtom_kg;
    let options = TrajectoryOptions {
        lto: true,
        ..TrajectoryOptions::default()
    };
    let (expected, core) = run_trajectory(a320(), mass, two.iter().copied(), options).unwrap();
    let c = columns(&two);
    let mut inp = input(&c);
    let flags: Vec<u8> = two
        .iter()
        .map(|x| x.on_ground.map_or(2, u8::from))
        .collect();
    inp.on_ground = flags.as_ptr();
    let u = |_: ()| vec![99u32; n];
    let f = |_: ()| vec![-1.0f64; n];
    let (mut lto, mut long, mut floor, mut ground, mut new, mut context) =
        (u(()), u(()), u(()), u(()), u(()), u(()));
    let (mut value, mut reference, mut bound) = (f(()), f(()), f(()));
    let mut out = empty_output();
    out.lto_mode = lto.as_mut_ptr();
    out.long_interval = long.as_mut_ptr();
    out.mass_floor = floor.as_mut_ptr();
    out.ground_reason = ground.as_mut_ptr();
    out.new_flight = new.as_mut_ptr();
    out.bad_data_context = context.as_mut_ptr();
    out.bad_data_value = value.as_mut_ptr();
    out.bad_data_reference = reference.as_mut_ptr();
    out.bad_data_bound = bound.as_mut_ptr();
    let mut sum = empty_summary();
    let mut opts = psm_flight_options_default();
    opts.lto = 1;
    let h = aircraft("A320");
    let mut count = 0usize;
    // SAFETY: columns of n values; no flights wanted.
    let st = unsafe {
        psm_flight_run_flights(
            h,
            &opts,
            mass,
            n,
            &inp,
            &out,
            null_mut(),
            &mut sum,
            null_mut(),
            0,
            &mut count,
        )
    };
    free(h);
    assert_eq!(st, PsmStatus::PsmOk, "{}", message());
    assert_eq!(count, 2);
    let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
    let mut seen = std::collections::BTreeSet::new();
    for (i, e) in expected.iter().enumerate() {
        let s = &e.status;
        let mode = match s.kind {
            StatusKind::Lto(token) => header_code("LTO_MODE_KIND", token),
            _ => 0,
        };
        assert_eq!(lto[i], mode, "row {i}: {s}");
        assert_eq!(long[i], u32::from(s.long_interval), "row {i}");
        assert_eq!(floor[i], u32::from(s.mass_floor), "row {i}");
        assert_eq!(new[i], u32::from(s.new_flight), "row {i}");
        let g = s.ground.map_or(0, |g| {
            header_code("GROUND_REASON", g.name().trim_start_matches("ground_"))
        });
        assert_eq!(ground[i], g, "row {i}: {s}");
        use psmodel::trajectory::status::Context as C;
        let n = f64::NAN;
        let (name, v, r, b) = match s.detail.map(|d| (d.value, d.context)) {
            None => ("none", n, n, n),
            Some((v, C::Allowed(_))) => ("allowed", v, n, n),
            Some((v, C::Repeated)) => ("repeated", v, n, n),
            Some((v, C::BeforePrevious(t))) => ("before_previous", v, t, n),
            Some((v, C::AfterNext(t))) => ("after_next", v, t, n),
            Some((v, C::Spike { fit, allowed })) => ("spike", v, fit, allowed),
            Some((v, C::Range(lo, hi))) => ("range", v, lo, hi),
            Some((v, C::Burst { from, dt_s })) => ("burst", v, from, dt_s),
        };
        assert_eq!(
            context[i],
            header_code("BAD_DATA_CONTEXT", name),
            "row {i}: {s}"
        );
        assert!(
            same(value[i], v) && same(reference[i], r) && same(bound[i], b),
            "row {i}"
        );
        for (on, what) in [
            (mode > 0, "lto"),
            (s.long_interval, "long_interval"),
            (s.mass_floor, "mass_floor"),
            (s.new_flight, "new_flight"),
            (g > 0, "ground_reason"),
        ] {
            if on {
                seen.insert(what.to_string());
            }
        }
        seen.insert(name.to_string());
    }
    // Every column was exercised (a test of all-zero columns could not fail).
    for what in [
        "lto",
        "long_interval",
        "mass_floor",
        "new_flight",
        "ground_reason",
        "repeated",
    ] {
        assert!(seen.contains(what), "no row with {what}: {seen:?}");
    }
    // The NaN Mach and FL 900 rows: outside a fixed or a type's range.
    assert!(
        seen.contains("allowed") || seen.contains("range"),
        "{seen:?}"
    );
    assert_eq!(sum.long_intervals, core.long_intervals);
    assert_eq!(sum.points_at_mass_floor, core.points_at_mass_floor);
    assert_eq!(
        sum.long_intervals,
        long.iter().map(|&x| u64::from(x)).sum::<u64>()
    );
    assert_eq!(
        sum.points_at_mass_floor,
        floor.iter().map(|&x| u64::from(x)).sum::<u64>()
    );
    assert!(sum.points_at_mass_floor > 0 && sum.long_intervals > 0);
    for g in psmodel::trajectory::GroundReason::ALL {
        let code = header_code("GROUND_REASON", g.name().trim_start_matches("ground_"));
        assert_eq!(
            sum.ground_by_reason[code as usize],
            core.ground_counts[g as usize]
        );
        let rows = ground.iter().filter(|&&x| x == code).count() as u64;
        assert_eq!(sum.ground_by_reason[code as usize], rows, "{}", g.name());
    }
    assert_eq!(sum.ground_by_reason[0], 0);
}
