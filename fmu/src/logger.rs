//! Messages to the importer's logger callback.
//!
//! Both FMI versions get the message through a `"%s"` format (FMI 2.0's logger is printf-like;
//! passing the message itself as the format would let a `%` in an instance name or a number
//! read arbitrary varargs). The instance name is copied at instantiation, since the importer
//! may free its string as soon as `fmi2Instantiate` returns.

use std::ffi::{c_char, CString};

use crate::fmi2_types::{fmi2CallbackLogger, fmi2ComponentEnvironment};
use fmi_sys::fmi3::{fmi3InstanceEnvironment, fmi3LogMessageCallback};

/// FMU-side status, mapped onto fmi2Status / fmi3Status (same numbering, Pending omitted).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// All well.
    Ok = 0,
    /// Result valid but degraded.
    Warning = 1,
    /// Step not taken; retry possible.
    Discard = 2,
    /// Call refused; instance still usable.
    Error = 3,
    /// Instance unusable (only freeInstance remains).
    Fatal = 4,
}

/// Log categories declared in modelDescription.xml.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Degraded but valid results (table clamped, low airspeed, ...).
    Warning = 0,
    /// Refused calls and why.
    Error = 1,
    /// Unrecoverable errors (a caught panic).
    Fatal = 2,
    /// Informational trace of mode changes.
    Events = 3,
}

/// (name, description) of each [`Category`], in discriminant order.
pub const CATEGORIES: [(&str, &str); 4] = [
    (
        "logStatusWarning",
        "Results that are valid but degraded: a table clamped, airspeed below the model minimum",
    ),
    ("logStatusError", "Calls that were refused, with the reason"),
    (
        "logStatusFatal",
        "Unrecoverable errors; the instance can only be freed",
    ),
    (
        "logEvents",
        "Mode changes: initialization, termination, reset, FMU state restored",
    ),
];

/// The importer's callback, per FMI version.
#[derive(Clone, Copy, Debug)]
pub enum Sink {
    /// No callback given: messages are dropped.
    None,
    /// FMI 2.0 variadic logger.
    Fmi2 {
        /// Callback.
        logger: fmi2CallbackLogger,
        /// Passed back unchanged.
        env: fmi2ComponentEnvironment,
    },
    /// FMI 3.0 logMessage.
    Fmi3 {
        /// Callback.
        log: fmi3LogMessageCallback,
        /// Passed back unchanged.
        env: fmi3InstanceEnvironment,
    },
}

/// An instance's logger: the callback, the copied instance name, and which categories are on.
#[derive(Debug)]
pub struct Logger {
    sink: Sink,
    instance_name: CString,
    logging_on: bool,
    enabled: [bool; CATEGORIES.len()],
}

/// Replace NUL bytes (which C strings cannot hold) so that no message is lost.
pub fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', "\\0")).unwrap_or_default()
}

impl Logger {
    /// A logger; `instance_name` is copied.
    pub fn new(sink: Sink, instance_name: &str, logging_on: bool) -> Logger {
        Logger {
            sink,
            instance_name: to_cstring(instance_name),
            logging_on,
            enabled: [true; CATEGORIES.len()],
        }
    }

    /// The instance name as copied at instantiation.
    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("")
    }

    /// `fmiSetDebugLogging`: with no categories, all are switched to `on`; otherwise the named
    /// ones are switched and `on` becomes the master switch. Unknown names are an error
    /// (nothing is changed then).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut idx = Vec::with_capacity(categories.len());
        for c in categories {
            match CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(i) => idx.push(i),
                None => return Err(format!("unknown log category \"{c}\"")),
            }
        }
        self.logging_on = on;
        if idx.is_empty() {
            self.enabled = [on; CATEGORIES.len()];
        } else {
            for i in idx {
                self.enabled[i] = on;
            }
        }
        Ok(())
    }

    /// True when a message of `category` at `status` would reach the callback. Errors and
    /// fatal errors always do, so that a refused call is never silent.
    pub fn wants(&self, status: Status, category: Category) -> bool {
        if matches!(self.sink, Sink::None) {
            return false;
        }
        status >= Status::Error || (self.logging_on && self.enabled[category as usize])
    }

    /// Send `message` (built only when wanted).
    pub fn log_with(&self, status: Status, category: Category, message: impl FnOnce() -> String) {
        if self.wants(status, category) {
            self.emit(status, category, &message());
        }
    }

    /// Send `message`.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if self.wants(status, category) {
            self.emit(status, category, message);
        }
    }

    fn emit(&self, status: Status, category: Category, message: &str) {
        let msg = to_cstring(message);
        let cat = to_cstring(CATEGORIES[category as usize].0);
        const FMT: &[u8] = b"%s\0";
        match self.sink {
            Sink::None => {}
            Sink::Fmi2 {
                logger: Some(f),
                env,
            } => {
                // SAFETY: the importer gave us this callback for exactly this use; every
                // string is NUL-terminated and outlives the call; the format consumes one
                // `char*` vararg, which we pass.
                unsafe {
                    f(
                        env,
                        self.instance_name.as_ptr(),
                        status as i32 as _,
                        cat.as_ptr(),
                        FMT.as_ptr() as *const c_char,
                        msg.as_ptr(),
                    )
                }
            }
            Sink::Fmi3 { log: Some(f), env } => {
                // SAFETY: as above; FMI 3.0's callback is not variadic.
                unsafe { f(env, status as i32 as _, cat.as_ptr(), msg.as_ptr()) }
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn debug_logging_rejects_unknown_categories_and_changes_nothing() {
        let mut l = Logger::new(Sink::None, "a", false);
        assert!(l
            .set_debug_logging(true, &["logStatusWarning", "nope"])
            .is_err());
        assert!(!l.logging_on);
        l.set_debug_logging(true, &["logEvents"]).unwrap();
        assert!(l.logging_on && l.enabled[Category::Events as usize]);
        l.set_debug_logging(false, &[]).unwrap();
        assert!(l.enabled.iter().all(|e| !e));
    }

    #[test]
    fn nul_bytes_survive() {
        assert_eq!(to_cstring("a\0b").to_str().unwrap(), "a\\0b");
    }
}
