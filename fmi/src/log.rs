//! Messages to the importer: through the logger of the callback functions it gave
//! `fmi2Instantiate`, under the instance's name, in the log categories the description lists.

use crate::ffi::{CallbackFunctions, ComponentEnvironment, Logger, Status};
use std::ffi::{CStr, CString, c_int};

/// The log categories, as `<LogCategories>` lists them: name and description.
pub const CATEGORIES: [(&str, &str); 2] = [
    (
        "logStatusError",
        "Every call that returns fmi2Error, with what was wrong and what to do (always logged)",
    ),
    (
        "logCalls",
        "Each state change of the instance (when debug logging is on)",
    ),
];

/// Where one instance's messages go.
#[derive(Debug, Clone)]
pub struct Log {
    logger: Option<Logger>,
    environment: ComponentEnvironment,
    instance: CString,
    /// Whether `logCalls` messages are sent (`fmi2SetDebugLogging`, `loggingOn`).
    pub debug: bool,
}

impl Log {
    /// The log of the instance `instance` with the importer's `callbacks`.
    pub fn new(callbacks: &CallbackFunctions, instance: &str, debug: bool) -> Log {
        Log {
            logger: callbacks.logger,
            environment: callbacks.component_environment,
            instance: c_string(instance),
            debug,
        }
    }

    /// Logs `message` as an error (category `logStatusError`), whatever the debug setting.
    pub fn error(&self, message: &str) {
        self.emit(Status::Error, c"logStatusError", message);
    }

    /// Logs `message` in `logCalls` when debug logging is on.
    pub fn call(&self, message: &str) {
        if self.debug {
            self.emit(Status::Ok, c"logCalls", message);
        }
    }

    fn emit(&self, status: Status, category: &CStr, message: &str) {
        let Some(logger) = self.logger else { return };
        // The message is a printf format: a literal `%` is written `%%`.
        let text = c_string(&message.replace('%', "%%"));
        // SAFETY: the importer's logger, called as fmi2CallbackLogger is declared, with
        // NUL-terminated strings that live through the call and no format arguments.
        unsafe {
            logger(
                self.environment,
                self.instance.as_ptr(),
                status as c_int,
                category.as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

/// `text` as a C string, any NUL byte dropped.
pub fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "")).unwrap_or_default()
}
