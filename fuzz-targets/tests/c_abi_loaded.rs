//! The committed C-ABI inputs against both packaged FMUs at once, loaded by the master's own FFI layer
//! (`cosim::fmu::archive::unpack`, `cosim::fmu::library::Library::open`: dlopen with RTLD_LOCAL), as
//! `fmu-master` runs them. This is the test the AddressSanitizer run loads ASan-built FMUs into
//! (docs/src/reliability.md); `FUZZ_FMU_DIR` names the folder with AuvPlant.fmu and AuvController.fmu
//! (default `target/fmu`, which `cargo run --release -p packaging` writes).

use cosim::fmu::archive::{unpack, Limits};
use cosim::fmu::library::{Fmi2Functions, Library};
use fmi2::testing::Api;
use model_description::ModelDescription;

/// The importer's table as the exporter-side [`Api`] the fuzz body takes (one transmute per field: the
/// annotations would restate the 32 signatures of both sides; free_instance's happen to be equal).
#[allow(clippy::missing_transmute_annotations, clippy::useless_transmute)]
fn api(f: &Fmi2Functions) -> Api {
    // SAFETY: each pair of types declares the same C function of fmi2FunctionTypes.h (importer side:
    // `int` statuses and enums, exporter side: `#[repr(transparent)]` wrappers of `unsigned int`; the
    // callback struct is `#[repr(C)]` with the same fields on both sides), so the calls have one ABI.
    unsafe {
        use std::mem::transmute as t;
        Api {
            instantiate: t(f.instantiate),
            free_instance: t(f.free_instance),
            set_debug_logging: t(f.set_debug_logging),
            setup_experiment: t(f.setup_experiment),
            enter_initialization_mode: t(f.enter_initialization_mode),
            exit_initialization_mode: t(f.exit_initialization_mode),
            get_real: t(f.get_real),
            set_real: t(f.set_real),
            set_integer: t(f.set_integer),
            do_step: t(f.do_step),
            get_fmu_state: t(f.get_fmu_state),
            set_fmu_state: t(f.set_fmu_state),
            serialized_fmu_state_size: t(f.serialized_fmu_state_size),
            serialize_fmu_state: t(f.serialize_fmu_state),
            de_serialize_fmu_state: t(f.de_serialize_fmu_state),
            terminate: t(f.terminate),
            reset: t(f.reset),
            get_integer: t(f.get_integer),
            get_boolean: t(f.get_boolean),
            get_string: t(f.get_string),
            set_boolean: t(f.set_boolean),
            set_string: t(f.set_string),
            free_fmu_state: t(f.free_fmu_state),
            get_directional_derivative: t(f.get_directional_derivative),
            set_real_input_derivatives: t(f.set_real_input_derivatives),
            get_real_output_derivatives: t(f.get_real_output_derivatives),
            cancel_step: t(f.cancel_step),
            get_status: t(f.get_status),
            get_real_status: t(f.get_real_status),
            get_integer_status: t(f.get_integer_status),
            get_boolean_status: t(f.get_boolean_status),
            get_string_status: t(f.get_string_status),
        }
    }
}

#[test]
fn both_packaged_fmus_through_the_masters_ffi_layer() {
    let mut loaded = Vec::new();
    for (name, target) in [
        ("AuvPlant", "c_abi_plant"),
        ("AuvController", "c_abi_controller"),
    ] {
        let fmu = fuzz_targets::fmu_dir().join(format!("{name}.fmu"));
        assert!(
            fmu.is_file(),
            "{} is missing: package the FMUs first (`cargo run --release -p packaging`)",
            fmu.display()
        );
        let unpacked = unpack(&fmu, &Limits::default()).unwrap();
        let md = ModelDescription::from_xml_bytes(
            &std::fs::read(unpacked.root().join("modelDescription.xml")).unwrap(),
        )
        .unwrap();
        let library =
            Library::open(&unpacked.root().join(format!("binaries/linux64/{name}.so"))).unwrap();
        loaded.push((target, md, library, unpacked));
    }
    // Both libraries are open in this process while each FMU runs its own inputs and the other's.
    for (_, md, library, _) in &loaded {
        for (target, ..) in &loaded {
            let n = fuzz_targets::replay::replay(target, |data| {
                fuzz_targets::c_abi(api(&library.functions), md, data)
            });
            println!("{} ← {target}: {n} inputs", md.model_name);
        }
    }
}
