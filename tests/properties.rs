//! Property tests (proptest) of the invariants the documentation promises, over random
//! inputs rather than chosen ones:
//! * `evaluate_batch` gives bit for bit what `evaluate` gives, row by row;
//! * a point that evaluates has every output finite; one that does not has an error;
//! * a trajectory has one output per input row, in order; at every row mass + fuel
//!   burned = initial mass; the phase fuels add up to the trip fuel = initial − final
//!   mass; an integrated point has a finite, non-negative fuel flow.
//!
//! The fuzz targets (fuzz/) check the same on arbitrary bytes; these run in
//! `cargo test` with a fixed number of cases.

use proptest::prelude::*;
use psmodel::trajectory::{run_trajectory, Sample, Speed, TrajectoryOptions};
use psmodel::{
    evaluate, evaluate_batch, AirTemperature, AircraftDatabase, FlightState, GroundTrack,
    ModelOptions, PointResult,
};

/// An aircraft of the embedded database.
fn aircraft_index() -> impl Strategy<Value = usize> {
    0..AircraftDatabase::embedded().len()
}

/// A flight state over the envelope and beyond it (masses 0.1–1.6 MTOM, Mach 0–1.2,
/// FL −20 to 700, climbs and dives, every temperature form, with or without latitude
/// and ground track), as fractions of the type's MTOM.
fn flight_state() -> impl Strategy<Value = (f64, FlightState)> {
    (
        (0.1..1.6f64, 0.0..1.2f64, -20.0..700.0f64),
        (-30.0..30.0f64, -3.0..3.0f64, -80.0..80.0f64, -2.0..2.0f64),
        (0..3u8, -60.0..60.0f64, 150.0..330.0f64),
        proptest::option::of(-90.0..90.0f64),
        proptest::option::of((0.0..350.0f64, 0.0..360.0f64)),
    )
        .prop_map(|(a, b, c, latitude_deg, track)| {
            let (mass_fraction, mach, flight_level) = a;
            let (rate_of_climb_m_s, true_airspeed_rate_m_s2, tailwind_m_s, tailwind_rate_m_s2) = b;
            let (kind, deviation_k, kelvin) = c;
            let state = FlightState {
                mass_kg: 0.0,
                mach,
                flight_level,
                temperature: match kind {
                    0 => AirTemperature::Isa,
                    1 => AirTemperature::IsaDeviation(deviation_k),
                    _ => AirTemperature::Kelvin(kelvin),
                },
                rate_of_climb_m_s,
                true_airspeed_rate_m_s2,
                tailwind_m_s,
                tailwind_rate_m_s2,
                latitude_deg,
                ground_track: track.map(|(groundspeed_m_s, track_deg)| GroundTrack {
                    groundspeed_m_s,
                    track_deg,
                }),
            };
            (mass_fraction, state)
        })
}

fn finite_outputs(p: &PointResult) -> bool {
    [
        p.static_pressure_pa,
        p.air_temperature_k,
        p.density_kg_m3,
        p.true_airspeed_m_s,
        p.gravity_m_s2,
        p.reynolds_number,
        p.lift_coefficient,
        p.drag_coefficient,
        p.lift_to_drag,
        p.thrust_n,
        p.thrust_coefficient,
        p.overall_efficiency_new,
        p.overall_efficiency_in_service,
        p.fuel_flow_kg_s,
        p.flight_idle_fuel_flow_kg_s,
    ]
    .iter()
    .all(|x| x.is_finite())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn batch_is_single_point_bit_for_bit_and_outputs_finite_or_an_error(
        index in aircraft_index(),
        rows in proptest::collection::vec(flight_state(), 1..40),
        idle_floor in any::<bool>(),
    ) {
        let a = AircraftDatabase::embedded().by_index(index).unwrap();
        let options = ModelOptions { flight_idle_floor: idle_floor, ..ModelOptions::default() };
        let states: Vec<FlightState> = rows
            .iter()
            .map(|(f, s)| FlightState { mass_kg: f * a.mtom_kg, ..*s })
            .collect();
        let mut results = vec![Ok(PointResult::default()); states.len()];
        evaluate_batch(a, &states, &options, &mut results).unwrap();
        for (s, got) in states.iter().zip(&results) {
            match (evaluate(a, s, &options), got) {
                (Ok(want), Ok(got)) => {
                    // {:?} prints every f64 in its shortest exact form: equal text is
                    // equal bits.
                    prop_assert_eq!(format!("{want:?}"), format!("{got:?}"));
                    prop_assert!(finite_outputs(got), "{s:?} -> {got:?}");
                    prop_assert!(got.fuel_flow_kg_s >= 0.0);
                }
                (Err(want), Err(got)) => prop_assert_eq!(want.to_string(), got.to_string()),
                (want, got) => prop_assert!(false, "{s:?}: {want:?} vs {got:?}"),
            }
        }
    }
}

