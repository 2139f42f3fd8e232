#![no_main]
use std::sync::OnceLock;

/// The FMI 3.0 description and a serialized FMI 2.0 state of the same FMU, made once.
static MODEL: OnceLock<(fuzz_targets::Fmi3ModelDescription, Vec<u8>)> = OnceLock::new();

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let (md, fmi2_state) = MODEL.get_or_init(|| {
        (
            fmu_plant::model_description_fmi3(),
            fuzz_targets::c_abi3::fmi2_state(fmi2::api!(fmu_plant), &fmu_plant::model_description().guid),
        )
    });
    fuzz_targets::c_abi3(fmi3::api3!(fmu_plant), md, fmi2_state, data)
});
