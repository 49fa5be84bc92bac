//! The atmosphere and air-data relations (Eqs 50–51, Appendix B): flight level and
//! pressure, ISA temperature, air properties and the four airspeeds.
//!
//! Inputs are checked with the point model's ranges: flight level −20 to 650 (and the
//! pressures between), air temperature 150 to 350 K; airspeeds must be subsonic.

use super::args::{output, positive};
use super::status::{guard, Failure, PsmStatus};
use psmodel::air_data::{
    dynamic_pressure_pa, impact_pressure_pa, mach_from_cas, mach_from_eas, mach_from_true_airspeed,
    Airspeeds,
};
use psmodel::atmosphere::{
    density_kg_m3, dynamic_viscosity_pa_s, flight_level_from_pressure, isa_temperature_k,
    pressure_from_flight_level, speed_of_sound_m_s,
};
use psmodel::error::MessageValue;
use psmodel::ranges;

fn check_flight_level(flight_level: f64) -> Result<(), Failure> {
    ranges::FLIGHT_LEVEL.check(flight_level)?;
    Ok(())
}

fn check_temperature(air_temperature_k: f64) -> Result<(), Failure> {
    ranges::AIR_TEMPERATURE_K.check(air_temperature_k)?;
    Ok(())
}

fn check_pressure(static_pressure_pa: f64) -> Result<(), Failure> {
    let low = pressure_from_flight_level(ranges::FLIGHT_LEVEL.max);
    let high = pressure_from_flight_level(ranges::FLIGHT_LEVEL.min);
    if static_pressure_pa.is_finite() && static_pressure_pa > 0.0 {
        let fl = flight_level_from_pressure(static_pressure_pa);
        if check_flight_level(fl).is_ok() {
            return Ok(());
        }
    }
    Err(Failure::out_of_range(
        "static_pressure_pa",
        static_pressure_pa,
        &format!("the pressures of the model's flight levels, {low:.1} to {high:.1} Pa"),
    ))
}

macro_rules! write_out {
    ($ptr:expr, $value:expr) => {{
        let value = $value;
        // SAFETY: `output` checked the pointer is non-NULL and aligned.
        unsafe { $ptr.write(value) };
        Ok(())
    }};
}

/// Static pressure at a flight level (−20 to 650), Eqs (50)–(51) solved for p, Pa.
///
/// # Safety
/// `static_pressure_pa` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn psm_pressure_from_flight_level(
    flight_level: f64,
    static_pressure_pa: *mut f64,
) -> PsmStatus {
    guard("psm_pressure_from_flight_level", || {
        let out = output(static_pressure_pa, "static_pressure_pa")?;
        check_flight_level(flight_level)?;
        write_out!(out, pressure_from_flight_level(flight_level))
    })
}

/// Flight level (pressure altitude in hundreds of feet) for a static pressure in Pa,
/// Eqs (50)–(51).
///
/// # Safety
/// `flight_level` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn psm_flight_level_from_pressure(
    static_pressure_pa: f64,
    flight_level: *mut f64,
) -> PsmStatus {
    guard("psm_flight_level_from_pressure", || {
        let out = output(flight_level, "flight_level")?;
        check_pressure(static_pressure_pa)?;
        write_out!(out, flight_level_from_pressure(static_pressure_pa))
    })
}

/// ISA static temperature at a flight level, K.
///
/// # Safety
/// `air_temperature_k` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn psm_isa_temperature_from_flight_level(
    flight_level: f64,
    air_temperature_k: *mut f64,
) -> PsmStatus {
    guard("psm_isa_temperature_from_flight_level", || {
        let out = output(air_temperature_k, "air_temperature_k")?;
        check_flight_level(flight_level)?;
        write_out!(out, isa_temperature_k(flight_level))
    })
}

/// Properties of air at a static pressure and temperature.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PsmAirProperties {
    /// Density ρ = p/(ℜT), kg/m³.
    pub density_kg_m3: f64,
    /// Speed of sound a = (γℜT)^½, m/s.
    pub speed_of_sound_m_s: f64,
    /// Dynamic viscosity by Sutherland's law, Pa·s.
    pub dynamic_viscosity_pa_s: f64,
}

/// Density, speed of sound and viscosity at a static pressure (Pa) and temperature (K).
///
/// # Safety
/// `properties` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn psm_air_properties_compute(
    static_pressure_pa: f64,
    air_temperature_k: f64,
    properties: *mut PsmAirProperties,
) -> PsmStatus {
    guard("psm_air_properties_compute", || {
        let out = output(properties, "properties")?;
        check_pressure(static_pressure_pa)?;
        check_temperature(air_temperature_k)?;
        write_out!(
            out,
            PsmAirProperties {
                density_kg_m3: density_kg_m3(static_pressure_pa, air_temperature_k),
                speed_of_sound_m_s: speed_of_sound_m_s(air_temperature_k),
                dynamic_viscosity_pa_s: dynamic_viscosity_pa_s(air_temperature_k),
            }
        )
    })
}

/// One flight condition's speeds and pressures (Appendix B).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PsmAirspeeds {
    /// Flight Mach number.
    pub mach: f64,
    /// True airspeed, Eq. (B4), m/s.
    pub true_airspeed_m_s: f64,
    /// Calibrated airspeed (ISA sea-level reference), Eqs (B1) and (B6), m/s.
    pub calibrated_airspeed_m_s: f64,
    /// Equivalent airspeed, Eq. (B7), m/s.
    pub equivalent_airspeed_m_s: f64,
    /// Impact pressure p₀ − p, Eq. (B1), Pa.
    pub impact_pressure_pa: f64,
    /// Dynamic pressure (γ/2) p M², Pa.
    pub dynamic_pressure_pa: f64,
}

