//! Bit-sets that say why a result is outside the model's validity or the aircraft's
//! operating envelope. One source of truth for the C header and the FMU
//! (`model_status`, `envelope_status`).

use std::fmt;

/// Out-of-model conditions of one evaluated point (a result is still given).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, serde::Serialize)]
pub struct ModelFlags(pub u32);

impl ModelFlags {
    /// Mach number below 0.2: Eqs (26)–(28) are fitted for M ≥ 0.2.
    pub const MACH_BELOW_RANGE: ModelFlags = ModelFlags(1 << 0);
    /// Mach number above the maximum operating Mach number M_MO (Table 2).
    pub const MACH_ABOVE_MMO: ModelFlags = ModelFlags(1 << 1);
    /// C_T/(C_T)_ηB below 0.3: η_o from the Appendix C polynomial (Eq. C1).
    pub const THRUST_BELOW_EQ24_RANGE: ModelFlags = ModelFlags(1 << 2);
    /// C_T/(C_T)_ηB at or above 1.8: Eq. (24) extrapolated beyond Eq. (23).
    pub const THRUST_ABOVE_EQ24_RANGE: ModelFlags = ModelFlags(1 << 3);
    /// Required thrust is zero or negative: the engine model does not apply.
    pub const THRUST_NOT_POSITIVE: ModelFlags = ModelFlags(1 << 4);
    /// Fuel flow was raised to the flight-idle value of Eq. (65) (Section 7).
    pub const FLIGHT_IDLE: ModelFlags = ModelFlags(1 << 5);
    /// Below FL30: flaps and undercarriage are likely deployed; clean polar invalid.
    pub const BELOW_CLEAN_ALTITUDE: ModelFlags = ModelFlags(1 << 6);
    /// Mass-loss iteration of Eq. (13) did not converge (last iterate used).
    pub const MASS_LOSS_NOT_CONVERGED: ModelFlags = ModelFlags(1 << 7);
    /// Lift coefficient above the low-speed maximum usable value 1.8 (C_L)_DO (Eq. D5).
    pub const LIFT_ABOVE_MAXIMUM: ModelFlags = ModelFlags(1 << 8);

    /// Every flag with its short name, in bit order (for text output and docs).
    pub const ALL: [(ModelFlags, &'static str); 9] = [
        (Self::MACH_BELOW_RANGE, "mach_below_range"),
        (Self::MACH_ABOVE_MMO, "mach_above_mmo"),
        (Self::THRUST_BELOW_EQ24_RANGE, "thrust_below_eq24_range"),
        (Self::THRUST_ABOVE_EQ24_RANGE, "thrust_above_eq24_range"),
        (Self::THRUST_NOT_POSITIVE, "thrust_not_positive"),
        (Self::FLIGHT_IDLE, "flight_idle"),
        (Self::BELOW_CLEAN_ALTITUDE, "below_clean_altitude"),
        (Self::MASS_LOSS_NOT_CONVERGED, "mass_loss_not_converged"),
        (Self::LIFT_ABOVE_MAXIMUM, "lift_above_maximum"),
    ];

    pub const fn empty() -> Self {
        ModelFlags(0)
    }
    pub const fn bits(self) -> u32 {
        self.0
    }
    pub const fn contains(self, other: ModelFlags) -> bool {
        self.0 & other.0 == other.0
    }
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }
    pub fn insert(&mut self, other: ModelFlags) {
        self.0 |= other.0;
    }
}

impl std::ops::BitOr for ModelFlags {
    type Output = ModelFlags;
    fn bitor(self, rhs: ModelFlags) -> ModelFlags {
        ModelFlags(self.0 | rhs.0)
    }
}

impl fmt::Display for ModelFlags {
    /// Names joined with `|`, or empty for no flag.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_names(f, self.0, &Self::ALL.map(|(b, n)| (b.0, n)))
    }
}

/// Operating limits (Section 5) that one flight state violates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, serde::Serialize)]
pub struct LimitFlags(pub u32);

impl LimitFlags {
    /// Above the 1.3 g manoeuvre (buffet) boundary, Eq. (47) with Appendix D.
    pub const MANOEUVRE: LimitFlags = LimitFlags(1 << 0);
    /// Required thrust exceeds the maximum continuous climb thrust, Eq. (E6).
    pub const THRUST: LimitFlags = LimitFlags(1 << 1);
    /// Above the service ceiling for this Mach number (300 ft/min residual climb, Eq. E2).
    pub const SERVICE_CEILING: LimitFlags = LimitFlags(1 << 2);
    /// Above the maximum certified flight level (FL)_MO, Eq. (58).
    pub const CABIN_PRESSURE: LimitFlags = LimitFlags(1 << 3);
    /// Faster than the maximum operating equivalent airspeed (V_EAS)_MO, Eqs (59)–(63).
    pub const MAX_EAS: LimitFlags = LimitFlags(1 << 4);
    /// Faster than M_MO (Table 2).
    pub const MAX_MACH: LimitFlags = LimitFlags(1 << 5);
    /// Faster than 250 kt CAS below FL100, Eq. (64).
    pub const ATC_250_KT: LimitFlags = LimitFlags(1 << 6);

    pub const ALL: [(LimitFlags, &'static str); 7] = [
        (Self::MANOEUVRE, "manoeuvre"),
        (Self::THRUST, "thrust"),
        (Self::SERVICE_CEILING, "service_ceiling"),
        (Self::CABIN_PRESSURE, "cabin_pressure"),
        (Self::MAX_EAS, "max_eas"),
        (Self::MAX_MACH, "max_mach"),
        (Self::ATC_250_KT, "atc_250_kt"),
    ];

    pub const fn empty() -> Self {
        LimitFlags(0)
    }
    pub const fn bits(self) -> u32 {
        self.0
    }
    pub const fn contains(self, other: LimitFlags) -> bool {
        self.0 & other.0 == other.0
    }
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }
    pub fn insert(&mut self, other: LimitFlags) {
        self.0 |= other.0;
    }
}

impl std::ops::BitOr for LimitFlags {
    type Output = LimitFlags;
    fn bitor(self, rhs: LimitFlags) -> LimitFlags {
        LimitFlags(self.0 | rhs.0)
    }
}

impl fmt::Display for LimitFlags {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_names(f, self.0, &Self::ALL.map(|(b, n)| (b.0, n)))
    }
}

fn write_names(f: &mut fmt::Formatter<'_>, bits: u32, names: &[(u32, &str)]) -> fmt::Result {
    let mut first = true;
    for (bit, name) in names {
        if bits & bit != 0 {
            if !first {
                f.write_str("|")?;
            }
            f.write_str(name)?;
            first = false;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_joins_names() {
        let f = ModelFlags::FLIGHT_IDLE | ModelFlags::MACH_BELOW_RANGE;
        assert_eq!(f.to_string(), "mach_below_range|flight_idle");
        assert_eq!(LimitFlags::empty().to_string(), "");
        assert!(f.contains(ModelFlags::FLIGHT_IDLE));
    }

    #[test]
    fn bits_are_distinct() {
        let mut seen = 0u32;
        for (b, _) in ModelFlags::ALL {
            assert_eq!(seen & b.0, 0);
            seen |= b.0;
        }
        let mut seen = 0u32;
        for (b, _) in LimitFlags::ALL {
            assert_eq!(seen & b.0, 0);
            seen |= b.0;
        }
    }
}
