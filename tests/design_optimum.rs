//! The tables check themselves: at each aircraft's design optimum (0.8 MTOM, M_DO,
//! static pressure from Eq. 48, ISA, constant g) the model must give back the row's
//! (C_L)_DO, a drag coefficient equal to (C_T)_DO, a normalised thrust of 1, the
//! efficiency (η_o)_DO and the Reynolds number (R^ac)_DO. A transcription slip in
//! data/aircraft.csv fails here.

use psmodel::limits::design_optimum;
use psmodel::{evaluate, AircraftDatabase, FlightState, ModelOptions};

/// Rows whose tabulated Reynolds number needs more than the table's ≈1 % rounding.
/// B789: its (R^ac)_DO of 1.16e8 is 1.5 % below what its own ψ₆, (C_L)_DO and M_DO give
/// through Eqs (48) and (34) (1.178e8); the B78X, with the same ψ₆, S_ref and M_DO and a
/// 0.8 % larger (C_L)_DO, is tabulated at 1.17e8 and agrees within 0.2 %. C_D, η_o and
/// C_L of the B789 row all fit, so the slip is in the printed R alone.
const REYNOLDS_EXCEPTIONS: [(&str, f64); 1] = [("B789", 0.02)];

#[test]
fn every_row_reproduces_its_design_optimum() {
    let db = AircraftDatabase::embedded();
    assert_eq!(db.len(), 67);
    let options = ModelOptions {
        constant_gravity: true,
        ..ModelOptions::default()
    };
    let mut failures = Vec::new();
    for ac in db.iter() {
        let r = &ac.record;
        let d = design_optimum(ac);
        let state = FlightState::steady(d.mass_kg, r.m_do, d.point.flight_level);
        let p = evaluate(ac, &state, &options).unwrap();
        // Eq. (48) and Eq. (49) make C_L = (C_L)_DO an identity up to round-off.
        let cl_err = p.lift_coefficient / r.c_l_do - 1.0;
        // Cd = (C_T)_DO within 0.5 % (the bound; measured worst 0.35 %).
        let cd_err = p.drag_coefficient / r.c_t_do - 1.0;
        // Normalised thrust: C_T = Cd less the mass-loss term of Eq. (13), which is
        // 0.3–0.4 % of the thrust at cruise, so 1 within 0.5 % + 0.4 %.
        let tau_err = p.efficiency.normalised_thrust - 1.0;
        // η_o before deterioration: Eq. (24) is flat at τ = 1 (1 − 0.43·0.009² ≈ 1 − 3.5e-5).
        let eta_err = p.overall_efficiency_new / r.eta_o_do - 1.0;
        let re_tol = REYNOLDS_EXCEPTIONS
            .iter()
            .find(|(c, _)| *c == r.icao)
            .map_or(0.01, |(_, t)| *t);
        let re_err = p.reynolds_number / r.reynolds_do - 1.0;
        let checks = [
            ("C_L", cl_err, 1e-12),
            ("Cd", cd_err, 0.005),
            ("C_T/(C_T)_etaB", tau_err, 0.009),
            ("eta_o", eta_err, 1e-4),
            ("R^ac", re_err, re_tol),
        ];
        for (what, err, tol) in checks {
            if err.is_nan() || err.abs() > tol {
                failures.push(format!(
                    "{} {what}: relative error {err:+.5} > {tol}",
                    r.icao
                ));
            }
        }
        assert!(p.flags.is_empty(), "{}: {}", r.icao, p.flags);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn winglet_correction_is_what_makes_those_rows_fit() {
    // Without the 1.075 factor every winglet row's Cd is ~3.4 % high; with it < 0.5 %.
    let db = AircraftDatabase::embedded();
    let options = ModelOptions {
        constant_gravity: true,
        ..ModelOptions::default()
    };
    for ac in db.iter().filter(|a| a.record.winglets == 1) {
        let mut plain = ac.clone();
        plain.oswald_multiplier = 1.0;
        let d = design_optimum(ac);
        let state = FlightState::steady(d.mass_kg, ac.record.m_do, d.point.flight_level);
        let without = evaluate(&plain, &state, &options).unwrap().drag_coefficient;
        let err = without / ac.record.c_t_do - 1.0;
        assert!((0.025..0.04).contains(&err), "{}: {err}", ac.icao());
    }
}
