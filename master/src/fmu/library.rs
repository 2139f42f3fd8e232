//! The FMU's shared library (`binaries/<platform>/<modelIdentifier>.<so|dll|dylib>`), opened through
//! `libloading` (dlopen or LoadLibrary) and every FMI 2.0 co-simulation function resolved up front into
//! [`Fmi2Functions`] (a missing one is an error that names it, before anything is instantiated).

use std::ffi::CStr;
use std::path::{Path, PathBuf};

use super::ffi::*;
use super::FmuError;

/// Every function of the FMI 2.0 co-simulation interface (standard §2.1 and §4.2), as typed pointers.
#[derive(Clone, Copy)]
pub struct Fmi2Functions {
    pub get_types_platform: fmi2GetTypesPlatformTYPE,
    pub get_version: fmi2GetVersionTYPE,
    pub set_debug_logging: fmi2SetDebugLoggingTYPE,
    pub instantiate: fmi2InstantiateTYPE,
    pub free_instance: fmi2FreeInstanceTYPE,
    pub setup_experiment: fmi2SetupExperimentTYPE,
    pub enter_initialization_mode: fmi2ComponentFnTYPE,
    pub exit_initialization_mode: fmi2ComponentFnTYPE,
    pub terminate: fmi2ComponentFnTYPE,
    pub reset: fmi2ComponentFnTYPE,
    pub get_real: fmi2GetRealTYPE,
    pub get_integer: fmi2GetIntegerTYPE,
    pub get_boolean: fmi2GetBooleanTYPE,
    pub get_string: fmi2GetStringTYPE,
    pub set_real: fmi2SetRealTYPE,
    pub set_integer: fmi2SetIntegerTYPE,
    pub set_boolean: fmi2SetBooleanTYPE,
    pub set_string: fmi2SetStringTYPE,
    pub get_fmu_state: fmi2GetFMUstateTYPE,
    pub set_fmu_state: fmi2SetFMUstateTYPE,
    pub free_fmu_state: fmi2FreeFMUstateTYPE,
    pub serialized_fmu_state_size: fmi2SerializedFMUstateSizeTYPE,
    pub serialize_fmu_state: fmi2SerializeFMUstateTYPE,
    pub de_serialize_fmu_state: fmi2DeSerializeFMUstateTYPE,
    pub get_directional_derivative: fmi2GetDirectionalDerivativeTYPE,
    pub set_real_input_derivatives: fmi2SetRealInputDerivativesTYPE,
    pub get_real_output_derivatives: fmi2GetRealOutputDerivativesTYPE,
    pub do_step: fmi2DoStepTYPE,
    pub cancel_step: fmi2ComponentFnTYPE,
    pub get_status: fmi2GetStatusTYPE,
    pub get_real_status: fmi2GetRealStatusTYPE,
    pub get_integer_status: fmi2GetIntegerStatusTYPE,
    pub get_boolean_status: fmi2GetBooleanStatusTYPE,
    pub get_string_status: fmi2GetStringStatusTYPE,
}

/// An open shared library with its resolved functions; closed (`dlclose`/`FreeLibrary`) on drop.
pub struct Library {
    // Kept for its Drop: the function pointers below point into it.
    _library: libloading::Library,
    path: PathBuf,
    pub functions: Fmi2Functions,
}

