#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_targets::ssp_import(data, fuzz_targets::auv_models!()));
