//! The FMU's shared library: `binaries/linux64/<modelIdentifier>.so`, opened with `dlopen` and every
//! FMI 2.0 co-simulation function resolved up front into [`Fmi2Functions`] (a missing one is an error
//! that names it, before anything is instantiated).

use std::ffi::{c_void, CStr, CString};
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

/// An open shared library with its resolved functions; `dlclose`d on drop.
pub struct Library {
    handle: *mut c_void,
    path: PathBuf,
    pub functions: Fmi2Functions,
}

// SAFETY: the handle is only used by dlclose in Drop; the function pointers are plain code addresses.
// FMI 2.0 allows calling an FMU's functions from several threads for different instances.
unsafe impl Send for Library {}
// SAFETY: as above; nothing in `Library` is mutated after construction.
unsafe impl Sync for Library {}

/// The last `dlerror()` text, or a fallback.
fn dlerror_text() -> String {
    // SAFETY: dlerror returns NULL or a NUL-terminated string owned by libc, valid until the next dl* call
    // on this thread; it is copied at once.
    unsafe {
        let message = libc::dlerror();
        if message.is_null() {
            "unknown dlopen error".to_owned()
        } else {
            CStr::from_ptr(message).to_string_lossy().into_owned()
        }
    }
}

impl Library {
    /// `dlopen(path, RTLD_NOW | RTLD_LOCAL)` and resolve every fmi2 function.
    ///
    /// RTLD_NOW makes unresolved symbols of the library fail here, not in the middle of a run; RTLD_LOCAL
    /// keeps two FMUs that export the same `fmi2*` names apart.
    pub fn open(path: &Path) -> Result<Self, FmuError> {
        let c_path =
            CString::new(path.as_os_str().as_encoded_bytes()).map_err(|_| FmuError::Library {
                path: path.to_owned(),
                message: "path contains a NUL byte".into(),
            })?;
        // SAFETY: c_path is a valid NUL-terminated string; dlopen runs the library's initialisers, which is
        // the point of loading an FMU.
        let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if handle.is_null() {
            return Err(FmuError::Library {
                path: path.to_owned(),
                message: dlerror_text(),
            });
        }
        match resolve_all(handle, path) {
            Ok(functions) => Ok(Library {
                handle,
                path: path.to_owned(),
                functions,
            }),
            Err(error) => {
                // SAFETY: handle came from the successful dlopen above and is not used after this.
                unsafe { libc::dlclose(handle) };
                Err(error)
            }
        }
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

impl Drop for Library {
    fn drop(&mut self) {
        // SAFETY: handle came from a successful dlopen and is closed exactly once; every instance holds an
        // Arc<Library>, so no instance outlives this.
        unsafe {
            libc::dlclose(self.handle);
        }
    }
}

fn symbol(
    handle: *mut c_void,
    library: &Path,
    name: &'static str,
) -> Result<*mut c_void, FmuError> {
    let c_name = CString::new(name).expect("symbol names have no NUL");
    // SAFETY: handle is a live dlopen handle; c_name is NUL-terminated. dlerror is cleared first so a
    // NULL result can be told apart from a symbol whose value is NULL.
    unsafe {
        libc::dlerror();
        let address = libc::dlsym(handle, c_name.as_ptr());
        if address.is_null() {
            let detail = dlerror_text();
            return Err(FmuError::MissingSymbol {
                library: library.to_owned(),
                symbol: name,
                detail,
            });
        }
        Ok(address)
    }
}

fn resolve_all(handle: *mut c_void, library: &Path) -> Result<Fmi2Functions, FmuError> {
    macro_rules! resolve {
        ($name:literal, $type:ty) => {{
            let address = symbol(handle, library, $name)?;
            // SAFETY: the FMI 2.0 standard fixes the C signature of every `fmi2*` symbol; the function
            // pointer types of ffi.rs transcribe fmi2FunctionTypes.h. A non-null data pointer is
            // converted to a function pointer of the same size (POSIX guarantees this for dlsym).
            unsafe { std::mem::transmute::<*mut c_void, $type>(address) }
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
