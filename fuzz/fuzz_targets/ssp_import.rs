#![no_main]
use std::sync::OnceLock;

static MODELS: OnceLock<Vec<(&'static str, fuzz_targets::ModelDescription)>> = OnceLock::new();

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let models = MODELS.get_or_init(|| {
        fuzz_targets::models_from(std::path::Path::new("seeds/model_description"))
    });
    fuzz_targets::ssp_import(data, models)
});
