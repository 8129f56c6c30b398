//! Logging to the importer's callback, by category.

// The environment pointer is the importer's, handed back to its callback, never dereferenced here.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use super::types::*;
use super::types3::{Fmi3InstanceEnvironment, Fmi3LogMessageCallback};
use std::ffi::CString;

/// Log categories the FMU reports under.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Initialisation, reset, termination and state save/restore"),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    ("logStatusDiscard", "Steps the integrator could not complete (fmi2Discard)"),
    ("logStatusError", "Calls that return fmi2Error: bad arguments, illegal call sequence"),
    ("logStatusFatal", "Calls that return fmi2Fatal"),
    ("logAll", "Every call"),
];

pub const CAT_EVENTS: usize = 0;
pub const CAT_ALL: usize = 5;

/// Sends one already formatted message to the importer's logger, if it has one.
pub fn log_raw(logger: Fmi2CallbackLogger, environment: Fmi2ComponentEnvironment, name: &str, status: Status, category: &str, message: &str) {
    let Some(logger) = logger else { return };
    let clean = |s: &str| CString::new(s.replace('\0', " ")).expect("NULs removed");
    let (name, category, message) = (clean(name), clean(category), clean(message));
    // The message goes through "%s" so that a '%' in it is never read as a format.
    unsafe { logger(environment, name.as_ptr(), status as i32, category.as_ptr(), c"%s".as_ptr(), message.as_ptr()) };
}

/// Sends one message to an FMI 3.0 importer's logger, if it has one.
pub fn log_raw3(logger: Fmi3LogMessageCallback, environment: Fmi3InstanceEnvironment, status: Status, category: &str, message: &str) {
    let Some(logger) = logger else { return };
    let clean = |s: &str| CString::new(s.replace('\0', " ")).expect("NULs removed");
    let (category, message) = (clean(category), clean(message));
    unsafe { logger(environment, status, category.as_ptr(), message.as_ptr()) };
}

/// The importer's logger, of the standard it instantiated the FMU through.
#[derive(Clone, Copy)]
pub enum Callback {
    Fmi2(Fmi2CallbackLogger),
    Fmi3(Fmi3LogMessageCallback),
}

/// An instance's logger: the importer's callback and the enabled categories.
pub struct Logger {
    pub name: String,
    callback: Callback,
    environment: Fmi2ComponentEnvironment,
    /// Enabled log categories, in the order of `LOG_CATEGORIES`.
    categories: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    pub fn new(name: String, callback: Callback, environment: Fmi2ComponentEnvironment, logging_on: bool) -> Self {
        let mut categories = [true; LOG_CATEGORIES.len()];
        categories[CAT_EVENTS] = logging_on;
        categories[CAT_ALL] = logging_on;
        Logger { name, callback, environment, categories }
    }

    pub fn enabled(&self, category: usize) -> bool {
        self.categories[category]
    }

    pub fn log(&self, status: Status, category: usize, message: &str) {
        if self.categories[category] {
            match self.callback {
                Callback::Fmi2(callback) => log_raw(callback, self.environment, &self.name, status, LOG_CATEGORIES[category].0, message),
                // FMI 3.0's logger has no instance name: the environment tells the instances apart
                Callback::Fmi3(callback) => log_raw3(callback, self.environment, status, LOG_CATEGORIES[category].0, message),
            }
        }
    }

    /// Logs under the category of the status.
    pub fn log_status(&self, status: Status, message: &str) {
        let category = match status {
            Status::Ok | Status::Pending => CAT_ALL,
            Status::Warning => 1,
            Status::Discard => 2,
            Status::Error => 3,
            Status::Fatal => 4,
        };
        self.log(status, category, message);
    }

    /// Enables or disables categories by name (all when `names` is empty).
    pub fn set_categories(&mut self, on: bool, names: &[String]) -> Result<(), String> {
        if names.is_empty() {
            self.categories = [on; LOG_CATEGORIES.len()];
            return Ok(());
        }
        for name in names {
            match LOG_CATEGORIES.iter().position(|(c, _)| c == name) {
                Some(i) => self.categories[i] = on,
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
                    return Err(format!("unknown log category '{name}'; known: {}", known.join(", ")));
                }
            }
        }
        Ok(())
    }
}
