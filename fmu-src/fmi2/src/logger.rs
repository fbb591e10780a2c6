//! The importer's logger callback with the log categories of the layer.
//!
//! The callback is printf-style in many importers, so the layer always passes the format `"%s"`
//! and the pre-formatted message as its one argument. Errors are logged whatever the debug
//! logging settings; warnings and call traces only when logging is on and their category (or
//! `logAll`) is enabled.

use std::ffi::{CStr, CString};

use crate::c_types::{CallbackLogger, Fmi2ComponentEnvironment, Status};

/// The log categories declared in `<LogCategories>`: name and description.
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    (
        "logStatusError",
        "Errors (always logged, even with logging off)",
    ),
    ("logStatusWarning", "Warnings"),
    (
        "logCalls",
        "Every call of an fmi2 function with its arguments",
    ),
    ("logAll", "Everything"),
];

/// Index of a category in [`LOG_CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// `logStatusError`
    Error = 0,
    /// `logStatusWarning`
    Warning = 1,
    /// `logCalls`
    Calls = 2,
    /// `logAll`
    All = 3,
}

impl Category {
    fn c_name(self) -> &'static CStr {
        match self {
            Category::Error => c"logStatusError",
            Category::Warning => c"logStatusWarning",
            Category::Calls => c"logCalls",
            Category::All => c"logAll",
        }
    }
}

/// A category name given to `fmi2SetDebugLogging` that the layer does not declare.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown log category {0:?} (known: logStatusError, logStatusWarning, logCalls, logAll)")]
pub struct UnknownCategory(pub String);

/// The logger of one instance.
#[derive(Debug)]
pub struct Logger {
    callback: Option<CallbackLogger>,
    environment: Fmi2ComponentEnvironment,
    instance_name: CString,
    logging_on: bool,
    enabled: [bool; 4],
}

impl Logger {
    /// A logger calling `callback` with `environment` and `instance_name`; with `logging_on`
    /// every category is enabled (as `fmi2SetDebugLogging(c, loggingOn, 0, NULL)`).
    pub fn new(
        callback: Option<CallbackLogger>,
        environment: Fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Logger {
        Logger {
            callback,
            environment,
            instance_name: to_cstring(instance_name),
            logging_on,
            enabled: [logging_on; 4],
        }
    }

    /// `fmi2SetDebugLogging`: no categories sets all of them to `on`; otherwise the named ones.
    /// An unknown name changes nothing and is an error.
    pub fn set_debug_logging<S: AsRef<str>>(
        &mut self,
        on: bool,
        categories: &[S],
    ) -> Result<(), UnknownCategory> {
        let mut indices = Vec::with_capacity(categories.len());
        for c in categories {
            let c = c.as_ref();
            match LOG_CATEGORIES.iter().position(|(n, _)| *n == c) {
                Some(i) => indices.push(i),
                None => return Err(UnknownCategory(c.to_owned())),
            }
        }
        self.logging_on = on;
        if indices.is_empty() {
            self.enabled = [on; 4];
        } else {
            for i in indices {
                self.enabled[i] = on;
            }
        }
        Ok(())
    }

    /// True when a message of `category` would reach the callback.
    pub fn enabled(&self, category: Category) -> bool {
        category == Category::Error
            || (self.logging_on
                && (self.enabled[category as usize] || self.enabled[Category::All as usize]))
    }

    /// Log `message` with `status` under `category`, if enabled.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.enabled(category) {
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        let message = to_cstring(message);
        // SAFETY: the callback is the importer's logger from fmi2CallbackFunctions; every pointer
        // passed is a valid NUL-terminated string that outlives the call, and the format "%s"
        // consumes exactly the one string argument given.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status.as_c(),
                category.c_name().as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }

    /// Log an error (always delivered).
    pub fn error(&self, message: &str) {
        self.log(Status::Error, Category::Error, message);
    }

    /// Log a call trace built only when `logCalls` is enabled.
    pub fn call(&self, message: impl FnOnce() -> String) {
        if self.enabled(Category::Calls) {
            self.log(Status::Ok, Category::Calls, &message());
        }
    }
}

/// A C string of `s` with interior NULs replaced (messages must never be dropped).
pub fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', "\\0")).unwrap_or_default()
}
