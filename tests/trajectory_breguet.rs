//! A flight whose fuel is known analytically: a constant-C_L cruise climb in the
//! isothermal stratosphere at constant Mach (pressure falling in proportion to the mass).
//!
//! Then C_L, C_D, C_T, η_o and V are constant (up to the slow Reynolds-number drift), the
//! climb rate is dh/dt = H k with H = ℜT/g and k = ṁ/m, and Eq. (13) with Eq. (19) gives
//! ṁ (η_o LCV − g H + V²)/V = m g/(L/D): the Breguet solution m(t) = m₀ e^(−k t) with
//! k = g V / (L/D (η_o LCV − g H + V²)).

use psmodel::atmosphere::{flight_level_from_pressure, pressure_from_flight_level};
use psmodel::constants::{GAS_CONSTANT_J_KG_K, G_ISA_M_S2, LCV_JET_A1_J_KG, T_TP_ISA_K};
use psmodel::trajectory::{run_trajectory, Sample, Speed, TrajectoryOptions};
use psmodel::{evaluate, AircraftDatabase, FlightState, ModelOptions};

const MACH: f64 = 0.78;
const M0: f64 = 64_000.0;
const FL0: f64 = 370.0;
const DURATION_S: f64 = 7200.0;

/// k = ṁ/m of the cruise climb at mass m (pressure p0·m/M0), solved with its own climb rate.
fn decay_rate(m: f64) -> (f64, f64) {
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let h_scale = GAS_CONSTANT_J_KG_K * T_TP_ISA_K / G_ISA_M_S2;
    let p = pressure_from_flight_level(FL0) * m / M0;
    let mut state = FlightState::steady(m, MACH, flight_level_from_pressure(p));
    let mut k = 0.0;
    let mut r = evaluate(a320, &state, &ModelOptions::default()).unwrap();
    for _ in 0..6 {
        state.rate_of_climb_m_s = h_scale * k;
        r = evaluate(a320, &state, &ModelOptions::default()).unwrap();
        k = r.fuel_flow_kg_s / m;
    }
    // The closed form of the module doc, with this point's L/D and in-service η_o.
    let v = r.true_airspeed_m_s;
    let closed = G_ISA_M_S2 * v
        / (r.lift_to_drag
            * (r.overall_efficiency_in_service * LCV_JET_A1_J_KG - G_ISA_M_S2 * h_scale + v * v));
    // Equal up to cos θ = 1 − 4e-8 and the iteration's last change.
    assert!((closed / k - 1.0).abs() < 1e-6, "{closed} {k}");
    (k, h_scale)
}

#[test]
fn cruise_climb_matches_breguet() {
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let (k_start, h_scale) = decay_rate(M0);
    let m_end_guess = M0 * (-k_start * DURATION_S).exp();
    let (k_end, _) = decay_rate(m_end_guess);
    // k drifts by a fraction of a per cent (Reynolds number); its mean makes the closed
    // form exact to second order in that drift.
    assert!((k_end / k_start - 1.0).abs() < 0.01, "{k_start} {k_end}");
    let k = 0.5 * (k_start + k_end);
    let p0 = pressure_from_flight_level(FL0);
    let samples = (0..=720).map(|i| {
        let t = i as f64 * 10.0;
        let fl = flight_level_from_pressure(p0 * (-k * t).exp());
        Sample::new(t, fl, Speed::Mach(MACH))
    });
    let mut options = TrajectoryOptions::default();
    options.model.constant_gravity = true;
    let (out, summary) = run_trajectory(a320, M0, samples, options).unwrap();
    let expected_fuel = M0 * (1.0 - (-k * DURATION_S).exp());
    let fuel = summary.trip_fuel_kg;
    // 2 h of cruise burn about 5 t; the integration and the closed form agree to 0.02 %
    // (second-order drift of k plus the RK4 error, both far smaller).
    assert!(
        (fuel / expected_fuel - 1.0).abs() < 2e-4,
        "{fuel} vs {expected_fuel}"
    );
    assert!((4_000.0..6_500.0).contains(&fuel), "{fuel}");
    // The climb rate derived from the flight-level series by Eq. (15) is H k.
    let mid = &out[360];
    assert!(
        (mid.rate_of_climb_m_s / (h_scale * k) - 1.0).abs() < 2e-3,
        "{}",
        mid.rate_of_climb_m_s
    );
    // Mass conservation: the last point carries the whole trip fuel.
    let last = out.last().unwrap();
    assert!((last.fuel_burned_kg - fuel).abs() < 1e-9);
    assert!((summary.initial_mass_kg - summary.final_mass_kg - fuel).abs() < 1e-9);
    let phase_sum: f64 = summary.phases.values().map(|p| p.fuel_kg).sum();
    assert!((phase_sum - fuel).abs() < 1e-6, "{phase_sum} {fuel}");
    // A cruise climb of ~16 ft/min is level flight for the phase rule.
    assert!(out
        .iter()
        .all(|o| o.phase == psmodel::trajectory::Phase::Cruise));
    assert!((summary.duration_s - DURATION_S).abs() < 1e-9);
}

#[test]
fn mass_history_is_the_integral_of_the_fuel_flow() {
    // Trapezoidal quadrature of the reported fuel flows over the 10-s points reproduces
    // the integrated mass loss to O(Δt²·ṁ'') — here below 0.01 %.
    let a320 = AircraftDatabase::embedded().get("A320").unwrap();
    let samples = (0..=360).map(|i| {
        let t = i as f64 * 10.0;
        // A climb from FL 200 to FL 350 and level flight.
        let fl = (200.0 + t / 12.0).min(350.0);
        Sample::new(t, fl, Speed::Mach(0.70 + 0.08 * (t / 3600.0)))
    });
    let (out, summary) =
        run_trajectory(a320, 66_000.0, samples, TrajectoryOptions::default()).unwrap();
    let mut quad = 0.0;
    for w in out.windows(2) {
        quad += 0.5 * (w[0].fuel_flow_kg_s + w[1].fuel_flow_kg_s) * (w[1].time_s - w[0].time_s);
    }
    assert!(
        (quad / summary.trip_fuel_kg - 1.0).abs() < 1e-4,
        "{quad} {}",
        summary.trip_fuel_kg
    );
    for w in out.windows(2) {
        assert!(w[1].mass_kg < w[0].mass_kg);
        assert!((w[1].fuel_burned_kg - (66_000.0 - w[1].mass_kg)).abs() < 1e-9);
    }
}
