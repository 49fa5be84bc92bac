//! Operating limits (Section 5, Appendices D and E): which limits a point violates, and
//! the envelope of an aircraft at a mass in an atmosphere.

use super::aircraft::{handle, PsmAircraft};
use super::args::{flag, input, output};
use super::point::{PsmFlightState, PsmOptions};
use super::status::{guard, PsmStatus};
use psmodel::atmosphere::isa_temperature_k;
use psmodel::atmosphere::Atmosphere;
use psmodel::limits::{check_state, design_optimum, Envelope};
use psmodel::ranges;

/// Checks one flight point against the operating limits (Section 5; footnote 12's 20 %
/// relaxation for recorded data when `relaxed` = 1). The point is evaluated first, so
/// every error of `psm_point_evaluate` can occur. On success `*limit_flags` is a bit-set of
/// `PsmLimitFlag` values (0: within every limit).
///
/// # Safety
/// Each pointer must be NULL or valid for its type (`aircraft` a live handle).
#[no_mangle]
pub unsafe extern "C" fn psm_limits_check(
    aircraft: *const PsmAircraft,
    state: *const PsmFlightState,
    options: *const PsmOptions,
    relaxed: u32,
    limit_flags: *mut u32,
) -> PsmStatus {
    guard("psm_limits_check", || {
        // SAFETY: forwarded contract.
        let a = unsafe { handle(aircraft) }?;
        // SAFETY: forwarded contract.
        let state = unsafe { input(state, "state") }?;
        // SAFETY: forwarded contract.
        let o = unsafe { input(options, "options") }?.to_core()?;
        let relaxed = flag(relaxed, "relaxed")?;
        let out = output(limit_flags, "limit_flags")?;
        let (s, point) = state.evaluate(a, &o)?;
        let bits = check_state(a, &s, &point, relaxed).bits();
        // SAFETY: checked non-NULL and aligned.
        unsafe { out.write(bits) };
        Ok(())
    })
}

/// The operating envelope of one aircraft at one mass, ISA deviation and Mach number.
/// Flight levels are pressure altitudes in hundreds of feet. A `has_*` field of 0 means
/// the quantity has no value (no solution), and the value field is then NaN.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PsmEnvelope {
    /// Lowest static pressure on the 1.3 g manoeuvre boundary at this Mach, Eq. (47), Pa.
    pub manoeuvre_min_pressure_pa: f64,
    /// Highest flight level on the manoeuvre boundary at this Mach (Eqs 47, 50–51).
    pub manoeuvre_max_flight_level: f64,
    /// Mach number of the aerodynamic ceiling (maximum of Eq. 47, Appendix D).
    pub aerodynamic_ceiling_mach: f64,
    /// Flight level of the aerodynamic ceiling.
    pub aerodynamic_ceiling_flight_level: f64,
    /// Mach number of the aerodynamic ceiling by Eq. (52): 1.035 M_DO.
    pub aerodynamic_ceiling_approx_mach: f64,
    /// Flight level of the aerodynamic ceiling by Eq. (53).
    pub aerodynamic_ceiling_approx_flight_level: f64,
    /// 1 if the aircraft can climb at 300 ft/min somewhere from FL 0 to FL 650 at this
    /// Mach number, else 0.
    pub has_service_ceiling: u32,
    /// 1 if Eqs (E7)–(E13) have a solution, else 0.
    pub has_service_ceiling_approx: u32,
    /// Service ceiling at this Mach (exact, Eq. E2: 300 ft/min residual climb); 650
    /// if it climbs that well everywhere.
    pub service_ceiling_flight_level: f64,
    /// Approximate service ceiling at M_DO, Eqs (E7)–(E13).
    pub service_ceiling_approx_flight_level: f64,
    /// Cabin-pressure limit: the maximum certified flight level (FL)_MO (Section 5.3).
    pub cabin_pressure_flight_level: f64,
    /// Maximum operating equivalent airspeed (V_EAS)_MO, Eq. (63), m/s.
    pub max_eas_m_s: f64,
    /// 1 if this Mach number is at or below M_MO (so a lowest flight level exists).
    pub has_max_speed_min_flight_level: u32,
    /// Padding; always 0.
    pub reserved: u32,
    /// Lowest flight level allowed at this Mach by (V_EAS)_MO and M_MO (Eqs 59–63).
    pub max_speed_min_flight_level: f64,
    /// Mach number of the EAS/Mach crossover (M_MO), Eq. (62).
    pub crossover_mach: f64,
    /// Flight level of the EAS/Mach crossover, Eq. (62).
    pub crossover_flight_level: f64,
    /// Lowest flight level at which this Mach is within 250 kt CAS (Eq. 64; the limit
    /// applies below FL100 only).
    pub atc_min_flight_level: f64,
    /// Design-optimum mass 0.8 MTOM, kg.
    pub design_optimum_mass_kg: f64,
    /// Design-optimum Mach number M_DO.
    pub design_optimum_mach: f64,
    /// Design-optimum static pressure, Eq. (48), Pa.
    pub design_optimum_pressure_pa: f64,
    /// Design-optimum flight level.
    pub design_optimum_flight_level: f64,
}

