//! Helpers shared by the trajectory tests on a steady A320 cruise record.
#![allow(dead_code)]

use psmodel::atmosphere::{isa_temperature_k, speed_of_sound_m_s};
use psmodel::trajectory::{run_trajectory, PointOutput, Sample, Speed, Summary, TrajectoryOptions};
use psmodel::{evaluate, Aircraft, AircraftDatabase, FlightState, ModelOptions};

/// The A320 of the embedded database.
pub fn a320() -> &'static Aircraft {
    AircraftDatabase::embedded().get("A320").unwrap()
}

/// Initial mass (kg) of the cruise records.
pub const M0: f64 = 66_000.0;
/// Flight level of the steady cruise.
pub const FL: f64 = 350.0;
/// True airspeed (m/s) of the steady cruise.
pub const TAS_M_S: f64 = 230.0;

/// The embedded sample flight (1 Hz A320 record, `data/sample_flight.csv`), parsed
/// with the CLI's column mapping.
pub fn sample_flight_samples() -> Vec<Sample> {
    psmodel::trajectory::synthetic::sample_flight_samples()
}

/// Steady cruise at FL 350 and 230 m/s TAS at the given times.
pub fn cruise(times: impl Iterator<Item = f64>) -> Vec<Sample> {
    times
        .map(|t| Sample::new(t, FL, Speed::TrueAirspeed(TAS_M_S)))
        .collect()
}

/// Fuel of the steady cruise from `t0` to `t1`, starting at `M0`: RK4 with 1-s steps
/// on dm/dt = −ṁ_f(m), straight from `psmodel::evaluate`, so the expectation does not
/// go through the trajectory module.
pub fn exact_cruise_fuel_kg(t0: f64, t1: f64) -> f64 {
    let mach = TAS_M_S / speed_of_sound_m_s(isa_temperature_k(FL));
    let f = |m: f64| {
        evaluate(
            a320(),
            &FlightState::steady(m, mach, FL),
            &ModelOptions::default(),
        )
        .unwrap()
        .fuel_flow_kg_s
    };
    let (mut t, mut m) = (t0, M0);
    while t < t1 - 1e-9 {
        let h = (t1 - t).min(1.0);
        let k1 = f(m);
        let k2 = f(m - 0.5 * h * k1);
        let k3 = f(m - 0.5 * h * k2);
        let k4 = f(m - h * k3);
        m -= h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        t += h;
    }
    M0 - m
}

/// Runs the whole record from `M0` with the default options.
pub fn run(s: Vec<Sample>) -> (Vec<PointOutput>, Summary) {
    run_trajectory(a320(), M0, s, TrajectoryOptions::default()).unwrap()
}

/// The rows bridged (not integrated) as bad data.
pub fn bridged_rows(out: &[PointOutput]) -> Vec<usize> {
    (0..out.len())
        .filter(|&i| !out[i].status.is_integrated())
        .collect()
}