/// Every airspeed from a Mach number already checked to be subsonic.
fn airspeeds(
    mach: f64,
    static_pressure_pa: f64,
    air_temperature_k: f64,
    given: (&str, f64),
    out: *mut PsmAirspeeds,
) -> Result<(), Failure> {
    if !(mach.is_finite() && mach > 0.0 && mach < 1.0) {
        return Err(Failure::out_of_range(
            given.0,
            given.1,
            &format!(
                "a subsonic speed (it gives Mach {}; the relations of Appendix B hold \
                 for M < 1)",
                MessageValue(mach)
            ),
        ));
    }
    let a = Airspeeds::from_mach(mach, static_pressure_pa, air_temperature_k);
    write_out!(
        out,
        PsmAirspeeds {
            mach: a.mach,
            true_airspeed_m_s: a.true_airspeed_m_s,
            calibrated_airspeed_m_s: a.calibrated_airspeed_m_s,
            equivalent_airspeed_m_s: a.equivalent_airspeed_m_s,
            impact_pressure_pa: impact_pressure_pa(mach, static_pressure_pa),
            dynamic_pressure_pa: dynamic_pressure_pa(mach, static_pressure_pa),
        }
    )
}

/// Checks the common arguments of the `psm_airspeeds_from_*` functions; a Mach number
/// (named "mach") must be in (0, 1), an airspeed in (0, 1000] m/s.
fn check_air(
    speed: (&str, f64),
    static_pressure_pa: f64,
    air_temperature_k: f64,
    out: *mut PsmAirspeeds,
) -> Result<*mut PsmAirspeeds, Failure> {
    let out = output(out, "airspeeds")?;
    if speed.0 == "mach" {
        if !(speed.1 > 0.0 && speed.1 < 1.0) {
            return Err(Failure::out_of_range(
                speed.0,
                speed.1,
                "0 < mach < 1 (the relations of Appendix B hold for subsonic flight)",
            ));
        }
    } else {
        positive(speed.0, speed.1, 1.0e3, "0 < speed <= 1000 m/s")?;
    }
    check_pressure(static_pressure_pa)?;
    check_temperature(air_temperature_k)?;
    Ok(out)
}

/// Every airspeed from a Mach number (0 < M < 1) at a static pressure (Pa) and air
/// temperature (K).
///
/// # Safety
/// `airspeeds` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn psm_airspeeds_from_mach(
    mach: f64,
    static_pressure_pa: f64,
    air_temperature_k: f64,
    airspeeds: *mut PsmAirspeeds,
) -> PsmStatus {
    guard("psm_airspeeds_from_mach", || {
        let given = ("mach", mach);
        let out = check_air(given, static_pressure_pa, air_temperature_k, airspeeds)?;
        self::airspeeds(mach, static_pressure_pa, air_temperature_k, given, out)
    })
}

/// Every airspeed from a true airspeed (m/s) at a static pressure (Pa) and air
/// temperature (K).
///
/// # Safety
/// `airspeeds` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn psm_airspeeds_from_true_airspeed(
    true_airspeed_m_s: f64,
    static_pressure_pa: f64,
    air_temperature_k: f64,
    airspeeds: *mut PsmAirspeeds,
) -> PsmStatus {
    guard("psm_airspeeds_from_true_airspeed", || {
        let given = ("true_airspeed_m_s", true_airspeed_m_s);
        let out = check_air(given, static_pressure_pa, air_temperature_k, airspeeds)?;
        let mach = mach_from_true_airspeed(true_airspeed_m_s, air_temperature_k);
        self::airspeeds(mach, static_pressure_pa, air_temperature_k, given, out)
    })
}

/// Every airspeed from a calibrated airspeed (m/s) at a static pressure (Pa) and air
/// temperature (K).
///
/// # Safety
/// `airspeeds` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn psm_airspeeds_from_calibrated_airspeed(
    calibrated_airspeed_m_s: f64,
    static_pressure_pa: f64,
    air_temperature_k: f64,
    airspeeds: *mut PsmAirspeeds,
) -> PsmStatus {
    guard("psm_airspeeds_from_calibrated_airspeed", || {
        let given = ("calibrated_airspeed_m_s", calibrated_airspeed_m_s);
        let out = check_air(given, static_pressure_pa, air_temperature_k, airspeeds)?;
        let mach = mach_from_cas(calibrated_airspeed_m_s, static_pressure_pa);
        self::airspeeds(mach, static_pressure_pa, air_temperature_k, given, out)
    })
}

/// Every airspeed from an equivalent airspeed (m/s) at a static pressure (Pa) and air
/// temperature (K).
///
/// # Safety
/// `airspeeds` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn psm_airspeeds_from_equivalent_airspeed(
    equivalent_airspeed_m_s: f64,
    static_pressure_pa: f64,
    air_temperature_k: f64,
    airspeeds: *mut PsmAirspeeds,
) -> PsmStatus {
    guard("psm_airspeeds_from_equivalent_airspeed", || {
        let given = ("equivalent_airspeed_m_s", equivalent_airspeed_m_s);
        let out = check_air(given, static_pressure_pa, air_temperature_k, airspeeds)?;
        let mach = mach_from_eas(equivalent_airspeed_m_s, static_pressure_pa);
        self::airspeeds(mach, static_pressure_pa, air_temperature_k, given, out)
    })
}