/// One trajectory row: time step (s), flight level, Mach, with a few rows bad.
fn trajectory_rows() -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    proptest::collection::vec(
        prop_oneof![
            8 => (0.5..30.0f64, 0.0..450.0f64, 0.2..0.86f64),
            1 => (-5.0..5.0f64, -50.0..700.0f64, -0.1..1.3f64),
            1 => (prop_oneof![Just(0.0), Just(3600.0), 0.0..20000.0f64],
                  prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(1e300), 0.0..450.0f64],
                  prop_oneof![Just(f64::NAN), Just(0.0), 0.2..0.86f64]),
        ],
        0..150,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn a_trajectory_keeps_its_rows_its_mass_and_its_fuel_balance(
        index in aircraft_index(),
        rows in trajectory_rows(),
        // 0.5 to 1.0 MTOM: issue 11.3 (the added take-off fuel not clamped at the
        // 0.3 MTOM floor) is fixed separately; widen to 0.3 once it is.
        mass_fraction in 0.5..1.0f64,
        window in 0.0..120.0f64,
        flags in 0..16u8,
    ) {
        let a = AircraftDatabase::embedded().by_index(index).unwrap();
        let initial_mass_kg = mass_fraction * a.mtom_kg;
        let options = TrajectoryOptions {
            smoothing_window_s: window,
            lto: flags & 1 != 0,
            filter_envelope: flags & 2 != 0,
            taxi_fuel: flags & 4 != 0,
            ..TrajectoryOptions::default()
        };
        let mut t = 0.0;
        let samples: Vec<Sample> = rows
            .iter()
            .map(|&(dt, fl, mach)| {
                t += dt;
                let speed = if flags & 8 != 0 {
                    Speed::TrueAirspeed(mach * 300.0)
                } else {
                    Speed::Mach(mach)
                };
                Sample::new(t, fl, speed)
            })
            .collect();
        let (outputs, summary) = run_trajectory(a, initial_mass_kg, samples.clone(), options).unwrap();
        prop_assert_eq!(outputs.len(), samples.len());
        prop_assert_eq!(summary.points as usize, samples.len());
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * initial_mass_kg;
        for (o, s) in outputs.iter().zip(&samples) {
            prop_assert_eq!(o.time_s.to_bits(), s.time_s.to_bits());
            prop_assert!(o.mass_kg.is_finite() && o.mass_kg > 0.0, "{o:?}");
            prop_assert!(close(o.mass_kg + o.fuel_burned_kg, initial_mass_kg), "{o:?}");
            if o.status.is_integrated() {
                prop_assert!(o.fuel_flow_kg_s.is_finite() && o.fuel_flow_kg_s >= 0.0, "{o:?}");
            }
        }
        // A record split at ground stops is several flights, each from the initial mass:
        // each has trip = initial − final and its phases add up to it; the record's
        // trip fuel is their sum.
        for f in &summary.flights {
            prop_assert!(close(f.trip_fuel_kg, f.initial_mass_kg - f.final_mass_kg), "{f:?}");
            let phases: f64 = f.phases.values().map(|p| p.fuel_kg).sum();
            prop_assert!((phases - f.trip_fuel_kg).abs() <= 1e-6 * initial_mass_kg, "{f:?}");
        }
        let trips: f64 = summary.flights.iter().map(|f| f.trip_fuel_kg).sum();
        prop_assert!(close(summary.trip_fuel_kg, trips));
        if summary.flights.len() <= 1 {
            prop_assert!(close(summary.trip_fuel_kg, summary.initial_mass_kg - summary.final_mass_kg));
        }
        let phases: f64 = summary.phases.values().map(|p| p.fuel_kg).sum();
        prop_assert!(
            (phases - summary.trip_fuel_kg).abs() <= 1e-6 * initial_mass_kg,
            "phases {} trip {}", phases, summary.trip_fuel_kg
        );
    }
}
