#![no_main]
use std::sync::OnceLock;

static MODEL: OnceLock<fuzz_targets::ModelDescription> = OnceLock::new();

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let md = MODEL.get_or_init(fmu_plant::model_description);
    fuzz_targets::c_abi(fmi2::api!(fmu_plant), md, data)
});
