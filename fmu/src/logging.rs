//! Messages to the master's logger: the categories of modelDescription.xml, which of
//! them are on, and the printf-safe hand-over.
//!
//! Quiet by default: the status categories (warnings, discards, errors, fatal errors)
//! are on from fmi2Instantiate whatever `loggingOn` says; the call trace `logCalls`
//! only when a master names it in fmi2SetDebugLogging. A message is formatted only when
//! its category is on and a logger was given.

use crate::fmi2::*;
use crate::fmi3::fmi3LogMessageCallback;
use crate::variables::LOG_CATEGORIES;
use std::ffi::{c_int, CStr, CString};
use std::fmt;

/// Log category indices (positions in `LOG_CATEGORIES`).
pub const CAT_WARNING: usize = 0;
pub const CAT_DISCARD: usize = 1;
pub const CAT_ERROR: usize = 2;
pub const CAT_FATAL: usize = 3;
pub const CAT_CALLS: usize = 4;
/// Every declared category.
pub const ALL_CATEGORIES: u32 = (1 << LOG_CATEGORIES.len()) - 1;
/// The categories on by default, and after `fmi2SetDebugLogging(true)` with no list.
pub const STATUS_CATEGORIES: u32 =
    1 << CAT_WARNING | 1 << CAT_DISCARD | 1 << CAT_ERROR | 1 << CAT_FATAL;

/// The category of a message with this status.
fn category_of(status: Status) -> usize {
    match status {
        Status::Ok | Status::Pending => CAT_CALLS,
        Status::Warning => CAT_WARNING,
        Status::Discard => CAT_DISCARD,
        Status::Error => CAT_ERROR,
        Status::Fatal => CAT_FATAL,
    }
}

/// The master's logging function: FMI 2.0 (variadic, printf format, instance name) or
/// FMI 3.0 (plain text).
#[derive(Clone, Copy)]
pub enum Callback {
    Fmi2(fmi2CallbackLogger),
    Fmi3(fmi3LogMessageCallback),
}

/// The logger of one instance and its enabled categories.
pub struct Logger {
    callback: Option<Callback>,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    /// Bit i: category `LOG_CATEGORIES[i]` is on.
    pub mask: u32,
}

impl Logger {
    /// `loggingOn` of fmi2Instantiate changes nothing: the status categories are always
    /// on at first, `logCalls` never (FMI tools pass `loggingOn = true` routinely).
    pub fn new(
        callback: Option<fmi2CallbackLogger>,
        environment: fmi2ComponentEnvironment,
        instance_name: &CStr,
    ) -> Logger {
        Logger {
            callback: callback.map(Callback::Fmi2),
            environment,
            instance_name: instance_name.to_owned(),
            mask: STATUS_CATEGORIES,
        }
    }

    /// A logger for an FMI 3.0 instance.
    pub fn new_fmi3(
        callback: Option<fmi3LogMessageCallback>,
        environment: fmi2ComponentEnvironment,
        instance_name: &CStr,
    ) -> Logger {
        Logger {
            callback: callback.map(Callback::Fmi3),
            environment,
            instance_name: instance_name.to_owned(),
            mask: STATUS_CATEGORIES,
        }
    }

    /// Whether the master speaks FMI 3.0 (for the function names in messages).
    pub fn is_fmi3(&self) -> bool {
        matches!(self.callback, Some(Callback::Fmi3(_)))
    }

    /// The categories of fmi2Instantiate again (fmi2Reset).
    pub fn reset(&mut self) {
        self.mask = STATUS_CATEGORIES;
    }

    /// Whether a message of this status would reach the master.
    #[inline]
    pub fn enabled(&self, status: Status) -> bool {
        self.callback.is_some() && self.mask & (1 << category_of(status)) != 0
    }

    /// Sends a message if its category is on; formats it only then. Inline, so that
    /// a call with the category off costs the test alone (not even the arguments).
    #[inline(always)]
    pub fn log(&self, status: Status, message: fmt::Arguments) {
        if self.enabled(status) {
            self.send(status, message);
        }
    }

    #[inline(never)]
    #[cold]
    fn send(&self, status: Status, message: fmt::Arguments) {
        let category = LOG_CATEGORIES[category_of(status)].0;
        match self.callback {
            Some(Callback::Fmi2(f)) => log_to(
                Some(f),
                self.environment,
                &self.instance_name,
                status,
                category,
                &message.to_string(),
            ),
            Some(Callback::Fmi3(f)) => {
                let text = CString::new(message.to_string().replace('\0', " ")).unwrap_or_default();
                let category = CString::new(category).unwrap_or_default();
                // SAFETY: the callback was given by the master for this purpose; both
                // strings are valid NUL-terminated C strings that outlive the call.
                unsafe {
                    f(
                        self.environment,
                        status as c_int,
                        category.as_ptr(),
                        text.as_ptr(),
                    )
                };
            }
            None => {}
        }
    }

