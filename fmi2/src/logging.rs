//! Logging through the importer's `fmi2CallbackLogger`, filtered by the log categories that
//! `fmi2Instantiate(loggingOn)` and `fmi2SetDebugLogging` select.
//!
//! Error and fatal messages are always delivered (a master must learn why a call failed, even with
//! debug logging off); every other category is delivered only while debug logging is on and the
//! category is enabled. `loggingOn = fmi2True` at `fmi2Instantiate` enables the [default
//! categories](Category::DEFAULT): everything but the verbose per-call trace `logCalls`. Some masters
//! (OMSimulator) always instantiate with `loggingOn = fmi2True` and never call `fmi2SetDebugLogging`;
//! formatting one message per call for them multiplied the cost of a step by five to seven. The trace
//! is on only when a master asks for it with `fmi2SetDebugLogging`: by naming `logCalls`, `logAll`, or
//! with `nCategories = 0` (the standard's "all categories").

// 3 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]
#![allow(non_upper_case_globals)] // the C names of the standard

use std::cell::Cell;
use std::ffi::{c_char, c_void, CString};

use crate::types::*;

/// The importer's logger in the shape of FMI 3.0's `fmi3LogMessageCallback` (`instanceEnvironment, status,
/// category, message`; not variadic, no instance name). `fmi3Status` and `fmi2Status` are C enums with the
/// same values (OK 0 … Fatal 4), so the status is passed as an [`fmi2Status`]. For the FMI 3.0 layer, which
/// hands the same [`Logger`] to the same [`crate::Model`] hooks.
pub type LogMessageCallback = Option<
    unsafe extern "C" fn(
        instance_environment: *mut c_void,
        status: fmi2Status,
        category: *const c_char,
        message: *const c_char,
    ),
>;

/// Where a [`Logger`] delivers: the FMI 2.0 callback (with the instance name and a `"%s"` format) or the
/// FMI 3.0 one.
#[derive(Debug, Clone, Copy)]
enum Sink {
    Fmi2(fmi2CallbackLogger),
    Fmi3(LogMessageCallback),
}

impl Sink {
    fn is_none(self) -> bool {
        match self {
            Sink::Fmi2(c) => c.is_none(),
            Sink::Fmi3(c) => c.is_none(),
        }
    }
}

/// A log category declared in `<LogCategories>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Category {
    /// Calls that returned fmi2Warning.
    StatusWarning,
    /// Calls that returned fmi2Discard.
    StatusDiscard,
    /// Calls that returned fmi2Error (always delivered).
    StatusError,
    /// Calls that returned fmi2Fatal (always delivered).
    StatusFatal,
    /// Informative messages of the model and the layer (e.g. the experiment set up).
    Info,
    /// Every fmi2 function call with its arguments (verbose: only when named in fmi2SetDebugLogging).
    Calls,
}

impl Category {
    /// Every category, in `<LogCategories>` order (`logAll` is listed after them).
    pub const ALL: [Category; 6] = [
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::Info,
        Category::Calls,
    ];

    /// The categories `loggingOn = fmi2True` enables at fmi2Instantiate: all but the verbose ones.
    pub const DEFAULT: [Category; 5] = [
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::Info,
    ];

    /// Categories that log at every call: enabled only by fmi2SetDebugLogging.
    pub fn is_verbose(self) -> bool {
        self == Category::Calls
    }

    pub fn name(self) -> &'static str {
        match self {
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
            Category::Info => "logInfo",
            Category::Calls => "logCalls",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Category::StatusWarning => "calls that return fmi2Warning",
            Category::StatusDiscard => "calls that return fmi2Discard",
            Category::StatusError => "calls that return fmi2Error (always logged)",
            Category::StatusFatal => "calls that return fmi2Fatal (always logged)",
            Category::Info => "information from the model and the FMI layer",
            Category::Calls => "every fmi2 function call with its arguments (verbose: only when named in fmi2SetDebugLogging, not by loggingOn alone)",
        }
    }

    fn c_name(self) -> &'static std::ffi::CStr {
        match self {
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusDiscard => c"logStatusDiscard",
            Category::StatusError => c"logStatusError",
            Category::StatusFatal => c"logStatusFatal",
            Category::Info => c"logInfo",
            Category::Calls => c"logCalls",
        }
    }

    fn bit(self) -> u32 {
        1 << (self as u32)
    }

    fn mask(categories: &[Category]) -> u32 {
        categories.iter().fold(0, |m, c| m | c.bit())
    }

    /// The category a message of this status is logged under.
    pub fn of_status(status: fmi2Status) -> Category {
        match status {
            fmi2Warning => Category::StatusWarning,
            fmi2Discard => Category::StatusDiscard,
            fmi2Error => Category::StatusError,
            fmi2Fatal => Category::StatusFatal,
            _ => Category::Info,
        }
    }

    /// Parses a category name from `fmi2SetDebugLogging`; `logAll` selects every category.
    pub fn parse(name: &str) -> Option<Vec<Category>> {
        if name == LOG_ALL {
            return Some(Category::ALL.to_vec());
        }
        Category::ALL
            .iter()
            .find(|c| c.name() == name)
            .map(|c| vec![*c])
    }
}