/// The platform's loader, with the flags an FMU needs.
///
/// POSIX: `RTLD_NOW` makes unresolved symbols of the library fail here, not in the middle of a run;
/// `RTLD_LOCAL` keeps two FMUs that export the same `fmi2*` names apart. Windows:
/// `LOAD_WITH_ALTERED_SEARCH_PATH` resolves the DLL's own dependencies from its directory first
/// (FMI 2.0 §2.3 lets an FMU ship DLLs beside its binary), not from the master's.
pub(crate) fn load(path: &Path) -> Result<libloading::Library, libloading::Error> {
    #[cfg(unix)]
    {
        use libloading::os::unix::{Library, RTLD_LOCAL, RTLD_NOW};
        // SAFETY: loading runs the library's initialisers, which is the point of loading an FMU; the
        // archive was checked (paths, sizes) before its binary is opened.
        unsafe { Library::open(Some(path), RTLD_NOW | RTLD_LOCAL) }.map(Into::into)
    }
    #[cfg(windows)]
    {
        use libloading::os::windows::{Library, LOAD_WITH_ALTERED_SEARCH_PATH};
        // SAFETY: as above (DllMain runs); the path is absolute, which LOAD_WITH_ALTERED_SEARCH_PATH
        // requires.
        unsafe { Library::load_with_flags(path, LOAD_WITH_ALTERED_SEARCH_PATH) }.map(Into::into)
    }
}

impl Library {
    /// Opens `path` with the platform's loader and resolves every fmi2 function.
    pub fn open(path: &Path) -> Result<Self, FmuError> {
        let library = load(path).map_err(|e| FmuError::Library {
            path: path.to_owned(),
            message: describe(&e),
        })?;
        // On an error the library is dropped (closed) here, before anything of it was used.
        let functions = resolve_all(&library, path)?;
        Ok(Library {
            _library: library,
            path: path.to_owned(),
            functions,
        })
    }

    /// The library file this was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `fmi2GetVersion()` as a Rust string (the standard requires "2.0").
    pub fn version(&self) -> String {
        // SAFETY: fmi2GetVersion takes no arguments and returns a static NUL-terminated string (or, from a
        // broken FMU, NULL, which is checked).
        unsafe {
            let version = (self.functions.get_version)();
            if version.is_null() {
                String::new()
            } else {
                CStr::from_ptr(version).to_string_lossy().into_owned()
            }
        }
    }
}

/// The function `name` of `library` as a plain function pointer of type `T`.
///
/// # Safety
/// `T` must be the function pointer type of `name`'s C signature.
pub(crate) unsafe fn symbol<T: Copy>(
    library: &libloading::Library,
    path: &Path,
    name: &'static str,
) -> Result<T, FmuError> {
    // SAFETY: the caller guarantees T is the symbol's type; the pointer is copied out of the Symbol and
    // used only while `Library` holds the library open (every instance holds an Arc of it).
    unsafe { library.get::<T>(name.as_bytes()) }
        .map(|symbol| *symbol)
        .map_err(|e| FmuError::MissingSymbol {
            library: path.to_owned(),
            symbol: name,
            detail: describe(&e),
        })
}

/// A loader error with the loader's own words: libloading's message is generic ("dlopen failed"), the
/// reason (`dlerror()`, Windows' error code) is its source.
pub(crate) fn describe(error: &libloading::Error) -> String {
    match std::error::Error::source(error) {
        Some(reason) => format!("{error}: {reason}"),
        None => error.to_string(),
    }
}

