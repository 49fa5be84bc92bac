//! The FMI 2.0 Co-Simulation state machine: the states and, per function, the states
//! in which it may be called (FMI 2.0 section 4.2.4), as bit masks.

/// The states of FMI 2.0 section 4.2.4 (synchronous DoStep: no stepInProgress or
/// stepCanceled). Each is one bit so that a function's allowed states are a mask.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Mode {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 4,
    StepFailed = 8,
    Terminated = 16,
    Error = 32,
    Fatal = 64,
}

impl Mode {
    pub const ALL: [Mode; 7] = [
        Mode::Instantiated,
        Mode::InitializationMode,
        Mode::StepComplete,
        Mode::StepFailed,
        Mode::Terminated,
        Mode::Error,
        Mode::Fatal,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "Instantiated",
            Mode::InitializationMode => "InitializationMode",
            Mode::StepComplete => "StepComplete",
            Mode::StepFailed => "StepFailed",
            Mode::Terminated => "Terminated",
            Mode::Error => "Error",
            Mode::Fatal => "Fatal",
        }
    }

    /// The mode of a serialised code, if it is one.
    pub fn from_code(code: u8) -> Option<Mode> {
        Mode::ALL.into_iter().find(|m| *m as u8 == code)
    }

    /// Whether this mode is one of `mask`.
    #[inline]
    pub fn is_in(self, mask: u8) -> bool {
        self as u8 & mask != 0
    }

    /// The names of the modes of `mask`, comma-separated (for messages).
    pub fn names_of(mask: u8) -> String {
        let names: Vec<&str> = Mode::ALL
            .iter()
            .filter(|m| m.is_in(mask))
            .map(|m| m.name())
            .collect();
        names.join(", ")
    }
}

/// Allowed-state masks, one per function (FMI 2.0 section 4.2.4 table).
pub mod allowed {
    use super::Mode::{self, *};
    const fn m(modes: &[Mode]) -> u8 {
        let mut mask = 0;
        let mut i = 0;
        while i < modes.len() {
            mask |= modes[i] as u8;
            i += 1;
        }
        mask
    }
    pub const SETUP_EXPERIMENT: u8 = m(&[Instantiated]);
    pub const ENTER_INITIALIZATION: u8 = m(&[Instantiated]);
    pub const EXIT_INITIALIZATION: u8 = m(&[InitializationMode]);
    pub const DO_STEP: u8 = m(&[StepComplete]);
    pub const TERMINATE: u8 = m(&[StepComplete, StepFailed]);
    pub const RESET: u8 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    pub const GET: u8 = m(&[
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    pub const SET: u8 = m(&[Instantiated, InitializationMode, StepComplete]);
    pub const GET_FMU_STATE: u8 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
    ]);
    pub const FMU_STATE: u8 = RESET;
    pub const DEBUG_LOGGING: u8 = RESET;
    pub const STATUS: u8 = m(&[StepComplete, StepFailed, Terminated]);
    pub const DERIVATIVES: u8 = m(&[InitializationMode, StepComplete]);
    pub const CANCEL_STEP: u8 = m(&[StepComplete, StepFailed]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip_and_names_list_the_mask() {
        for m in Mode::ALL {
            assert_eq!(Mode::from_code(m as u8), Some(m));
        }
        assert_eq!(Mode::from_code(3), None);
        assert_eq!(
            Mode::names_of(allowed::TERMINATE),
            "StepComplete, StepFailed"
        );
        assert!(!Mode::Error.is_in(allowed::SET));
    }
}
