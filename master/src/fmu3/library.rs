//! An FMI 3.0 FMU's shared library (`binaries/<platform tuple>/<modelIdentifier>.<so|dll|dylib>`),
//! opened with the FMI 2.0 loader's flags ([`crate::fmu::library`]) and every function this master
//! calls resolved up front into [`Fmi3Functions`] (a missing one is an error naming it).

use std::ffi::CStr;
use std::path::{Path, PathBuf};

use super::ffi::*;
use crate::fmu::library::{load, symbol};
use crate::fmu::FmuError;

/// The FMI 3.0 functions a co-simulation master uses (standard §2.3 common functions, §4 CS).
#[derive(Clone, Copy)]
pub struct Fmi3Functions {
    pub get_version: fmi3GetVersionTYPE,
    pub set_debug_logging: fmi3SetDebugLoggingTYPE,
    pub instantiate_co_simulation: fmi3InstantiateCoSimulationTYPE,
    pub free_instance: fmi3FreeInstanceTYPE,
    pub enter_initialization_mode: fmi3EnterInitializationModeTYPE,
    pub exit_initialization_mode: fmi3InstanceFnTYPE,
    pub terminate: fmi3InstanceFnTYPE,
    pub reset: fmi3InstanceFnTYPE,
    pub get_float32: fmi3GetTYPE<f32>,
    pub get_float64: fmi3GetTYPE<f64>,
    pub get_int8: fmi3GetTYPE<i8>,
    pub get_uint8: fmi3GetTYPE<u8>,
    pub get_int16: fmi3GetTYPE<i16>,
    pub get_uint16: fmi3GetTYPE<u16>,
    pub get_int32: fmi3GetTYPE<i32>,
    pub get_uint32: fmi3GetTYPE<u32>,
    pub get_int64: fmi3GetTYPE<i64>,
    pub get_uint64: fmi3GetTYPE<u64>,
    pub get_boolean: fmi3GetTYPE<bool>,
    pub get_string: fmi3GetTYPE<fmi3String>,
    pub get_binary: fmi3GetBinaryTYPE,
    pub set_float32: fmi3SetTYPE<f32>,
    pub set_float64: fmi3SetTYPE<f64>,
    pub set_int8: fmi3SetTYPE<i8>,
    pub set_uint8: fmi3SetTYPE<u8>,
    pub set_int16: fmi3SetTYPE<i16>,
    pub set_uint16: fmi3SetTYPE<u16>,
    pub set_int32: fmi3SetTYPE<i32>,
    pub set_uint32: fmi3SetTYPE<u32>,
    pub set_int64: fmi3SetTYPE<i64>,
    pub set_uint64: fmi3SetTYPE<u64>,
    pub set_boolean: fmi3SetTYPE<bool>,
    pub set_string: fmi3SetTYPE<fmi3String>,
    pub set_binary: fmi3SetBinaryTYPE,
    pub do_step: fmi3DoStepTYPE,
}

/// An open FMI 3.0 library with its resolved functions; closed on drop.
pub struct Library {
    // Kept for its Drop: the function pointers below point into it.
    _library: libloading::Library,
    path: PathBuf,
    pub functions: Fmi3Functions,
}

