//! How wide should the derivative smoothing window be? Runs the trajectory processor on
//! the sample flight's noisy 1 Hz recording with several windows and compares each point
//! with the exact flight it was recorded from (`psmodel::trajectory::synthetic`).
//!
//! `cargo run --release --example smoothing_study` prints, per window: RMS errors of the
//! derived rate of climb and dV/dt, the RMS and 99th-percentile thrust error of the
//! airborne clean points as a share of the mean cruise thrust, and the trip-fuel error.

use psmodel::trajectory::synthetic::{
    record, sample_flight_truth, RecordedRow, TruthPoint, SAMPLE_INITIAL_MASS_KG,
};
use psmodel::trajectory::{
    run_trajectory, Sample, Speed, StatusKind, TrajectoryOptions, Vertical, Wind,
};
use psmodel::{evaluate, AirTemperature, AircraftDatabase, FlightState, GroundTrack};

fn recorded_sample(r: &RecordedRow) -> Sample {
    let mut s = Sample::new(
        r.time_s,
        r.pressure_altitude_ft / 100.0,
        Speed::Mach(r.mach),
    );
    s.temperature = AirTemperature::Kelvin(r.air_temperature_k);
    s.wind = Some(Wind {
        speed_m_s: r.wind_speed_m_s,
        from_deg: r.wind_direction_deg,
    });
    s.heading_deg = Some(r.heading_deg);
    s.track_deg = Some(r.track_deg);
    s.latitude_deg = Some(r.latitude_deg);
    s
}

fn truth_sample(p: &TruthPoint) -> Sample {
    let mut s = Sample::new(p.time_s, p.flight_level, Speed::Mach(p.mach));
    s.temperature = AirTemperature::Kelvin(p.air_temperature_k);
    s.wind = Some(Wind {
        speed_m_s: p.wind_speed_m_s,
        from_deg: p.wind_from_deg,
    });
    s.heading_deg = Some(p.heading_deg);
    s.vertical = Vertical::RateOfClimb(p.rate_of_climb_m_s);
    s
}

fn main() {
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let truth = sample_flight_truth();
    let rows = record(&truth, 20_240_514);
    let constant_g = |w: f64| {
        let mut o = TrajectoryOptions {
            smoothing_window_s: w,
            ..TrajectoryOptions::default()
        };
        o.model.constant_gravity = true;
        o
    };
    let (_, exact) = run_trajectory(
        a320,
        SAMPLE_INITIAL_MASS_KG,
        truth.iter().map(truth_sample),
        constant_g(2.0),
    )
    .unwrap();
    let cruise_thrust = {
        let s = FlightState::steady(65_000.0, 0.78, 350.0);
        evaluate(a320, &s, &Default::default()).unwrap().thrust_n
    };
    println!(
        "exact trip fuel {:.1} kg; thrust errors relative to the cruise thrust {:.0} N",
        exact.trip_fuel_kg, cruise_thrust
    );
    println!("window_s  rms_roc_m_s  rms_dvdt_m_s2  rms_thrust_%  p99_thrust_%  max_thrust_%  trip_fuel_error_kg");
    for &w in &[0.0, 4.0, 10.0, 20.0, 30.0, 40.0, 60.0, 90.0, 120.0] {
        let (out, summary) = run_trajectory(
            a320,
            SAMPLE_INITIAL_MASS_KG,
            rows.iter().map(recorded_sample),
            constant_g(w),
        )
        .unwrap();
        let (mut n, mut e_roc, mut e_dv) = (0.0, 0.0, 0.0);
        let mut thrust_err: Vec<f64> = Vec::new();
        for o in &out {
            if o.status.kind != StatusKind::Ok || o.flight_level < 30.0 {
                continue;
            }
            let p = &truth[o.time_s as usize];
            n += 1.0;
            e_roc += (o.rate_of_climb_m_s - p.rate_of_climb_m_s).powi(2);
            e_dv += (o.true_airspeed_rate_m_s2 - p.true_airspeed_rate_m_s2).powi(2);
            let state = FlightState {
                mass_kg: o.mass_kg,
                mach: p.mach,
                flight_level: p.flight_level,
                temperature: AirTemperature::Kelvin(p.air_temperature_k),
                rate_of_climb_m_s: p.rate_of_climb_m_s,
                true_airspeed_rate_m_s2: p.true_airspeed_rate_m_s2,
                tailwind_m_s: p.tailwind_m_s,
                tailwind_rate_m_s2: p.tailwind_rate_m_s2,
                latitude_deg: None,
                ground_track: None::<GroundTrack>,
            };
            let t = evaluate(a320, &state, &Default::default())
                .unwrap()
                .thrust_n;
            thrust_err.push((o.thrust_n - t).abs() / cruise_thrust * 100.0);
        }
        thrust_err.sort_by(|a, b| a.total_cmp(b));
        let rms = (thrust_err.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
        let p99 = thrust_err[(0.99 * thrust_err.len() as f64) as usize];
        println!(
            "{w:8.0}  {:11.3}  {:13.4}  {rms:12.2}  {p99:12.2}  {:12.1}  {:18.1}",
            (e_roc / n).sqrt(),
            (e_dv / n).sqrt(),
            thrust_err.last().unwrap(),
            summary.trip_fuel_kg - exact.trip_fuel_kg
        );
    }
}