/// The category name that enables all categories.
pub const LOG_ALL: &str = "logAll";

/// An instance's connection to the importer's logger. Handed to the model's hooks; also records
/// whether a warning was issued during the current call (the call then returns `fmi2Warning`).
#[derive(Debug)]
pub struct Logger {
    callback: Sink,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    debug_logging: Cell<bool>,
    enabled: Cell<u32>,
    warned: Cell<bool>,
}

impl Logger {
    pub(crate) fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback: Sink::Fmi2(callback),
            environment,
            instance_name,
            debug_logging: Cell::new(logging_on),
            enabled: Cell::new(Category::mask(&Category::DEFAULT)),
            warned: Cell::new(false),
        }
    }

    /// A logger that delivers through an FMI 3.0 `logMessage` callback (for the FMI 3.0 layer's
    /// `fmi3Instantiate*`); `logging_on` as in `Logger::new`.
    pub fn fmi3(
        callback: LogMessageCallback,
        environment: *mut c_void,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        let mut log = Logger::new(None, environment, instance_name, logging_on);
        log.callback = Sink::Fmi3(callback);
        log
    }

    /// A logger without an importer behind it (messages are dropped, warnings still counted):
    /// for calling a model's hooks directly, e.g. in its own unit tests.
    pub fn silent(instance_name: &str) -> Self {
        let name = CString::new(instance_name.replace('\0', "")).unwrap_or_default();
        Logger::new(None, std::ptr::null_mut(), name, false)
    }

    /// Whether a warning was issued since the last call of this method (for direct callers).
    pub fn warned(&self) -> bool {
        self.take_warned()
    }

    /// `fmi2SetDebugLogging`: on with `categories` empty = all categories (the verbose ones too, as
    /// the standard's "all debug messages" asks); on with categories = only those; off = none but errors.
    pub fn set_debug_logging(&self, on: bool, categories: &[Category]) {
        self.debug_logging.set(on);
        if on {
            let mask = if categories.is_empty() {
                Category::mask(&Category::ALL)
            } else {
                Category::mask(categories)
            };
            self.enabled.set(mask);
        }
    }

    /// Whether a message of `category` would reach the importer (check before formatting).
    pub fn enabled(&self, category: Category) -> bool {
        if self.callback.is_none() {
            return false;
        }
        match category {
            Category::StatusError | Category::StatusFatal => true,
            _ => self.debug_logging.get() && self.enabled.get() & category.bit() != 0,
        }
    }

    /// Sends `message` with `status` under `category` if that category is enabled.
    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        if !self.enabled(category) {
            return;
        }
        // Interior NULs would truncate the message in C: show them instead.
        let text = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        match self.callback {
            Sink::Fmi2(Some(callback)) => {
                // SAFETY: the callback is the importer's logger from fmi2Instantiate, called with the
                // environment it gave us, NUL-terminated strings that live across the call, and the fixed
                // format "%s" taking exactly one string argument.
                unsafe {
                    callback(
                        self.environment,
                        self.instance_name.as_ptr(),
                        status,
                        category.c_name().as_ptr(),
                        c"%s".as_ptr(),
                        text.as_ptr(),
                    );
                }
            }
            Sink::Fmi3(Some(callback)) => {
                // SAFETY: the callback is the importer's logMessage from fmi3Instantiate*, called with the
                // environment it gave us and NUL-terminated strings that live across the call.
                unsafe {
                    callback(
                        self.environment,
                        status,
                        category.c_name().as_ptr(),
                        text.as_ptr(),
                    );
                }
            }
            Sink::Fmi2(None) | Sink::Fmi3(None) => {}
        }
    }

    /// A warning from the model: logged under `logStatusWarning`; the current call returns
    /// `fmi2Warning` (unless it fails).
    pub fn warning(&self, message: &str) {
        self.warned.set(true);
        self.log(fmi2Warning, Category::StatusWarning, message);
    }

    /// Information from the model, under `logInfo`.
    pub fn info(&self, message: &str) {
        self.log(fmi2OK, Category::Info, message);
    }

    /// An error message under `logStatusError` (always delivered).
    pub fn error(&self, message: &str) {
        self.log(fmi2Error, Category::StatusError, message);
    }

    /// Whether a warning was issued during the current call; clears the flag (the layers call it once per
    /// call to turn fmi2OK/fmi3OK into a warning status).
    pub fn take_warned(&self) -> bool {
        self.warned.replace(false)
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }
}