fn resolve_all(library: &libloading::Library, path: &Path) -> Result<Fmi2Functions, FmuError> {
    macro_rules! resolve {
        ($name:literal, $type:ty) => {{
            // SAFETY: the FMI 2.0 standard fixes the C signature of every `fmi2*` symbol; the function
            // pointer types of ffi.rs transcribe fmi2FunctionTypes.h.
            unsafe { symbol::<$type>(library, path, $name)? }
        }};
    }
    Ok(Fmi2Functions {
        get_types_platform: resolve!("fmi2GetTypesPlatform", fmi2GetTypesPlatformTYPE),
        get_version: resolve!("fmi2GetVersion", fmi2GetVersionTYPE),
        set_debug_logging: resolve!("fmi2SetDebugLogging", fmi2SetDebugLoggingTYPE),
        instantiate: resolve!("fmi2Instantiate", fmi2InstantiateTYPE),
        free_instance: resolve!("fmi2FreeInstance", fmi2FreeInstanceTYPE),
        setup_experiment: resolve!("fmi2SetupExperiment", fmi2SetupExperimentTYPE),
        enter_initialization_mode: resolve!("fmi2EnterInitializationMode", fmi2ComponentFnTYPE),
        exit_initialization_mode: resolve!("fmi2ExitInitializationMode", fmi2ComponentFnTYPE),
        terminate: resolve!("fmi2Terminate", fmi2ComponentFnTYPE),
        reset: resolve!("fmi2Reset", fmi2ComponentFnTYPE),
        get_real: resolve!("fmi2GetReal", fmi2GetRealTYPE),
        get_integer: resolve!("fmi2GetInteger", fmi2GetIntegerTYPE),
        get_boolean: resolve!("fmi2GetBoolean", fmi2GetBooleanTYPE),
        get_string: resolve!("fmi2GetString", fmi2GetStringTYPE),
        set_real: resolve!("fmi2SetReal", fmi2SetRealTYPE),
        set_integer: resolve!("fmi2SetInteger", fmi2SetIntegerTYPE),
        set_boolean: resolve!("fmi2SetBoolean", fmi2SetBooleanTYPE),
        set_string: resolve!("fmi2SetString", fmi2SetStringTYPE),
        get_fmu_state: resolve!("fmi2GetFMUstate", fmi2GetFMUstateTYPE),
        set_fmu_state: resolve!("fmi2SetFMUstate", fmi2SetFMUstateTYPE),
        free_fmu_state: resolve!("fmi2FreeFMUstate", fmi2FreeFMUstateTYPE),
        serialized_fmu_state_size: resolve!(
            "fmi2SerializedFMUstateSize",
            fmi2SerializedFMUstateSizeTYPE
        ),
        serialize_fmu_state: resolve!("fmi2SerializeFMUstate", fmi2SerializeFMUstateTYPE),
        de_serialize_fmu_state: resolve!("fmi2DeSerializeFMUstate", fmi2DeSerializeFMUstateTYPE),
        get_directional_derivative: resolve!(
            "fmi2GetDirectionalDerivative",
            fmi2GetDirectionalDerivativeTYPE
        ),
        set_real_input_derivatives: resolve!(
            "fmi2SetRealInputDerivatives",
            fmi2SetRealInputDerivativesTYPE
        ),
        get_real_output_derivatives: resolve!(
            "fmi2GetRealOutputDerivatives",
            fmi2GetRealOutputDerivativesTYPE
        ),
        do_step: resolve!("fmi2DoStep", fmi2DoStepTYPE),
        cancel_step: resolve!("fmi2CancelStep", fmi2ComponentFnTYPE),
        get_status: resolve!("fmi2GetStatus", fmi2GetStatusTYPE),
        get_real_status: resolve!("fmi2GetRealStatus", fmi2GetRealStatusTYPE),
        get_integer_status: resolve!("fmi2GetIntegerStatus", fmi2GetIntegerStatusTYPE),
        get_boolean_status: resolve!("fmi2GetBooleanStatus", fmi2GetBooleanStatusTYPE),
        get_string_status: resolve!("fmi2GetStringStatus", fmi2GetStringStatusTYPE),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the loader said reaches the message: a file that is no shared library is refused with
    /// dlerror()'s reason, not just "dlopen failed".
    #[cfg(target_os = "linux")]
    #[test]
    fn a_library_that_does_not_load_says_why() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("NotAnElf.so");
        // Longer than an ELF header (64 bytes), so that the loader reads it as one.
        std::fs::write(&path, "this is no ELF file. ".repeat(8)).unwrap();
        let Err(FmuError::Library { message, .. }) = Library::open(&path) else {
            panic!("a text file loaded as a library");
        };
        assert!(message.starts_with("dlopen failed: "), "{message}");
        assert!(message.contains("invalid ELF header"), "{message}");
    }
}