impl Library {
    /// Opens `path` and resolves every function of [`Fmi3Functions`].
    pub fn open(path: &Path) -> Result<Self, FmuError> {
        let library = load(path).map_err(|e| FmuError::Library {
            path: path.to_owned(),
            message: crate::fmu::library::describe(&e),
        })?;
        let functions = resolve_all(&library, path)?;
        Ok(Library {
            _library: library,
            path: path.to_owned(),
            functions,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `fmi3GetVersion()` (the standard requires "3.0" or a later 3.x).
    pub fn version(&self) -> String {
        // SAFETY: fmi3GetVersion takes no arguments and returns a static NUL-terminated string (or,
        // from a broken FMU, NULL, which is checked).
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

fn resolve_all(library: &libloading::Library, path: &Path) -> Result<Fmi3Functions, FmuError> {
    macro_rules! resolve {
        ($name:literal, $type:ty) => {{
            // SAFETY: the FMI 3.0 standard fixes the C signature of every `fmi3*` symbol; the
            // function pointer types of ffi.rs transcribe fmi3FunctionTypes.h.
            match unsafe { symbol::<$type>(library, path, $name) } {
                Ok(f) => f,
                Err(FmuError::MissingSymbol { detail, .. }) => {
                    return Err(FmuError::Library {
                        path: path.to_owned(),
                        message: format!(
                            "the FMU does not export `{}`, which FMI 3.0 co-simulation requires ({detail})",
                            $name
                        ),
                    })
                }
                Err(other) => return Err(other),
            }
        }};
    }
    Ok(Fmi3Functions {
        get_version: resolve!("fmi3GetVersion", fmi3GetVersionTYPE),
        set_debug_logging: resolve!("fmi3SetDebugLogging", fmi3SetDebugLoggingTYPE),
        instantiate_co_simulation: resolve!(
            "fmi3InstantiateCoSimulation",
            fmi3InstantiateCoSimulationTYPE
        ),
        free_instance: resolve!("fmi3FreeInstance", fmi3FreeInstanceTYPE),
        enter_initialization_mode: resolve!(
            "fmi3EnterInitializationMode",
            fmi3EnterInitializationModeTYPE
        ),
        exit_initialization_mode: resolve!("fmi3ExitInitializationMode", fmi3InstanceFnTYPE),
        terminate: resolve!("fmi3Terminate", fmi3InstanceFnTYPE),
        reset: resolve!("fmi3Reset", fmi3InstanceFnTYPE),
        get_float32: resolve!("fmi3GetFloat32", fmi3GetTYPE<f32>),
        get_float64: resolve!("fmi3GetFloat64", fmi3GetTYPE<f64>),
        get_int8: resolve!("fmi3GetInt8", fmi3GetTYPE<i8>),
        get_uint8: resolve!("fmi3GetUInt8", fmi3GetTYPE<u8>),
        get_int16: resolve!("fmi3GetInt16", fmi3GetTYPE<i16>),
        get_uint16: resolve!("fmi3GetUInt16", fmi3GetTYPE<u16>),
        get_int32: resolve!("fmi3GetInt32", fmi3GetTYPE<i32>),
        get_uint32: resolve!("fmi3GetUInt32", fmi3GetTYPE<u32>),
        get_int64: resolve!("fmi3GetInt64", fmi3GetTYPE<i64>),
        get_uint64: resolve!("fmi3GetUInt64", fmi3GetTYPE<u64>),
        get_boolean: resolve!("fmi3GetBoolean", fmi3GetTYPE<bool>),
        get_string: resolve!("fmi3GetString", fmi3GetTYPE<fmi3String>),
        get_binary: resolve!("fmi3GetBinary", fmi3GetBinaryTYPE),
        set_float32: resolve!("fmi3SetFloat32", fmi3SetTYPE<f32>),
        set_float64: resolve!("fmi3SetFloat64", fmi3SetTYPE<f64>),
        set_int8: resolve!("fmi3SetInt8", fmi3SetTYPE<i8>),
        set_uint8: resolve!("fmi3SetUInt8", fmi3SetTYPE<u8>),
        set_int16: resolve!("fmi3SetInt16", fmi3SetTYPE<i16>),
        set_uint16: resolve!("fmi3SetUInt16", fmi3SetTYPE<u16>),
        set_int32: resolve!("fmi3SetInt32", fmi3SetTYPE<i32>),
        set_uint32: resolve!("fmi3SetUInt32", fmi3SetTYPE<u32>),
        set_int64: resolve!("fmi3SetInt64", fmi3SetTYPE<i64>),
        set_uint64: resolve!("fmi3SetUInt64", fmi3SetTYPE<u64>),
        set_boolean: resolve!("fmi3SetBoolean", fmi3SetTYPE<bool>),
        set_string: resolve!("fmi3SetString", fmi3SetTYPE<fmi3String>),
        set_binary: resolve!("fmi3SetBinary", fmi3SetBinaryTYPE),
        do_step: resolve!("fmi3DoStep", fmi3DoStepTYPE),
    })
}
