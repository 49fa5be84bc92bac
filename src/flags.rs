//! Bit-sets that say why a result is outside the model's validity or the aircraft's
//! operating envelope. One source of truth for the C header and the FMU
//! (`model_status`, `envelope_status`).

use std::fmt;

/// Declares a bit-set type from one table: each flag's doc comment, constant, bit and
/// short name. The table gives the constants, `ALL` (flag and short name, in bit order),
/// `DESCRIPTIONS` (the doc comments, for the C header and the FMU's documentation),
/// `Display` (the names joined with `|`) and the set operations; the C header's enum
/// (`capi/src/flags.rs`) is generated from `ALL` and `DESCRIPTIONS`.
macro_rules! flag_set {
    (
        $(#[$meta:meta])*
        pub struct $name:ident;
        $( $(#[doc = $doc:literal])+ $flag:ident = 1 << $bit:literal, $text:literal; )*
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, serde::Serialize)]
        pub struct $name(pub u32);

        impl $name {
            $( $(#[doc = $doc])+ pub const $flag: $name = $name(1 << $bit); )*

            /// Every flag with its short name, in bit order (for text output and docs).
            pub const ALL: [($name, &'static str); flag_set!(@count $($flag)*)] =
                [$(($name::$flag, $text)),*];

            /// The description of each flag of `ALL`, in the same order.
            pub const DESCRIPTIONS: [&'static str; flag_set!(@count $($flag)*)] =
                [$(concat!($($doc),+)),*];

            pub const fn empty() -> Self {
                $name(0)
            }
            pub const fn bits(self) -> u32 {
                self.0
            }
            pub const fn contains(self, other: $name) -> bool {
                self.0 & other.0 == other.0
            }
            pub const fn is_empty(self) -> bool {
                self.0 == 0
            }
            pub fn insert(&mut self, other: $name) {
                self.0 |= other.0;
            }
        }

        impl std::ops::BitOr for $name {
            type Output = $name;
            fn bitor(self, rhs: $name) -> $name {
                $name(self.0 | rhs.0)
            }
        }

        impl fmt::Display for $name {
            /// Names joined with `|`, or empty for no flag.
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write_names(f, self.0, &Self::ALL.map(|(b, n)| (b.0, n)))
            }
        }
    };
    (@count) => { 0 };
    (@count $head:ident $($tail:ident)*) => { 1 + flag_set!(@count $($tail)*) };
}

flag_set! {
    /// Out-of-model conditions of one evaluated point (a result is still given).
    pub struct ModelFlags;
    /// Mach number below 0.2: Eqs (26)–(28) are fitted for M ≥ 0.2.
    MACH_BELOW_RANGE = 1 << 0, "mach_below_range";
    /// Mach number above the maximum operating Mach number M_MO (Table 2).
    MACH_ABOVE_MMO = 1 << 1, "mach_above_mmo";
    /// C_T/(C_T)_ηB below 0.3: η_o from the Appendix C polynomial (Eq. C1).
    THRUST_BELOW_EQ24_RANGE = 1 << 2, "thrust_below_eq24_range";
    /// C_T/(C_T)_ηB at or above 1.8: Eq. (24) beyond Eq. (23), held at its 1.8 value.
    THRUST_ABOVE_EQ24_RANGE = 1 << 3, "thrust_above_eq24_range";
    /// Required thrust is zero or negative: the engine model does not apply.
    THRUST_NOT_POSITIVE = 1 << 4, "thrust_not_positive";
    /// Fuel flow was raised to the flight-idle value of Eq. (65) (Section 7).
    FLIGHT_IDLE = 1 << 5, "flight_idle";
    /// Below FL30: flaps and undercarriage likely deployed; the clean polar is invalid.
    BELOW_CLEAN_ALTITUDE = 1 << 6, "below_clean_altitude";
    /// The mass-loss iteration of Eq. (13) did not converge (last iterate used).
    MASS_LOSS_NOT_CONVERGED = 1 << 7, "mass_loss_not_converged";
    /// Lift coefficient above the low-speed maximum usable value 1.8 (C_L)_DO (Eq. D5).
    LIFT_ABOVE_MAXIMUM = 1 << 8, "lift_above_maximum";
}

flag_set! {
    /// Operating limits (Section 5) that one flight state violates.
    pub struct LimitFlags;
    /// Above the 1.3 g manoeuvre (buffet) boundary, Eq. (47) with Appendix D.
    MANOEUVRE = 1 << 0, "manoeuvre";
    /// Required thrust above the maximum continuous climb thrust, Eq. (E6).
    THRUST = 1 << 1, "thrust";
    /// Above the service ceiling for this Mach number (300 ft/min residual climb, Eq. E2).
    SERVICE_CEILING = 1 << 2, "service_ceiling";
    /// Above the maximum certified flight level (FL)_MO, Eq. (58).
    CABIN_PRESSURE = 1 << 3, "cabin_pressure";
    /// Faster than the maximum operating equivalent airspeed (V_EAS)_MO, Eqs (59)–(63).
    MAX_EAS = 1 << 4, "max_eas";
    /// Faster than M_MO (Table 2).
    MAX_MACH = 1 << 5, "max_mach";
    /// Faster than 250 kt CAS below FL100, Eq. (64).
    ATC_250_KT = 1 << 6, "atc_250_kt";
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
