//! The bits of `model_flags` and `limit_flags`, as C enums. Generated from the core's
//! flag tables (`psmodel::flags`) by `capi/src/tests/flags_mirror.rs`; do not edit:
//! regenerate with `cargo test -p psmodel-capi regenerate -- --ignored`.

use psmodel::flags::{LimitFlags, ModelFlags};

/// Bits of `PsmPointResult.model_flags`: out-of-model conditions (a result is still given).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmModelFlag {
    /// Mach number below 0.2: Eqs (26)–(28) are fitted for M ≥ 0.2.
    MachBelowRange = 1 << 0,
    /// Mach number above the maximum operating Mach number M_MO (Table 2).
    MachAboveMmo = 1 << 1,
    /// C_T/(C_T)_ηB below 0.3: η_o from the Appendix C polynomial (Eq. C1).
    ThrustBelowEq24Range = 1 << 2,
    /// C_T/(C_T)_ηB at or above 1.8: Eq. (24) beyond Eq. (23), held at its 1.8 value.
    ThrustAboveEq24Range = 1 << 3,
    /// Required thrust is zero or negative: the engine model does not apply.
    ThrustNotPositive = 1 << 4,
    /// Fuel flow was raised to the flight-idle value of Eq. (65) (Section 7).
    FlightIdle = 1 << 5,
    /// Below FL30: flaps and undercarriage likely deployed; the clean polar is invalid.
    BelowCleanAltitude = 1 << 6,
    /// The mass-loss iteration of Eq. (13) did not converge (last iterate used).
    MassLossNotConverged = 1 << 7,
    /// Lift coefficient above the low-speed maximum usable value 1.8 (C_L)_DO (Eq. D5).
    LiftAboveMaximum = 1 << 8,
}

impl PsmModelFlag {
    /// Every C flag with the core flag's short name (the C name is its upper case).
    pub const ALL: [(PsmModelFlag, &'static str); 9] = [
        (PsmModelFlag::MachBelowRange, "mach_below_range"),
        (PsmModelFlag::MachAboveMmo, "mach_above_mmo"),
        (
            PsmModelFlag::ThrustBelowEq24Range,
            "thrust_below_eq24_range",
        ),
        (
            PsmModelFlag::ThrustAboveEq24Range,
            "thrust_above_eq24_range",
        ),
        (PsmModelFlag::ThrustNotPositive, "thrust_not_positive"),
        (PsmModelFlag::FlightIdle, "flight_idle"),
        (PsmModelFlag::BelowCleanAltitude, "below_clean_altitude"),
        (
            PsmModelFlag::MassLossNotConverged,
            "mass_loss_not_converged",
        ),
        (PsmModelFlag::LiftAboveMaximum, "lift_above_maximum"),
    ];
}

const _: () = {
    assert!(PsmModelFlag::MachBelowRange as u32 == ModelFlags::MACH_BELOW_RANGE.bits());
    assert!(PsmModelFlag::MachAboveMmo as u32 == ModelFlags::MACH_ABOVE_MMO.bits());
    assert!(
        PsmModelFlag::ThrustBelowEq24Range as u32 == ModelFlags::THRUST_BELOW_EQ24_RANGE.bits()
    );
    assert!(
        PsmModelFlag::ThrustAboveEq24Range as u32 == ModelFlags::THRUST_ABOVE_EQ24_RANGE.bits()
    );
    assert!(PsmModelFlag::ThrustNotPositive as u32 == ModelFlags::THRUST_NOT_POSITIVE.bits());
    assert!(PsmModelFlag::FlightIdle as u32 == ModelFlags::FLIGHT_IDLE.bits());
    assert!(PsmModelFlag::BelowCleanAltitude as u32 == ModelFlags::BELOW_CLEAN_ALTITUDE.bits());
    assert!(
        PsmModelFlag::MassLossNotConverged as u32 == ModelFlags::MASS_LOSS_NOT_CONVERGED.bits()
    );
    assert!(PsmModelFlag::LiftAboveMaximum as u32 == ModelFlags::LIFT_ABOVE_MAXIMUM.bits());
    assert!(PsmModelFlag::ALL.len() == ModelFlags::ALL.len());
};

/// Bits of a limit-flags value: the operating limits (Section 5) a point violates.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PsmLimitFlag {
    /// Above the 1.3 g manoeuvre (buffet) boundary, Eq. (47) with Appendix D.
    Manoeuvre = 1 << 0,
    /// Required thrust above the maximum continuous climb thrust, Eq. (E6).
    Thrust = 1 << 1,
    /// Above the service ceiling for this Mach number (300 ft/min residual climb, Eq. E2).
    ServiceCeiling = 1 << 2,
    /// Above the maximum certified flight level (FL)_MO, Eq. (58).
    CabinPressure = 1 << 3,
    /// Faster than the maximum operating equivalent airspeed (V_EAS)_MO, Eqs (59)–(63).
    MaxEas = 1 << 4,
    /// Faster than M_MO (Table 2).
    MaxMach = 1 << 5,
    /// Faster than 250 kt CAS below FL100, Eq. (64).
    #[allow(non_camel_case_types)]
    Atc_250_Kt = 1 << 6,
}

impl PsmLimitFlag {
    /// Every C flag with the core flag's short name (the C name is its upper case).
    pub const ALL: [(PsmLimitFlag, &'static str); 7] = [
        (PsmLimitFlag::Manoeuvre, "manoeuvre"),
        (PsmLimitFlag::Thrust, "thrust"),
        (PsmLimitFlag::ServiceCeiling, "service_ceiling"),
        (PsmLimitFlag::CabinPressure, "cabin_pressure"),
        (PsmLimitFlag::MaxEas, "max_eas"),
        (PsmLimitFlag::MaxMach, "max_mach"),
        (PsmLimitFlag::Atc_250_Kt, "atc_250_kt"),
    ];
}

const _: () = {
    assert!(PsmLimitFlag::Manoeuvre as u32 == LimitFlags::MANOEUVRE.bits());
    assert!(PsmLimitFlag::Thrust as u32 == LimitFlags::THRUST.bits());
    assert!(PsmLimitFlag::ServiceCeiling as u32 == LimitFlags::SERVICE_CEILING.bits());
    assert!(PsmLimitFlag::CabinPressure as u32 == LimitFlags::CABIN_PRESSURE.bits());
    assert!(PsmLimitFlag::MaxEas as u32 == LimitFlags::MAX_EAS.bits());
    assert!(PsmLimitFlag::MaxMach as u32 == LimitFlags::MAX_MACH.bits());
    assert!(PsmLimitFlag::Atc_250_Kt as u32 == LimitFlags::ATC_250_KT.bits());
    assert!(PsmLimitFlag::ALL.len() == LimitFlags::ALL.len());
};