    /// fmi2SetDebugLogging: on with a list enables exactly the listed categories (FMI 2.0
    /// section 2.1.5), off with a list disables those; with an empty list, on gives the
    /// status categories (not `logCalls`, which must be named) and off silences all.
    /// An unknown or NULL name changes nothing.
    pub fn set_categories(&mut self, on: bool, categories: &[Option<&CStr>]) -> Result<(), String> {
        if categories.is_empty() {
            self.mask = if on { STATUS_CATEGORIES } else { 0 };
            return Ok(());
        }
        let mut mask = if on { 0 } else { self.mask };
        for c in categories {
            let Some(c) = c else {
                return Err("NULL category name".into());
            };
            let name = c.to_string_lossy();
            match LOG_CATEGORIES.iter().position(|(n, _)| *n == name) {
                Some(i) if on => mask |= 1 << i,
                Some(i) => mask &= !(1 << i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return Err(format!(
                        "unknown log category '{name}' (known: {})",
                        known.join(", ")
                    ));
                }
            }
        }
        self.mask = mask;
        Ok(())
    }
}

/// Replaces `%` by `%%` (the logger's message is a printf format) and NUL by a space.
pub fn escape_for_printf(message: &str) -> CString {
    let mut s = String::with_capacity(message.len() + 8);
    for c in message.chars() {
        match c {
            '%' => s.push_str("%%"),
            '\0' => s.push(' '),
            c => s.push(c),
        }
    }
    CString::new(s).unwrap_or_default()
}

/// Sends one message to an FMI logger (also used before an instance exists).
pub(crate) fn log_to(
    logger: Option<fmi2CallbackLogger>,
    environment: fmi2ComponentEnvironment,
    instance_name: &CStr,
    status: Status,
    category: &str,
    message: &str,
) {
    let Some(logger) = logger else { return };
    let message = escape_for_printf(message);
    let category = CString::new(category).unwrap_or_default();
    // SAFETY: the logger was given by the master for this purpose; every string is a
    // valid NUL-terminated C string that outlives the call; no variadic arguments are
    // passed and the message contains no conversion specification (all `%` doubled).
    unsafe {
        logger(
            environment,
            instance_name.as_ptr(),
            status as c_int,
            category.as_ptr(),
            message.as_ptr(),
        )
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printf_escaping() {
        assert_eq!(escape_for_printf("100% %s").to_str().unwrap(), "100%% %%s");
        assert_eq!(escape_for_printf("a\0b").to_str().unwrap(), "a b");
    }

    #[test]
    fn quiet_by_default_and_calls_only_when_named() {
        let mut l = Logger::new(None, std::ptr::null_mut(), c"test");
        assert_eq!(l.mask, STATUS_CATEGORIES);
        assert_eq!(l.mask & 1 << CAT_CALLS, 0);
        l.set_categories(true, &[Some(c"logStatusError")]).unwrap();
        assert_eq!(l.mask, 1 << CAT_ERROR);
        l.set_categories(true, &[Some(c"logCalls")]).unwrap();
        assert_eq!(l.mask, 1 << CAT_CALLS);
        l.set_categories(true, &[]).unwrap();
        assert_eq!(l.mask, STATUS_CATEGORIES);
        l.set_categories(true, &[Some(c"logCalls"), Some(c"logStatusWarning")])
            .unwrap();
        l.set_categories(false, &[Some(c"logCalls")]).unwrap();
        assert_eq!(l.mask, 1 << CAT_WARNING);
        // An unknown name changes nothing.
        let e = l
            .set_categories(true, &[Some(c"logCalls"), Some(c"x")])
            .unwrap_err();
        assert!(e.contains("unknown log category 'x'"), "{e}");
        assert_eq!(l.mask, 1 << CAT_WARNING);
        l.set_categories(false, &[]).unwrap();
        assert_eq!(l.mask, 0);
        l.reset();
        assert_eq!(l.mask, STATUS_CATEGORIES);
        assert_eq!(ALL_CATEGORIES, STATUS_CATEGORIES | 1 << CAT_CALLS);
    }

    /// A disabled category costs no formatting: the argument's Display is never run.
    #[test]
    fn nothing_is_formatted_when_a_category_is_off() {
        struct Bomb;
        impl fmt::Display for Bomb {
            fn fmt(&self, _: &mut fmt::Formatter<'_>) -> fmt::Result {
                panic!("formatted although the category is off")
            }
        }
        extern "C" fn never_called() {
            unreachable!()
        }
        // SAFETY: a function pointer of another signature, never called: the test
        // only needs a logger to be present for `enabled` to look at the mask.
        let sink: fmi2CallbackLogger =
            unsafe { std::mem::transmute::<extern "C" fn(), fmi2CallbackLogger>(never_called) };
        let mut l = Logger::new(Some(sink), std::ptr::null_mut(), c"test");
        assert!(!l.enabled(Status::Ok) && l.enabled(Status::Error));
        l.log(Status::Ok, format_args!("{}", Bomb));
        l.mask = 0;
        l.log(Status::Error, format_args!("{}", Bomb));
        let quiet = Logger::new(None, std::ptr::null_mut(), c"test");
        quiet.log(Status::Error, format_args!("{}", Bomb));
    }
}