/// Checks mass, Mach and flight level with the core's ranges, and the ISA deviation
/// (the envelope's own range, and the air temperature it gives).
fn check_condition(
    mass_kg: f64,
    isa_deviation_k: f64,
    mach: f64,
    flight_level: f64,
) -> Result<(), psmodel::error::ModelError> {
    psmodel::limits::check_envelope_isa_deviation(isa_deviation_k)?;
    ranges::MASS_KG.check(mass_kg)?;
    ranges::MACH.check(mach)?;
    ranges::FLIGHT_LEVEL.check(flight_level)?;
    ranges::ISA_DEVIATION_K.check(isa_deviation_k)?;
    ranges::AIR_TEMPERATURE_K.check(isa_temperature_k(flight_level) + isa_deviation_k)?;
    Ok(())
}

/// The envelope at a mass (kg), a constant ISA deviation (K, −60 to 60) and a Mach number
/// (`relaxed` = 1: footnote 12's 20 % relaxation). On success `*envelope` is written.
///
/// # Safety
/// Each pointer must be NULL or valid for its type (`aircraft` a live handle).
#[no_mangle]
pub unsafe extern "C" fn psm_envelope_compute(
    aircraft: *const PsmAircraft,
    mass_kg: f64,
    isa_deviation_k: f64,
    relaxed: u32,
    mach: f64,
    envelope: *mut PsmEnvelope,
) -> PsmStatus {
    guard("psm_envelope_compute", || {
        // SAFETY: forwarded contract.
        let a = unsafe { handle(aircraft) }?;
        let relaxed = flag(relaxed, "relaxed")?;
        let out = output(envelope, "envelope")?;
        check_condition(mass_kg, isa_deviation_k, mach, 300.0)?;
        let mut e = Envelope::new(a, mass_kg, Atmosphere::with_isa_deviation(isa_deviation_k))?;
        if relaxed {
            e = e.relaxed();
        }
        let exact = e.aerodynamic_ceiling();
        let approx = e.aerodynamic_ceiling_approx();
        let service = e.service_ceiling_flight_level(mach);
        let service_approx = e.service_ceiling_approx_flight_level();
        let max_speed = e.max_speed_min_flight_level(mach);
        let crossover = e.crossover();
        let optimum = design_optimum(a);
        let value = PsmEnvelope {
            manoeuvre_min_pressure_pa: e.manoeuvre_min_pressure_pa(mach),
            manoeuvre_max_flight_level: e.manoeuvre_max_flight_level(mach),
            aerodynamic_ceiling_mach: exact.mach,
            aerodynamic_ceiling_flight_level: exact.flight_level,
            aerodynamic_ceiling_approx_mach: approx.mach,
            aerodynamic_ceiling_approx_flight_level: approx.flight_level,
            has_service_ceiling: u32::from(service.is_some()),
            has_service_ceiling_approx: u32::from(service_approx.is_finite()),
            service_ceiling_flight_level: service.unwrap_or(f64::NAN),
            service_ceiling_approx_flight_level: if service_approx.is_finite() {
                service_approx
            } else {
                f64::NAN
            },
            cabin_pressure_flight_level: e.cabin_pressure_flight_level(),
            max_eas_m_s: e.max_eas_m_s(),
            has_max_speed_min_flight_level: u32::from(max_speed.is_some()),
            reserved: 0,
            max_speed_min_flight_level: max_speed.unwrap_or(f64::NAN),
            crossover_mach: crossover.mach,
            crossover_flight_level: crossover.flight_level,
            atc_min_flight_level: e.atc_min_flight_level(mach),
            design_optimum_mass_kg: optimum.mass_kg,
            design_optimum_mach: optimum.point.mach,
            design_optimum_pressure_pa: optimum.point.static_pressure_pa,
            design_optimum_flight_level: optimum.point.flight_level,
        };
        // SAFETY: checked non-NULL and aligned.
        unsafe { out.write(value) };
        Ok(())
    })
}

/// Maximum continuous climb thrust (Eq. E6, N) and the residual rate of climb at that
/// thrust in level, constant-speed flight (Eq. 54/E1, m/s) at a mass (kg), ISA
/// deviation (K, −60 to 60), Mach number and flight level. Both outputs are written on success.
///
/// # Safety
/// Each pointer must be NULL or valid for its type (`aircraft` a live handle).
#[no_mangle]
pub unsafe extern "C" fn psm_climb_capability_compute(
    aircraft: *const PsmAircraft,
    mass_kg: f64,
    isa_deviation_k: f64,
    relaxed: u32,
    mach: f64,
    flight_level: f64,
    max_climb_thrust_n: *mut f64,
    residual_climb_rate_m_s: *mut f64,
) -> PsmStatus {
    guard("psm_climb_capability_compute", || {
        // SAFETY: forwarded contract.
        let a = unsafe { handle(aircraft) }?;
        let relaxed = flag(relaxed, "relaxed")?;
        let thrust_out = output(max_climb_thrust_n, "max_climb_thrust_n")?;
        let climb_out = output(residual_climb_rate_m_s, "residual_climb_rate_m_s")?;
        check_condition(mass_kg, isa_deviation_k, mach, flight_level)?;
        let mut e = Envelope::new(a, mass_kg, Atmosphere::with_isa_deviation(isa_deviation_k))?;
        if relaxed {
            e = e.relaxed();
        }
        let thrust = e.max_climb_thrust_n(mach, flight_level);
        let climb = e.residual_climb_rate_m_s(mach, flight_level);
        // SAFETY: checked non-NULL and aligned.
        unsafe {
            thrust_out.write(thrust);
            climb_out.write(climb);
        }
        Ok(())
    })
}
