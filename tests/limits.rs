//! The service-ceiling approximation (E7–E10, with coefficients derived from E7–E9)
//! against the exact iterative solution of Eq. (E2), for all 67 aircraft.

use psmodel::limits::Envelope;
use psmodel::{AircraftDatabase, Atmosphere};

#[test]
fn approximate_service_ceiling_tracks_the_exact_one_in_isa() {
    // In ISA the ceilings lie near or above the tropopause, where E9's "Cd₀ + Cd_w as at
    // the design optimum" holds; measured worst difference 8.4 FL (B722 at 0.9 MTOM).
    for ac in AircraftDatabase::embedded().iter() {
        for fraction in [0.7, 0.8, 0.9] {
            let e = Envelope::new(ac, fraction * ac.mtom_kg, Atmosphere::ISA).unwrap();
            let exact = e.service_ceiling_flight_level(ac.record.m_do).unwrap();
            let approx = e.service_ceiling_approx_flight_level();
            assert!(
                (exact - approx).abs() < 10.0,
                "{} at {fraction} MTOM: exact FL{exact:.1}, approx FL{approx:.1}",
                ac.icao()
            );
        }
    }
}

#[test]
fn approximate_service_ceiling_is_conservative_when_hot_and_heavy() {
    // At ISA+20 and 0.9 MTOM the ceiling drops into the troposphere, where the real
    // Cd₀ (higher Reynolds number) and wave drag (lower C_L) are below E9's design values:
    // the approximation comes out low, by up to 36 FL (measured: B722).
    for ac in AircraftDatabase::embedded().iter() {
        let e = Envelope::new(ac, 0.9 * ac.mtom_kg, Atmosphere::with_isa_deviation(20.0)).unwrap();
        let exact = e.service_ceiling_flight_level(ac.record.m_do).unwrap();
        let approx = e.service_ceiling_approx_flight_level();
        assert!(
            approx < exact + 1.0 && approx > exact - 40.0,
            "{}: {exact} {approx}",
            ac.icao()
        );
    }
}
